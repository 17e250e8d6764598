// Every `vfix` command that opens a file the user names, against each kind
// of file that is not a regular one: a FIFO (opening it blocks until a
// writer comes), a bound UNIX socket, a character device (/dev/null, behind
// a name with the extension the command wants) and a directory. Each must
// exit non-zero, at once, with a message naming the file and what it is
// ("fifo.stl: is a FIFO, not a regular file"). Each command runs as a child
// in a process group of its own, killed (and the case failed) if it is still
// running after kDeadline: a command that hangs fails this test instead of
// hanging it.
//
// The inputs and the outputs of every command are covered: a FIFO given as
// an output blocks the open as well, and a device given as an output of a
// command that replaces its file by a rename would be replaced.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "record/bag_writer.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

constexpr auto kDeadline = std::chrono::seconds(10);

struct Outcome {
  bool finished = false;  // false: still running at the deadline, killed
  int code = -1;          // the exit status; -1 if it did not exit
  double seconds = 0;
  std::string out;        // stdout and stderr
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `vfix` with `args` (no shell), stdin from /dev/null, stdout and stderr
// into `log`; killed with its process group after kDeadline.
Outcome run_bounded(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> words{VFIX_BINARY};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);  // its own group: its children die with it
  pid_t pid = -1;
  const auto start = std::chrono::steady_clock::now();
  const int rc = posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&fa);
  Outcome o;
  if (rc != 0) {
    o.out = std::string("posix_spawn: ") + std::strerror(rc);
    return o;
  }
  int status = 0;
  for (;;) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) {
      o.finished = true;
      break;
    }
    if (std::chrono::steady_clock::now() - start > kDeadline) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  o.code = o.finished && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = slurp(log);
  return o;
}

enum class Kind { fifo, socket, device, directory };

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::fifo: return "fifo";
    case Kind::socket: return "socket";
    case Kind::device: return "device";
    case Kind::directory: return "directory";
  }
  return "?";
}

// What the refusal must say of it.
const char* kind_text(Kind k) {
  switch (k) {
    case Kind::fifo: return "is a FIFO, not a regular file";
    case Kind::socket: return "is a UNIX socket, not a regular file";
    case Kind::device: return "is a character device, not a regular file";
    case Kind::directory: return "is a directory, not a regular file";
  }
  return "?";
}

// One command: its arguments, where "@EXT" is the special file of the
// kind under test named KIND.EXT (the extension the command expects).
struct Case {
  const char* what;
  std::vector<std::string> args;
};

