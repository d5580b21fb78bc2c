#pragma once
// The sweep's jobs (pours and cases, one folder each), what a folder holds
// already, and the child processes that run them.
#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

#include "sweep/spec.hpp"

namespace fiberdem::app::sweep {

struct Job {
  std::string name;
  fs::path dir;
  int replicate = 1;
  bool is_pour = false;
  int pour_index = -1;  // index of this case's pour job
  std::string case_name;
  std::string knob;
  fs::path scene;
  std::vector<Override> sets;  // in order; the sweep's own (seed, packing.from) last
  // Scheduling state.
  enum class State { pending, running, done, failed } state = State::pending;
  std::string note;
  pid_t pid = 0;
  int rank = 0;  // the MPI rank running it (0: this process)
  std::chrono::steady_clock::time_point t0;
  std::vector<std::string> specs() const {
    std::vector<std::string> v;
    for (const auto& o : sets) v.push_back(o.spec());
    return v;
  }
};

// The pours (one per replicate and distinct set of pour overrides) first,
// then the cases: the product of the blocks, times the replicates.
std::vector<Job> make_jobs(const Spec& s, const fs::path& dir);

struct DirState {
  enum Kind { fresh, finished, failed, resumable, conflict } kind = fresh;
  std::string status, message;
};

// What the job's folder holds: nothing, a finished or failed run, a
// checkpoint to resume, or a run of other settings.
DirState inspect(const Job& j);

// The `fiberdem run` arguments of a job in state d.
std::vector<std::string> run_args(const Job& j, const DirState& d, int threads);

// DIR/logs/<name>.log and DIR/logs/<name>.lock ('/' of pour names as '_').
fs::path log_path(const fs::path& dir, const Job& j);
fs::path case_lock_path(const fs::path& dir, const Job& j);
// True when another process holds the case lock: a `fiberdem run` of this
// case started by an earlier sweep (a killed sweep's or MPI rank's child
// finishing its checkpoint) is still running. It is a flock(2), taken by
// the child process itself, so it ends with the run, on any host of a
// shared filesystem with flock support (local, NFSv4, Lustre -o flock).
bool case_running_elsewhere(const fs::path& lock);

// This executable (the cases run as `fiberdem run` child processes).
std::string self_exe();
// Starts exe with args in the folder cwd ("": this process's), stdout and
// stderr appended to log; the child holds the case lock until it ends.
pid_t launch(const std::string& exe, const std::vector<std::string>& args, const fs::path& log,
             const fs::path& lock, const std::string& cwd = "");
// "exit 3", "killed by signal 9" for a waitpid status.
std::string describe_exit(int status);
// The last line of log that starts with "error:" ("" if none).
std::string last_error_line(const fs::path& log);

}  // namespace fiberdem::app::sweep
