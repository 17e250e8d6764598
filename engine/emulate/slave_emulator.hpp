// The far end of the cartesian_slave protocol: what a Simulink Real-Time
// slave does, on loopback, running the simulator's stage exactly as the
// sim_slave plugin does (engine/sim's SlaveModel: the MLC once per step, the
// PD every 0.1 ms substep, penalty contact with a surface model, the force
// sensor), so that a script gives the same slave behaviour against either.
//
// Each step (at the model's rate, 1 kHz by default):
//   1. advance the stage to tau, sample the sensor, and send one state
//      packet to the sender of the last valid command (none before one);
//   2. drain the command packets that arrived (at most kMaxDrain), keep the
//      newest valid one (devio/slave_packet.hpp's checks, then the sequence:
//      stale or repeated ones are counted and dropped), and run the MLC on
//      it. No valid command for `command_watchdog` seconds: hold (zero
//      velocity, the stage stops where it is) and say so in the status word
//      (kStatusWatchdog). The real Simulink model must do the same: the
//      slave must not run on with the last command when vfix goes quiet.
//   This is sim_slave's read-then-write order at one tick.
//
// Sequence policy (the plugin's too): a command is accepted when its
// sequence is after the last accepted one (wrap-aware, RFC 1982); after a
// silence longer than the watchdog any sequence is accepted, since the
// sender may have restarted from 0.
//
// Fault injection, for tests: a fraction of the packets lost each way, state
// packets corrupted (one bit flipped in the payload: a bad checksum), or
// silence (no state sent) from a given time or on demand. And the attacks
// of issue 17: a second sender of forged states on another port of this
// host (the hijack), state packets whose sequence is far ahead in the
// stream (far-future), and a flood from another port on a thread of its
// own.
//
// States go to the sender of the last valid command, or, with send_to,
// to a fixed address from the first step on, as a Simulink model's UDP
// Send block does (so a stale emulator streams to vfix unasked).
//
// Threads: construct, open, start, stop on one [main] thread; step() on one
// thread at a time (the emulator's own after start(), or a test's in lock
// step); the observers and fault setters from any thread.
#pragma once

