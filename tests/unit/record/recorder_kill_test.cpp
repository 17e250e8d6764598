// THE KILL TEST: a child records ~1 kHz samples stamped with the monotonic
// clock; the parent kill -9s it at a varying moment. Our reader must then
// recover the bag (unindexed, whole flushes only) with every sample intact
// and the newest no more than 100 ms older than the kill; python3-rosbag
// must read it after its standard recovery (reindex) with the same count.
//
// The margin: a sample that was never pushed cannot be on disk, so the
// bound is 100 ms behind the newest push the child made before the kill
// (the child publishes it in shared memory), not behind the kill itself; a
// child descheduled just before the kill is the machine's delay, not the
// recorder's. Plus 1 ms: the child's clock read precedes its push.
#include <gtest/gtest.h>

#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <atomic>
#include <csignal>
#include <thread>

#include "core/clock.hpp"
#include "record/bag_reader.hpp"
#include "record/recorder.hpp"
#include "record_support.hpp"

namespace vfix::record::test {
namespace {

struct Shared {
  std::atomic<int64_t> last_push_ns;
  std::atomic<uint64_t> pushed;
};

[[noreturn]] void record_until_killed(const std::filesystem::path& p, Shared* shared) {
  std::string error;
  auto rec = Recorder::start(p, {}, &error);
  if (!rec) ::_exit(3);
  int64_t next = monotonic_ns();
  for (uint64_t i = 0;; ++i) {
    const int64_t now = monotonic_ns();
    if (!rec->push(sample_at(i, static_cast<double>(now) * 1e-9))) ::_exit(4);
    shared->last_push_ns.store(now, std::memory_order_release);
    shared->pushed.store(i + 1, std::memory_order_release);
    next += 1'000'000;
    std::this_thread::sleep_for(std::chrono::nanoseconds(next - monotonic_ns()));
  }
}

struct KillResult {
  double age = 0;           // kill time - newest recovered sample, s
  double producer_gap = 0;  // kill time - newest push, s
  std::size_t recovered = 0;
  uint64_t pushed = 0;
};

KillResult kill_once(const std::filesystem::path& p, int delay_ms, const std::string& python) {
  KillResult r;
  void* mem = ::mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  EXPECT_NE(mem, MAP_FAILED);
  if (mem == MAP_FAILED) return r;
  auto* shared = new (mem) Shared{};
  const pid_t pid = ::fork();
  EXPECT_GE(pid, 0);
  if (pid == 0) record_until_killed(p, shared);
  const int64_t deadline = monotonic_ns() + 5'000'000'000;
  while (shared->pushed.load(std::memory_order_acquire) == 0 && monotonic_ns() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  const int64_t last_push = shared->last_push_ns.load(std::memory_order_acquire);
  r.pushed = shared->pushed.load(std::memory_order_acquire);
  const int64_t kill_ns = monotonic_ns();
  EXPECT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  EXPECT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
      << "the child ended by itself, status " << status << " (3: start failed, 4: ring full)";
  ::munmap(mem, sizeof(Shared));
  r.producer_gap = static_cast<double>(kill_ns - last_push) * 1e-9;

  BagReadError error;
  const auto bag = read_bag(p, &error);
  EXPECT_TRUE(bag) << error.text();
  if (!bag) return r;
  EXPECT_FALSE(bag->indexed);
  r.recovered = bag->samples.size();
  EXPECT_GT(r.recovered, 0u);
  if (r.recovered == 0) return r;
  for (std::size_t i = 0; i < bag->samples.size(); ++i) {
    const ExplorationSample& s = bag->samples[i];
    const auto want = as_read(sample_at(i, s.t));
    EXPECT_EQ(s.tool_position_W, want.tool_position_W) << "sample " << i;
    EXPECT_EQ(s.tool_orientation_W, want.tool_orientation_W) << "sample " << i;
    EXPECT_EQ(s.force_W, want.force_W) << "sample " << i;
    EXPECT_EQ(s.in_contact, want.in_contact) << "sample " << i;
    EXPECT_EQ(s.contact_W, want.contact_W) << "sample " << i;
    if (i) {
      EXPECT_GT(s.t, bag->samples[i - 1].t) << "sample " << i;
    }
  }
  r.age = static_cast<double>(kill_ns) * 1e-9 - bag->samples.back().t;
  EXPECT_LE(r.age, 0.100 + r.producer_gap + 0.001)
      << "newest recovered sample " << r.age * 1e3 << " ms before the kill, newest push "
      << r.producer_gap * 1e3 << " ms before it";

  if (!python.empty()) {
    // rosbag reindex changes the file: it gets a copy.
    const auto copy = p.string() + ".reindexed.bag";
    std::filesystem::copy_file(p, copy, std::filesystem::copy_options::overwrite_existing);
    std::string out;
    const int rc = run_command(python + " " + check_bag_script() + " " + copy + " --reindex --samples " +
                                   std::to_string(r.recovered),
                               &out);
    EXPECT_EQ(rc, 0) << out;
  }
  return r;
}

TEST(RecorderKill, AKilledRecorderLeavesABagReadableUpToItsLastFlush) {
  ScratchDir dir;
  const std::string python = python_with_rosbag();
  if (python.empty()) std::printf("[ info ] python3-rosbag absent: rosbag's recovery not checked\n");
  double worst = 0;
  for (int run = 0; run < 6; ++run) {
    SCOPED_TRACE("run " + std::to_string(run));
    // Kills spread over the flush period's phase, not only its start.
    const int delay_ms = 250 + 137 * run;
    const KillResult r = kill_once(dir / ("kill" + std::to_string(run) + ".bag"), delay_ms, python);
    worst = std::max(worst, r.age);
    std::printf("[ info ] kill after %4d ms: %5zu of %5llu samples recovered, newest %.1f ms before "
                "the kill (newest push %.1f ms before it)\n",
                delay_ms, r.recovered, static_cast<unsigned long long>(r.pushed), r.age * 1e3,
                r.producer_gap * 1e3);
  }
  std::printf("[ info ] worst age of the newest recovered sample: %.1f ms\n", worst * 1e3);
}

// A full disk, made by a file-size limit in a child process: the recorder
// thread reports it through status(), the haptic side keeps returning at
// once, and the bag stays readable up to its last flush.
TEST(Recorder, AWriteFailureIsAStatusNotAStall) {
  ScratchDir dir;
  const auto p = dir / "full.bag";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);  // EFBIG from write(2) instead of a signal
    const rlimit lim{256 * 1024, 256 * 1024};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    std::string error;
    auto rec = Recorder::start(p, {}, &error);
    if (!rec) ::_exit(10);
    for (uint64_t i = 0; i < 3000 && rec->state() == RecorderState::recording; ++i) {
      rec->push(sample_at(i, 1.0 + 0.001 * static_cast<double>(i)));
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    const auto st = rec->status();
    if (st.state != RecorderState::failed) ::_exit(11);
    if (st.error.find("full.bag: write: File too large") == std::string::npos) ::_exit(12);
    // Still never waits: the ring is drained (and the samples counted lost).
    for (uint64_t i = 0; i < 20000; ++i) rec->push(sample_at(i, 1.0));
    if (rec->stop(&error)) ::_exit(13);
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << "10 start, 11 not failed, 12 message, 13 stop";
  BagReadError read_error;
  const auto bag = read_bag(p, &read_error);
  ASSERT_TRUE(bag) << read_error.text();
  EXPECT_FALSE(bag->indexed);
  EXPECT_GT(bag->samples.size(), 100u);
  EXPECT_LE(bag->file_bytes, 256u * 1024);
  EXPECT_TRUE(bag->truncated_tail) << "the failed write left part of a flush";
}

}  // namespace
}  // namespace vfix::record::test