class SpecialFiles : public ::testing::TestWithParam<Kind> {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "vfix-special-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr) << std::strerror(errno);
    dir_ = pattern;
    // Good files, for the other arguments of a command.
    std::ofstream(dir_ / "good.xyz") << "0 0 0\n10 0 0\n0 10 0\n0 0 10\n10 10 0\n10 0 10\n";
    vfix::record::BagWriter w;
    std::string error;
    ASSERT_TRUE(w.open(dir_ / "good.bag", &error)) << error;
    for (int i = 0; i < 20; ++i) {
      vfix::record::ExplorationSample s;
      s.t = 1 + 0.001 * i;
      s.tool_orientation_W = {0, 0, 0, 1};
      ASSERT_TRUE(w.add(s, &error)) << error;
    }
    ASSERT_TRUE(w.close(&error)) << error;
  }
  void TearDown() override {
    for (int fd : sockets_) ::close(fd);
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  // KIND.EXT in the scratch directory, made once.
  std::string special(const std::string& ext) {
    const Kind k = GetParam();
    const fs::path p = dir_ / (std::string(kind_name(k)) + "." + ext);
    if (fs::exists(fs::symlink_status(p))) return p.string();
    switch (k) {
      case Kind::fifo:
        EXPECT_EQ(::mkfifo(p.c_str(), 0600), 0) << p << ": " << std::strerror(errno);
        break;
      case Kind::socket: {
        const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
        sockaddr_un a{};
        a.sun_family = AF_UNIX;
        EXPECT_LT(p.native().size(), sizeof a.sun_path) << p;
        std::strncpy(a.sun_path, p.c_str(), sizeof a.sun_path - 1);
        EXPECT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0)
            << p << ": " << std::strerror(errno);
        EXPECT_EQ(::listen(fd, 1), 0) << std::strerror(errno);
        sockets_.push_back(fd);
        break;
      }
      case Kind::device:
        fs::create_symlink("/dev/null", p);
        break;
      case Kind::directory:
        fs::create_directory(p);
        break;
    }
    return p.string();
  }

  // A script (under a name of its own) whose text names the special file.
  std::string script(const std::string& name, const std::string& statement) {
    const fs::path p = dir_ / (std::string(kind_name(GetParam())) + "-" + name + ".vfx");
    std::ofstream(p) << statement << "\ndevice master = sim_master()\n"
                     << "mode m = position_following()\n";
    return p.string();
  }

  std::string good(const std::string& name) const { return (dir_ / name).string(); }

  // Each case with its "@EXT" arguments replaced by the special file.
  std::vector<Case> cases() {
    const std::string phantom = std::string(VFIX_ASSETS) + "/phantom.stl";
    const std::string path_csv = std::string(VFIX_ASSETS) + "/ablation-path.csv";
    const std::string plugin = std::string(VFIX_BUILD_PLUGIN_DIR) + "/surface_following.so";
    std::vector<Case> cs = {
        // Inputs.
        {"mesh info", {"mesh", "info", "@stl"}},
        {"register --fixed", {"register", "--fixed", "@xyz", "--moving", good("good.xyz")}},
        {"register --moving", {"register", "--fixed", good("good.xyz"), "--moving", "@xyz"}},
        {"explore info", {"explore", "info", "@bag"}},
        {"explore export", {"explore", "export", "@bag", "--csv", good("out.csv")}},
        {"explore calibrate BAG", {"explore", "calibrate", "@bag", "--surface", phantom}},
        {"plot BAG", {"plot", "@bag", "--out", good("plot.png")}},
        {"view BAG", {"view", "@bag", "--view", "127.0.0.1:0", "--once"}},
        {"explore calibrate --surface",
         {"explore", "calibrate", good("good.bag"), "--surface", "@stl"}},
        {"check SCRIPT", {"check", "@vfx"}},
        {"run SCRIPT", {"run", "--no-rt", "--sim-time", "@vfx"}},
        {"check, a script's mesh()", {"check", "<mesh>"}},
        {"run, a script's mesh()", {"run", "--no-rt", "--sim-time", "<mesh>"}},
        {"check, a script's curve()", {"check", "<curve>"}},
        {"check, a script's include", {"check", "<include>"}},
        {"run --model", {"run", "--no-rt", "--sim-time", "--seconds", "0.1", "--model", "m=@stl"}},
        {"run --curve", {"run", "--no-rt", "--sim-time", "--seconds", "0.1", "--curve", "c=@csv"}},
        {"conform PLUGIN", {"conform", "@so"}},
        {"conform --mesh", {"conform", "--mesh", "@stl", "--curve", path_csv, plugin}},
        {"conform --curve", {"conform", "--mesh", phantom, "--curve", "@csv", plugin}},
        {"emulate slave --environment",
         {"emulate", "slave", "--environment", "@stl", "--port", "0", "--duration", "1"}},
        // Outputs.
        {"run --record", {"run", "--no-rt", "--sim-time", "--seconds", "0.1", "--record", "@bag"}},
        {"explore export --csv", {"explore", "export", good("good.bag"), "--csv", "@csv"}},
        {"plot --out", {"plot", good("good.bag"), "--out", "@png"}},
        {"register --out",
         {"register", "--fixed", good("good.xyz"), "--moving", good("good.xyz"), "--out", "@xyz"}},
        {"register --plot",
         {"register", "--fixed", good("good.xyz"), "--moving", good("good.xyz"), "--plot", "@png"}},
        {"bench --csv", {"bench", "--sizes", "10k", "--seconds", "0.1", "--csv", "@csv"}},
    };
    for (Case& c : cs) {
      std::vector<std::string> args;
      for (const std::string& a : c.args) {
        const auto at = a.find('@');
        if (at != std::string::npos) {
          args.push_back(a.substr(0, at) + special(a.substr(at + 1)));
        } else if (a == "<mesh>") {
          args.push_back(script("mesh", "model s = mesh(\"" + special("stl") + "\", units: mm)"));
        } else if (a == "<curve>") {
          args.push_back(script("curve", "curve p = curve(\"" + special("csv") + "\", units: mm)"));
        } else if (a == "<include>") {
          args.push_back(script("include", "include \"" + special("vfx") + "\""));
        } else {
          args.push_back(a);
        }
      }
      c.args = std::move(args);
    }
    return cs;
  }

  fs::path dir_;
  std::vector<int> sockets_;
};

