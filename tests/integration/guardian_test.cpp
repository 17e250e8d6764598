// The guardian end to end: a `vfix run` commanding an emulated dVRK MTM
// (which, like the real one, keeps its last servo_ci for ever) is killed
// (SIGKILL), crashes (SIGSEGV) or is stopped (SIGSTOP) while the arm holds
// a non-zero impedance; the guardian, a process of its own, must put the
// zero impedance on the wire, from vfix's own socket. Without it nothing
// would: the plugin's no-write watchdog is a thread of the process that
// died. The delay from the last heartbeat to the zero is a benchmark's
// figure (vfix_guardian_bench), not this test's.
#include "integration/emulator_process.hpp"
#include "support/guarded_session.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>

namespace {

using vfix::test::GuardedOutcome;
using vfix::test::GuardedSession;


void expect_zeroed(const GuardedOutcome& r, const char* what) {
  EXPECT_TRUE(r.commanded) << what << ": the arm held no impedance before\n" << r.output;
  EXPECT_TRUE(r.zeroed) << what << ": no zero servo_ci reached the arm\n" << r.output;
  EXPECT_TRUE(r.reported) << what << ": the guardian did not say what it sent\n" << r.output;
  EXPECT_GE(r.delay_ms, 0.0) << what << "\n" << r.output;
}

class Guardian : public ::testing::TestWithParam<int> {};

TEST_P(Guardian, ZeroesTheArmWhenVfixStopsBeating) {
  const int signal = GetParam();
  for (int round = 0; round < 3; ++round) {
    GuardedSession s(VFIX_BINARY, vfix::test::free_udp_port());
    ASSERT_TRUE(s.started()) << s.error();
    ASSERT_TRUE(s.wait_commanded(20.0)) << "vfix never commanded the arm\n" << s.output();
    const GuardedOutcome r = s.hit(signal);
    expect_zeroed(r, strsignal(signal));
    std::printf("[ info ] %s: zero %.3f ms after the last heartbeat\n", strsignal(signal),
                r.delay_ms);
    if (signal == SIGSTOP) {
      // Continued, vfix takes the arm back under the devices' own rules
      // (as after one of their watchdogs), and its report says the
      // guardian had to step in.
      ::kill(s.pid(), SIGCONT);
      EXPECT_TRUE(s.wait_commanded(10.0)) << "vfix did not take the arm back\n" << s.output();
      ::kill(s.pid(), SIGTERM);
      EXPECT_EQ(s.wait_exit(), 0) << s.output();
      EXPECT_NE(s.output().find("the guardian sent the devices zero"), std::string::npos)
          << s.output();
    } else {
      // Under ASan a SIGSEGV is reported and exits 1; either way vfix is gone.
      const int code = s.wait_exit();
      if (signal == SIGKILL) EXPECT_EQ(code, 128 + signal) << s.output();
      else EXPECT_NE(code, 0) << s.output();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Signals, Guardian, ::testing::Values(SIGKILL, SIGSEGV, SIGSTOP),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return std::string(sigabbrev_np(i.param));
                         });

TEST(GuardianService, ALabsServiceCoversASessionToo) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vfix-guardian-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string socket_path = (dir / "guardian.sock").string();
  const std::string guardian =
      (std::filesystem::path(VFIX_BINARY).parent_path() / "vfix-guardian").string();
  const pid_t service = ::fork();
  if (service == 0) {
    ::execl(guardian.c_str(), guardian.c_str(), "--listen", socket_path.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ASSERT_GT(service, 0);
  struct stat st {};
  for (int i = 0; i < 500 && ::stat(socket_path.c_str(), &st) != 0; ++i) ::usleep(10'000);
  ASSERT_EQ(::stat(socket_path.c_str(), &st), 0) << "the service did not listen";
  {
    GuardedSession s(VFIX_BINARY, vfix::test::free_udp_port(), "--guardian " + socket_path);
    ASSERT_TRUE(s.started()) << s.error();
    ASSERT_TRUE(s.wait_commanded(20.0)) << s.output();
    ::kill(s.pid(), SIGKILL);
    s.wait_exit();
    // The service's log is its own stderr (this test's): the arm is the witness.
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (s.emulator().zero_since_ns() == 0 && std::chrono::steady_clock::now() < until)
      ::usleep(200);
    EXPECT_NE(s.emulator().zero_since_ns(), 0) << "the service sent no zero\n" << s.output();
  }
  // The service outlives its sessions, and stops on SIGTERM.
  int status = 0;
  EXPECT_EQ(::waitpid(service, &status, WNOHANG), 0) << "the service ended with its session";
  ::kill(service, SIGTERM);
  ASSERT_EQ(::waitpid(service, &status, 0), service);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  std::filesystem::remove_all(dir);
}

TEST(GuardianStop, ANormalEndSendsNothingAndLeavesNoGuardian) {
  GuardedSession s(VFIX_BINARY, vfix::test::free_udp_port(), "", 1.5);
  ASSERT_TRUE(s.started()) << s.error();
  ASSERT_TRUE(s.wait_commanded(20.0)) << s.output();
  // Ended by the run's duration: vfix's own last tick zeroes the arm, and
  // the guardian, told goodbye, sends nothing.
  const int code = s.wait_exit();
  EXPECT_EQ(code, 0) << s.output();
  EXPECT_NE(s.emulator().zero_since_ns(), 0) << "vfix left the arm commanded\n" << s.output();
  EXPECT_EQ(s.output().find("vfix-guardian: session"), std::string::npos) << s.output();
}

TEST(GuardianOff, TheDeviceSaysNothingCoversItAndNoGuardianRuns) {
  GuardedSession s(VFIX_BINARY, vfix::test::free_udp_port(), "--guardian off");
  ASSERT_TRUE(s.started()) << s.error();
  ASSERT_TRUE(s.wait_commanded(20.0)) << s.output();
  const std::string out = s.output();
  EXPECT_NE(out.find("no guardian runs: if vfix dies the arm keeps its last servo_ci"),
            std::string::npos)
      << out;
  EXPECT_EQ(out.find("the guardian (pid"), std::string::npos) << out;
}

TEST(GuardianOff, AServiceThatIsNotThereFailsTheDevicesConfigure) {
  GuardedSession s(VFIX_BINARY, vfix::test::free_udp_port(),
                   "--guardian /nonexistent/vfix-guardian.sock");
  ASSERT_TRUE(s.started()) << s.error();
  EXPECT_EQ(s.wait_exit(), 1) << s.output();
  EXPECT_NE(s.output().find("the guardian gives no slot: cannot reach the guardian at "
                            "/nonexistent/vfix-guardian.sock"),
            std::string::npos)
      << s.output();
}

}  // namespace
