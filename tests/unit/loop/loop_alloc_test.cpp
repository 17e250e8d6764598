// Linked with vfix_rtguard: the haptic thread of a loop doing real work
// (fixed-size Eigen maths, a ring to a recorder thread, a snapshot from a
// modeler thread) makes zero allocations, locks and throws after on_start;
// and a handler that does allocate, lock or throw is caught.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "../concurrency/sanitizer_build.hpp"
#include "core/rt_guard.hpp"
#include "core/snapshot.hpp"
#include "core/spsc_ring.hpp"
#include "loop/haptic_loop.hpp"

namespace {

using vfix::HapticLoop;
using vfix::LoopConfig;
using vfix::LoopReport;
using vfix::TickContext;

struct Sample {  // what the recorder gets each tick
  uint64_t index;
  double t;
  double f_T_W[3];
};

struct Model {  // what the modeler publishes: a compliance frame and gains
  Eigen::Matrix3d R_WC;
  Eigen::Vector3d p_WC;
  Eigen::Vector3d k_pos, k_neg;
  uint64_t version;
};

std::unique_ptr<const Model> make_model(uint64_t version) {
  auto m = std::make_unique<Model>();
  const double a = 1e-3 * static_cast<double>(version);
  m->R_WC = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  m->p_WC = Eigen::Vector3d(0.01, 0.02, 0.03 + 1e-6 * static_cast<double>(version));
  m->k_pos = Eigen::Vector3d(0, 0, 0);
  m->k_neg = Eigen::Vector3d(800, 800, 800);
  m->version = version;
  return m;
}

// A miniature of Algorithm 1: the tool on a circle, pushed back by the
// current model's fixture, the force sent to the recorder.
class Renderer : public vfix::TickHandler {
 public:
  Renderer(vfix::SnapshotCell<Model>& cell, vfix::SpscRing<Sample>& ring)
      : reader_(cell.reader()), ring_(ring) {}

  void on_start() override {
    // Warm-up may allocate: this must not show in the counts.
    warmup_.resize(4096, 1.0);
  }
  void read(const TickContext& c) noexcept override {
    p_WT_ = Eigen::Vector3d(0.01 + 0.005 * std::cos(c.t * 6.0), 0.02 + 0.005 * std::sin(c.t * 6.0), 0.0295);
    v_WT_W_ = Eigen::Vector3d(-0.03 * std::sin(c.t * 6.0), 0.03 * std::cos(c.t * 6.0), 0);
  }
  void evaluate(const TickContext&) noexcept override {
    const Model* m = reader_.acquire();  // once per tick
    if (m == nullptr) return;  // only after a failed invariant (core/check.hpp)
    const Eigen::Vector3d e = m->R_WC.transpose() * (p_WT_ - m->p_WC);
    const Eigen::Vector3d v = m->R_WC.transpose() * v_WT_W_;
    Eigen::Vector3d g;
    for (int i = 0; i < 3; ++i) g[i] = e[i] > 0 ? -m->k_pos[i] * e[i] - 2.0 * v[i] : -m->k_neg[i] * e[i] - 2.0 * v[i];
    f_T_W_ = m->R_WC * g;
    versions_seen_ = m->version;
    reader_.release();
  }
  void write(const TickContext& c) noexcept override {
    const Sample s{c.index, c.t, {f_T_W_.x(), f_T_W_.y(), f_T_W_.z()}};
    if (!ring_.try_push(s)) ++dropped_;
  }
  uint64_t dropped() const { return dropped_; }
  uint64_t last_version() const { return versions_seen_; }