TEST_P(SpecialFiles, EveryCommandRefusesItAtOnceAndSaysWhatItIs) {
  const Kind k = GetParam();
  double slowest = 0;
  std::string slowest_what;
  for (const Case& c : cases()) {
    std::string line = "vfix";
    for (const std::string& a : c.args) line += " " + a;
    SCOPED_TRACE(std::string(c.what) + ": " + line);
    const Outcome o = run_bounded(c.args, dir_ / "log.txt");
    // Every case is tried, so that a failure lists every command that hangs.
    EXPECT_TRUE(o.finished) << "still running after " << kDeadline.count()
                            << " s (killed): it hangs on " << kind_name(k) << "\n"
                            << o.out;
    if (!o.finished) continue;
    EXPECT_NE(o.code, 0) << o.out;
    EXPECT_NE(o.out.find(kind_text(k)), std::string::npos) << o.out;
    // The file is named: "KIND.EXT" (the DSL quotes it as written).
    EXPECT_NE(o.out.find(std::string(kind_name(k)) + "."), std::string::npos) << o.out;
    EXPECT_EQ(o.out.find("Aborted"), std::string::npos) << o.out;
    if (o.seconds > slowest) {
      slowest = o.seconds;
      slowest_what = c.what;
    }
  }
  // The deadline is the bound; this only shows how far from it a refusal is.
  std::printf("[ info ] %s: slowest refusal %.2f s (%s)\n", kind_name(k), slowest,
              slowest_what.c_str());
}

INSTANTIATE_TEST_SUITE_P(Kinds, SpecialFiles,
                         ::testing::Values(Kind::fifo, Kind::socket, Kind::device, Kind::directory),
                         [](const ::testing::TestParamInfo<Kind>& i) {
                           return std::string(kind_name(i.param));
                         });

// The devices themselves, by their own names, where a command takes any
// name: refused, not read (/dev/zero never ends).
TEST(SpecialFilesByName, DevZeroAndDevNullAreRefusedWithoutBeingRead) {
  const fs::path log = fs::temp_directory_path() / ("vfix-special-" + std::to_string(::getpid()));
  for (const char* dev : {"/dev/zero", "/dev/null"}) {
    for (const std::vector<std::string>& args :
         std::vector<std::vector<std::string>>{{"explore", "info", dev},
                                               {"check", dev},
                                               {"run", "--no-rt", "--sim-time", dev}}) {
      SCOPED_TRACE(args[0] + " " + dev);
      const Outcome o = run_bounded(args, log);
      ASSERT_TRUE(o.finished) << o.out;
      EXPECT_NE(o.code, 0) << o.out;
      EXPECT_NE(o.out.find(std::string(dev)), std::string::npos) << o.out;
      EXPECT_NE(o.out.find("is a character device, not a regular file"), std::string::npos) << o.out;
    }
  }
  std::error_code ec;
  fs::remove(log, ec);
}

}  // namespace
