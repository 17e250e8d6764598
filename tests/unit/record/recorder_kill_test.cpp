// THE KILL TEST: a child records ~1 kHz samples stamped with the monotonic
// clock; the parent kill -9s it at a varying moment. Our reader must then
// recover the bag (unindexed, whole flushes only) with every sample intact
// and in order; python3-rosbag must read it after its standard recovery
// (reindex) with the same count (skipped, and reported so, when
// python3-rosbag is not installed). How old the newest recovered sample is
// (the 100 ms promise) is a timing bound: tests/timing checks it, alone.
//
// The moment of the kill is a number of samples the child has pushed (kill
// after 250 + 137 k of them: spread over the flush period's phase), waited
// for, not slept for: a loaded machine delays the kill, it cannot move it.
#include <gtest/gtest.h>

#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <thread>

#include "core/clock.hpp"
#include "kill_support.hpp"
#include "record/bag_reader.hpp"
#include "record/recorder.hpp"
#include "record_support.hpp"

namespace vfix::record::test {
namespace {

// Every recovered sample is the one that was pushed, in order.
void expect_intact(const KillResult& r) {
  ASSERT_TRUE(r.killed && r.why.empty()) << r.why;
  ASSERT_TRUE(r.bag) << r.read_error.text();
  EXPECT_FALSE(r.bag->indexed);
  ASSERT_GT(r.bag->samples.size(), 0u);
  EXPECT_LE(r.bag->samples.size(), r.pushed);
  for (std::size_t i = 0; i < r.bag->samples.size(); ++i) {
    const ExplorationSample& s = r.bag->samples[i];
    const auto want = as_read(sample_at(i, s.t));
    EXPECT_EQ(s.tool_position_W, want.tool_position_W) << "sample " << i;
    EXPECT_EQ(s.tool_orientation_W, want.tool_orientation_W) << "sample " << i;
    EXPECT_EQ(s.force_W, want.force_W) << "sample " << i;
    EXPECT_EQ(s.in_contact, want.in_contact) << "sample " << i;
    EXPECT_EQ(s.contact_W, want.contact_W) << "sample " << i;
    if (i) {
      EXPECT_GT(s.t, r.bag->samples[i - 1].t) << "sample " << i;
    }
  }
}

TEST(RecorderKill, AKilledRecorderLeavesABagReadableUpToItsLastFlush) {
  ScratchDir dir;
  for (int run = 0; run < 6; ++run) {
    SCOPED_TRACE("run " + std::to_string(run));
    const uint64_t kill_after_samples = 250 + 137 * static_cast<uint64_t>(run);
    const KillResult r = kill_after(dir / ("kill" + std::to_string(run) + ".bag"), kill_after_samples);
    expect_intact(r);
    std::printf("[ info ] kill after %4llu samples: %5zu of %5llu recovered, newest %.1f ms before "
                "the kill\n",
                static_cast<unsigned long long>(kill_after_samples),
                r.bag ? r.bag->samples.size() : 0, static_cast<unsigned long long>(r.pushed),
                r.age() * 1e3);
  }
}

TEST(RecorderKill, RosbagRecoversTheKilledBag) {
  const std::string python = python_with_rosbag();
  if (python.empty()) GTEST_SKIP() << "python3-rosbag is not installed (build.sh installs it)";
  ScratchDir dir;
  const auto p = dir / "kill.bag";
  const KillResult r = kill_after(p, 600);
  expect_intact(r);
  ASSERT_FALSE(HasFailure());
  // rosbag reindex changes the file: it gets a copy.
  const auto copy = p.string() + ".reindexed.bag";
  std::filesystem::copy_file(p, copy, std::filesystem::copy_options::overwrite_existing);
  std::string out;
  const int rc = run_command(python + " " + check_bag_script() + " " + copy + " --reindex --samples " +
                                 std::to_string(r.bag->samples.size()),
                             &out);
  EXPECT_EQ(rc, 0) << out;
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
    // Until the recorder thread has hit the limit (a deadline, not a count
    // of pushes, bounds it: a loaded machine delays the recorder's writes).
    // The short pause keeps the ring from filling before the disk does.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    for (uint64_t i = 0; rec->state() == RecorderState::recording &&
                         std::chrono::steady_clock::now() < deadline;
         ++i) {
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