 private:
  vfix::SnapshotCell<Model>::Reader reader_;
  vfix::SpscRing<Sample>& ring_;
  std::vector<double> warmup_;
  Eigen::Vector3d p_WT_, v_WT_W_, f_T_W_;
  uint64_t versions_seen_ = 0;
  uint64_t dropped_ = 0;
};

TEST(LoopRtGuard, TenThousandTicksOfRealWorkAllocateNothing) {
  ASSERT_TRUE(vfix::rt::available()) << "vfix_rtguard is linked into this test";
  vfix::SnapshotCell<Model> cell(make_model(0), 2);
  vfix::SpscRing<Sample> ring(1024);
  Renderer renderer(cell, ring);

  std::atomic<bool> done{false};
  uint64_t drained = 0;
  uint64_t last_index = 0;
  bool in_order = true;
  std::thread recorder([&] {  // drains the ring, as the recorder thread will
    Sample s{};
    for (;;) {
      if (ring.try_pop(s)) {
        if (drained > 0 && s.index <= last_index) in_order = false;
        last_index = s.index;
        ++drained;
      } else if (done.load()) {
        if (!ring.try_pop(s)) break;
        ++drained;
      } else {
        std::this_thread::yield();
      }
    }
  });
  std::atomic<uint64_t> published{0};
  std::thread modeler([&] {  // publishes new models while the loop runs
    do {
      cell.publish(make_model(published.load() + 1));
      published.fetch_add(1);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    } while (!done.load());
  });
  // At least one model is out before the loop starts, so the haptic thread
  // surely meets a published one; the rest arrive while it runs.
  while (published.load() == 0) std::this_thread::yield();

  LoopConfig c;
  c.rate_hz = 10000;
  c.max_ticks = 10000;
  HapticLoop loop(c);
  const LoopReport r = loop.run(renderer);
  done = true;
  recorder.join();
  modeler.join();

  EXPECT_EQ(r.ticks, 10000u);
  EXPECT_TRUE(in_order);
  EXPECT_EQ(drained + renderer.dropped(), 10000u) << "every sample was delivered or counted as dropped";
  EXPECT_GT(published.load(), 0u);
  EXPECT_GT(renderer.last_version(), 0u) << "the haptic thread saw published models";

  ASSERT_TRUE(r.rt_guard.available);
  EXPECT_EQ(r.rt_guard.allocations, 0u);
  EXPECT_EQ(r.rt_guard.frees, 0u);
  if (r.rt_guard.locks_counted) {
    EXPECT_EQ(r.rt_guard.locks, 0u);
  }
  if (r.rt_guard.throws_counted) {
    EXPECT_EQ(r.rt_guard.throws, 0u);
  }
  EXPECT_EQ(r.rt_guard.locks_counted, !vfix::test::kSanitized);
  EXPECT_EQ(r.rt_guard.throws_counted, !vfix::test::kSanitized);
}

// Negative controls: the same measurement must see a violation.
struct Offender : vfix::TickHandler {
  enum Kind { allocate, lock, raise } kind;
  explicit Offender(Kind k) : kind(k) {}
  void read(const TickContext&) noexcept override {}
  void evaluate(const TickContext&) noexcept override {
    switch (kind) {
      case allocate: {
        // The classic mistake: a container growing in the haptic thread.
        // noexcept: an allocation failure here would terminate, as it should.
        log.push_back(1.0);
        break;
      }
      case lock: {
        std::lock_guard<std::mutex> g(m);
        ++n;
        break;
      }
      case raise:
        try {
          throw 1;
        } catch (int) {
          ++n;
        }
        break;
    }
  }
  void write(const TickContext&) noexcept override {}
  std::vector<double> log;
  std::mutex m;
  int n = 0;
};

LoopReport run_offender(Offender::Kind kind) {
  Offender h(kind);
  LoopConfig c;
  c.rate_hz = 10000;
  c.max_ticks = 100;
  HapticLoop loop(c);
  return loop.run(h);
}

TEST(LoopRtGuard, AllocationInEvaluateIsReported) {
  const LoopReport r = run_offender(Offender::allocate);
  ASSERT_TRUE(r.rt_guard.available);
  EXPECT_EQ(r.ticks, 100u);
  // Doubling growth of 100 push_backs: capacities 1, 2, 4, ..., 128.
  EXPECT_EQ(r.rt_guard.allocations, 8u);
  EXPECT_EQ(r.rt_guard.frees, 7u);
}

TEST(LoopRtGuard, LockInEvaluateIsReported) {
  const LoopReport r = run_offender(Offender::lock);
  if (!r.rt_guard.locks_counted) GTEST_SKIP() << "lock counting is unavailable in sanitizer builds";
  EXPECT_EQ(r.rt_guard.locks, 100u);
}

TEST(LoopRtGuard, ThrowInEvaluateIsReported) {
  const LoopReport r = run_offender(Offender::raise);
  if (!r.rt_guard.throws_counted) GTEST_SKIP() << "throw counting is unavailable in sanitizer builds";
  EXPECT_EQ(r.rt_guard.throws, 100u);
  EXPECT_EQ(r.rt_guard.allocations, 100u) << "each exception object";
}

}  // namespace
