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

// This executable (the cases run as `fiberdem run` child processes).
std::string self_exe();
// Starts exe with args, stdout and stderr appended to log.
pid_t launch(const std::string& exe, const std::vector<std::string>& args, const fs::path& log);
// "exit 3", "killed by signal 9" for a waitpid status.
std::string describe_exit(int status);
// The last line of log that starts with "error:" ("" if none).
std::string last_error_line(const fs::path& log);

}  // namespace fiberdem::app::sweep