#include "control/slave_controller.hpp"
#include "devio/slave_packet.hpp"
#include "devio/udp_link.hpp"
#include "sim/rng.hpp"
#include "sim/slave_model.hpp"
#include "sim/surface_contact.hpp"

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace vfix::emulate {

// sim_slave's defaults (its parameter schema; a test checks they agree).
sim::SlaveModelParams default_slave_model_params() noexcept;
control::SlaveControllerParams default_slave_controller_params() noexcept;

struct SlaveEmulatorConfig {
  devio::Endpoint local{0x7f000001u, 0};  // bind; port 0: ephemeral (see local())
  bool allow_network = false;              // bind a non-loopback address
  bool has_peer = false;                   // accept commands only from `peer`
  devio::Endpoint peer{};                  // port 0: any port of that address
  double rate = 1000.0;                    // Hz, steps (and state packets) per second
  double command_watchdog = 0.030;         // s
  sim::SlaveModelParams model = default_slave_model_params();
  control::SlaveControllerParams controller = default_slave_controller_params();
  Vec3 initial_position{0.0, 0.0, 0.01};   // m, W: where the probe's centre starts
  uint64_t seed = 1;                       // sensor noise (sim_slave's `seed`)
  // Faults
  double loss = 0.0;          // fraction of packets lost, each way
  double corrupt = 0.0;       // fraction of state packets with a bit flipped
  double silent_after = -1;   // s of emulator time after which no state is sent; < 0 never
  uint64_t fault_seed = 7;
  // States to this address from the first step (commands do not change it).
  bool has_send_to = false;
  devio::Endpoint send_to{};
};

struct SlaveEmulatorCounters {
  uint64_t steps = 0;
  uint64_t commands_applied = 0;   // valid, in sequence: the MLC ran on them
  uint64_t commands_lost = 0;      // dropped by the injected loss
  uint64_t states_sent = 0;
  uint64_t states_lost = 0;        // dropped by the injected loss
  uint64_t states_corrupted = 0;   // sent with a flipped bit
  uint64_t silent_steps = 0;       // steps without a state packet (silence)
  uint64_t watchdog_trips = 0;     // entries into the command watchdog's hold from a moving command
  uint64_t rejected[static_cast<std::size_t>(devio::Reject::kCount)] = {};
  // The attacks: forged states the second sender sent and datagrams it got
  // back (commands meant for the stage); far-future states; flood packets.
  uint64_t hijack_sent = 0, hijack_received = 0, far_future_sent = 0, flood_sent = 0;
};

class SlaveEmulator {
 public:
  static constexpr int kMaxDrain = 64;  // command datagrams read per step

  // [main] Throws std::invalid_argument for bad controller parameters or a
  // non-positive rate or watchdog.
  explicit SlaveEmulator(const SlaveEmulatorConfig& config,
                         const sim::SurfaceContact& environment = sim::SurfaceContact{});
  ~SlaveEmulator();
  SlaveEmulator(const SlaveEmulator&) = delete;
  SlaveEmulator& operator=(const SlaveEmulator&) = delete;

  // [main] Bind the socket. False with the reason.
  bool open(std::string& error);
  devio::Endpoint local() const noexcept { return link_.local(); }

  // One step at tau (s since the first step), in two halves for tests that
  // run vfix and the emulator in lock step; step() is both.
  void advance_and_send(double tau) noexcept;
  // With require_command (lock step), a call that finds no new valid
  // command changes nothing and returns false, so that it can be retried
  // at the same tau once the datagram is there. True when one was applied.
  bool receive_and_command(double tau, bool require_command = false) noexcept;
  void step(double tau) noexcept {
    advance_and_send(tau);
    receive_and_command(tau);
  }

  // [main] Run step() at the configured rate on a thread of its own (tau =
  // steady clock since start), until stop() or the destructor.
  void start();
  void stop();
  bool running() const noexcept { return thread_.joinable(); }

  // Observers [any thread].
  bool has_command() const;
  devio::slave::CommandPacket last_command() const;  // the last one applied
  devio::slave::StatePacket last_state() const;      // the last one built (sent or not)
  SlaveEmulatorCounters counters() const;
  bool watchdog_holding() const noexcept { return holding_.load(std::memory_order_relaxed); }

  // Fault injection [any thread].
  void set_loss(double fraction) noexcept { loss_.store(fraction, std::memory_order_relaxed); }
  void set_corrupt(double fraction) noexcept { corrupt_.store(fraction, std::memory_order_relaxed); }
  void set_silent(bool silent) noexcept { silent_.store(silent, std::memory_order_relaxed); }

  // Attacks [main]. The hijack: from another port of this host, each step,
  // a state packet of the stage moved by `offset` (m) with `force` (N) on
  // the tool and a sequence a little ahead of the real one, to where the
  // states go. False with the reason (the socket).
  bool start_hijack(const Vec3& offset, const Vec3& force, std::string& error);
  devio::Endpoint hijack_local() const noexcept { return hijack_.local(); }
  // The next n steps each send one more state, from the slave's own
  // socket, 5 cm off, its sequence 2^31 - 1 ahead: the farthest ahead that
  // serial arithmetic still calls "after". [any thread]
  void far_future_next(int n) noexcept { far_future_.store(n, std::memory_order_relaxed); }
  // A flood: `rate` forged state packets per second from another port of
  // this host to where the states go, in a burst every millisecond.
  bool start_flood(double rate, std::string& error);
  void stop_flood();

 private:
  void start_model() noexcept;
  static control::SlaveSetpoint setpoint_of(const devio::slave::CommandPacket& c) noexcept;
  bool lose(double fraction) noexcept;

  SlaveEmulatorConfig config_;
  sim::SlaveModel model_;
  devio::UdpLink link_;
  sim::Rng fault_rng_;

  // Step state (one thread).
  bool started_ = false;
  bool have_command_ = false;
  double tau_last_command_ = 0.0;
  uint32_t last_sequence_ = 0;
  uint32_t next_state_sequence_ = 0;
  devio::slave::CommandPacket command_{};
  bool have_reply_to_ = false;
  devio::Endpoint reply_to_{};

  // Observed from other threads.
  mutable std::mutex observed_mutex_;
  devio::slave::CommandPacket observed_command_{};
  devio::slave::StatePacket observed_state_{};
  bool observed_has_command_ = false;
  std::atomic<bool> holding_{false};
  std::atomic<double> loss_{0.0};
  std::atomic<double> corrupt_{0.0};
  std::atomic<bool> silent_{false};
  struct Atomics {
    std::atomic<uint64_t> steps{0}, commands_applied{0}, commands_lost{0}, states_sent{0},
        states_lost{0}, states_corrupted{0}, silent_steps{0}, watchdog_trips{0};
  } n_;

  std::atomic<bool> stop_{false};
  std::thread thread_;

  // The attacks. hijack_ is opened before hijacking_ is set and closed only
  // on destruction, so the step thread may use it whenever the flag is set.
  devio::UdpLink hijack_;
  std::atomic<bool> hijacking_{false};
  Vec3 hijack_offset_ = Vec3::Zero(), hijack_force_ = Vec3::Zero();
  std::atomic<int> far_future_{0};
  std::atomic<uint64_t> hijack_sent_{0}, hijack_received_{0}, far_future_sent_{0};
  // Where the states go, (address << 16 | port) + 1, for the flood.
  std::atomic<uint64_t> state_to_{0};
  devio::UdpLink flood_link_;
  std::thread flood_thread_;
  std::atomic<bool> flooding_{false};
  std::atomic<uint64_t> flood_sent_{0};
};

}  // namespace vfix::emulate
