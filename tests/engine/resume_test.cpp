// Kill and resume through the real executable: `fiberdem run` is stopped
// mid-run (SIGKILL after a checkpoint exists, or SIGINT/SIGTERM, which must
// write a checkpoint and exit cleanly with status INTERRUPTED), resumed with
// `fiberdem run --resume DIR`, and its nodes.csv (17 significant digits)
// must be byte-identical to that of an uninterrupted run.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path work = ENGINE_TEST_WORK;

// 60 short fibers poured into a small box: ~15,000 steps, a few seconds on
// one thread, a checkpoint every 1,000 steps. A box of four planes: the
// same pour in the cylinder hit the chord bug of cylinder_chord_test.cpp
// (NaN at step 8330) before it was fixed.
constexpr const char* scene_text = R"(
[simulation]
dt = 1e-5
duration = 0.15
gravity = [0, 0, -50]
global_damping = 10.0
seed = 5
[output]
interval = 0.005
checkpoint_interval = 0.01
vtk = false
[[materials]]
name = "m"
contact_damping = 0.1
bond_damping = 0.05
[contact]
fiber_fiber = true
mu_ff = 0.8
mu_fw = 0.5
[[walls]]
name = "bottom"
type = "plane"
point = [0, 0, 0]
normal = [0, 0, 1]
[[walls]]
name = "xlo"
type = "plane"
point = [-0.012, 0, 0]
normal = [1, 0, 0]
[[walls]]
name = "xhi"
type = "plane"
point = [0.012, 0, 0]
normal = [-1, 0, 0]
[[walls]]
name = "ylo"
type = "plane"
point = [0, -0.012, 0]
normal = [0, 1, 0]
[[walls]]
name = "yhi"
type = "plane"
point = [0, 0.012, 0]
normal = [0, -1, 0]
[packing]
count = 60
batch = 5
material = "m"
length = 0.02
radius = 0.001
nodes = 4
column_fraction = 0.15
gap = 1e-4
container_radius = 0.011
)";

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    std::vector<char*> argv;
    std::string exe = FIBERDEM_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int wait_status(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return st;
}

// Runs to completion; returns the exit code.
int run(const std::vector<std::string>& args, const fs::path& log) {
  const int st = wait_status(spawn(args, log));
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

class KillAndResume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(work);
    fs::create_directories(work);
    std::ofstream(work / "pour.toml") << scene_text;
    ASSERT_EQ(run({"run", (work / "pour.toml").string(), "--out", (work / "ref").string(), "-q", "-j", "1"},
                  work / "ref.log"),
              0)
        << read_all(work / "ref.log");
    reference_ = read_all(work / "ref" / "nodes.csv");
    ASSERT_FALSE(reference_.empty());
  }

  // Starts a run, waits until it has written a checkpoint, sends `sig`.
  // Returns the wait status.
  static int interrupted_run(const std::string& name, int sig) {
    const fs::path dir = work / name;
    const pid_t pid = spawn({"run", (work / "pour.toml").string(), "--out", dir.string(), "-q", "-j", "1"},
                            work / (name + ".log"));
    const auto t0 = std::chrono::steady_clock::now();
    while (!fs::exists(dir / "checkpoint.bin") &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    // Into the middle of the next checkpoint interval.
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    kill(pid, sig);
    return wait_status(pid);
  }

  static void expect_resumes_to_reference(const std::string& name) {
    const fs::path dir = work / name;
    ASSERT_FALSE(fs::exists(dir / "summary.json") && read_all(dir / "summary.json").find("SUCCESS") != std::string::npos)
        << "the run finished before it was interrupted: make the scene longer";
    ASSERT_EQ(run({"run", "--resume", dir.string(), "-q"}, work / (name + "_resume.log")), 0)
        << read_all(work / (name + "_resume.log"));
    const std::string got = read_all(dir / "nodes.csv");
    EXPECT_EQ(got.size(), reference_.size());
    EXPECT_TRUE(got == reference_) << name << ": resumed nodes.csv differs from the uninterrupted run";
  }

  static std::string reference_;
};
std::string KillAndResume::reference_;

TEST_F(KillAndResume, SigkillAfterCheckpointResumesToIdenticalBytes) {
  const int st = interrupted_run("killed", SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) << "the run was not killed (status " << st << ")";
  EXPECT_FALSE(fs::exists(work / "killed" / "summary.json"));
  expect_resumes_to_reference("killed");
}

TEST_F(KillAndResume, SigintWritesCheckpointExitsCleanlyAndResumes) {
  const int st = interrupted_run("sigint", SIGINT);
  ASSERT_TRUE(WIFEXITED(st)) << "SIGINT killed the process instead of stopping the run";
  EXPECT_EQ(WEXITSTATUS(st), 0);
  const std::string summary = read_all(work / "sigint" / "summary.json");
  EXPECT_NE(summary.find("\"INTERRUPTED\""), std::string::npos) << summary;
  expect_resumes_to_reference("sigint");
}

TEST_F(KillAndResume, SigtermWritesCheckpointExitsCleanlyAndResumes) {
  const int st = interrupted_run("sigterm", SIGTERM);
  ASSERT_TRUE(WIFEXITED(st)) << "SIGTERM killed the process instead of stopping the run";
  EXPECT_EQ(WEXITSTATUS(st), 0);
  const std::string summary = read_all(work / "sigterm" / "summary.json");
  EXPECT_NE(summary.find("\"INTERRUPTED\""), std::string::npos) << summary;
  expect_resumes_to_reference("sigterm");
}

}  // namespace
