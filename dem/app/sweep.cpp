// `fiberdem sweep SWEEP.toml`: parameter studies of one scene (docs/sweep.md).
// The parts: sweep/spec (the file), sweep/jobs (cases, folders, child
// processes), sweep/metrics and sweep/table (DIR/sweep.csv); this file runs
// the jobs.
#include "sweep.hpp"

#include <sys/file.h>
#include <sys/wait.h>

#include <fcntl.h>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "fiberdem/io/scene_io.hpp"
#include "sweep/jobs.hpp"
#include "sweep/spec.hpp"
#include "sweep/table.hpp"

namespace fiberdem::app {

namespace fs = std::filesystem;
using sweep::describe_exit;
using sweep::DirState;
using sweep::Job;
using sweep::last_error_line;
using sweep::launch;
using sweep::self_exe;
using sweep::Spec;

namespace {

volatile std::sig_atomic_t g_sweep_stop = 0;
extern "C" void on_sweep_signal(int) { g_sweep_stop = 1; }

// "3 cases x 2 replicates" (or the number of case runs when some [[cases]]
// run fewer replicates).
std::string count_of(const Spec& s, const std::vector<Job>& jobs) {
  const std::size_t ncases = static_cast<std::size_t>(
      std::count_if(jobs.begin(), jobs.end(), [](const Job& j) { return !j.is_pour; }));
  bool uneven = false;  // some [[cases]] run fewer replicates
  for (const auto& block : s.blocks)
    for (const auto& v : block)
      uneven = uneven || (v.replicates > 0 && v.replicates < s.replicates);
  return uneven ? std::to_string(ncases) + " case runs (up to " + std::to_string(s.replicates) +
                      " replicates)"
                : std::to_string(ncases / static_cast<std::size_t>(s.replicates)) + " cases x " +
                      std::to_string(s.replicates) + " replicate" + (s.replicates == 1 ? "" : "s");
}

// The `fiberdem run` arguments of a job.
std::vector<std::string> args_of(const Job& j, const DirState& d, int threads) {
  std::vector<std::string> a = {"run"};
  if (d.kind == DirState::resumable) {
    a.insert(a.end(), {"--resume", j.dir.string()});
  } else {
    a.insert(a.end(), {fs::absolute(j.scene).lexically_normal().string(), "--out", j.dir.string(),
                       "--force"});
    for (const auto& sp : j.specs()) a.insert(a.end(), {"--set", sp});
  }
  a.insert(a.end(), {"--threads", std::to_string(threads), "--quiet"});
  return a;
}

// The estimated cost of a job (estimate_run of `fiberdem check`). A case
// that starts from its pour's bed is estimated on a freshly placed packing
// (the bed does not exist before the sweep runs).
std::optional<RunEstimate> job_cost(const Job& j) {
  std::vector<std::string> specs = j.specs();
  for (int attempt = 0; attempt < 2; ++attempt) {
    try {
      return estimate_run(load_scene(j.scene, specs));
    } catch (const std::exception&) {
      std::erase_if(specs, [](const std::string& sp) { return sp.rfind("packing.from=", 0) == 0; });
    }
  }
  return std::nullopt;
}

void print_dry_run(const std::vector<Job>& jobs, const std::vector<DirState>& states, int threads) {
  double total = 0.0;
  std::size_t unknown = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const auto& j = jobs[i];
    const auto& d = states[i];
    if (d.kind == DirState::finished || d.kind == DirState::failed || d.kind == DirState::conflict) continue;
    if (const auto c = job_cost(j)) {
      total += c->seconds;
      std::printf("%-40s cost: %.0f steps to t = %.4g s, ~%.3g s on one idle core\n", j.name.c_str(), c->steps,
                  c->t_end, c->seconds);
    } else {
      ++unknown;
    }
  }
  std::printf("estimated cost: %.3g s = %.2f core-hours on idle cores%s (docs/performance.md; a shared machine "
              "is up to 2x slower)\n",
              total, total / 3600.0,
              unknown ? (", " + std::to_string(unknown) + " job(s) not estimated").c_str() : "");
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const auto& j = jobs[i];
    const auto& d = states[i];
    const char* what = d.kind == DirState::finished ? "skip (finished)"
                       : d.kind == DirState::failed ? "skip (failed before; --retry-failed reruns)"
                       : d.kind == DirState::resumable ? "resume"
                       : d.kind == DirState::conflict  ? "conflict (other settings in the folder)"
                                                       : "run";
    std::printf("%-40s %s\n  fiberdem", j.name.c_str(), what);
    for (const auto& a : args_of(j, d, threads)) std::printf(" %s", a.c_str());
    std::printf("\n");
  }
}

// The jobs of one sweep invocation run as child processes, njobs at a time,
// each case after its pour; SIGINT/SIGTERM stop them (they checkpoint).
class Runner {
 public:
  Runner(std::vector<Job>& jobs, const fs::path& dir, int threads, int njobs)
      : jobs_(jobs), dir_(dir), threads_(threads), njobs_(njobs), exe_(self_exe()) {}

  // Marks the jobs that are finished or failed before this sweep.
  void mark_known(const std::vector<DirState>& states) {
    for (std::size_t i = 0; i < jobs_.size(); ++i) {
      auto& j = jobs_[i];
      const auto& d = states[i];
      if (d.kind == DirState::finished) {
        j.state = Job::State::done;
        ++skipped_;
        std::printf("[skip] %s: finished\n", j.name.c_str());
      } else if (d.kind == DirState::failed || d.kind == DirState::conflict) {
        j.state = Job::State::failed;
        j.note =
            d.kind == DirState::failed ? "failed in an earlier sweep: " + d.message : d.message;
        std::printf("[FAILED] %s: %s\n", j.name.c_str(), j.note.c_str());
      }
    }
    std::fflush(stdout);
  }

  void run() {
    for (;;) {
      fail_orphans();
      if (g_sweep_stop && !stopping_) {
        stopping_ = true;
        std::printf("sweep: interrupted; stopping the running cases (they keep a checkpoint)\n");
        for (auto& j : jobs_)
          if (j.state == Job::State::running) kill(j.pid, SIGTERM);
      }
      start_ready();
      if (running_ == 0) break;
      // Poll (a signal between the stop check and a blocking wait would
      // otherwise go unnoticed until a case ends).
      int status = 0;
      const pid_t pid = waitpid(-1, &status, WNOHANG);
      if (pid <= 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        continue;
      }
      reap(pid, status);
    }
  }

  // The closing line; the exit code of the sweep.
  int report() const {
    int ok = 0, bad = 0;
    std::string bad_names;
    for (const auto& j : jobs_) {
      if (j.state == Job::State::done) {
        ++ok;
      } else {
        ++bad;
        bad_names += " " + j.name;
      }
    }
    std::printf(
        "sweep: %d of %zu jobs finished (%d skipped as finished, %d run now, %d failed now)%s%s\n",
        ok, jobs_.size(), skipped_, ran_, failed_, bad ? "; not finished:" : "", bad_names.c_str());
    std::printf("table: %s\n", (dir_ / "sweep.csv").string().c_str());
    return bad || stopping_ ? 1 : 0;
  }

 private:
  fs::path log_of(const Job& j) const {
    std::string n = j.name;
    std::replace(n.begin(), n.end(), '/', '_');
    return dir_ / "logs" / (n + ".log");
  }
  const Job& pour_of(const Job& j) const { return jobs_[static_cast<std::size_t>(j.pour_index)]; }

  // Cases whose pour failed cannot run.
  void fail_orphans() {
    for (auto& j : jobs_)
      if (j.state == Job::State::pending && j.pour_index >= 0 &&
          pour_of(j).state == Job::State::failed) {
        j.state = Job::State::failed;
        const Job& pj = pour_of(j);
        j.note = "not run: its pour (" + pj.name + ") " + (pj.note.empty() ? "failed" : pj.note);
        std::printf("[FAILED] %s: %s\n", j.name.c_str(), j.note.c_str());
      }
  }

  void start_ready() {
    for (std::size_t i = 0; i < jobs_.size() && running_ < njobs_ && !stopping_; ++i) {
      auto& j = jobs_[i];
      if (j.state != Job::State::pending) continue;
      if (j.pour_index >= 0 && pour_of(j).state != Job::State::done) continue;
      const DirState d = inspect(j);       // the pour may have finished meanwhile: fresh state
      if (d.kind == DirState::finished) {  // finished meanwhile (another process): keep it
        j.state = Job::State::done;
        ++skipped_;
        std::printf("[skip] %s: finished\n", j.name.c_str());
        continue;
      }
      if (d.kind == DirState::conflict) {
        j.state = Job::State::failed;
        j.note = d.message;
        std::printf("[FAILED] %s: %s\n", j.name.c_str(), d.message.c_str());
        continue;
      }
      const bool resume = d.kind == DirState::resumable;
      std::printf("[%s] %s\n", resume ? "resume" : "run", j.name.c_str());
      std::fflush(stdout);
      j.pid = launch(exe_, args_of(j, d, threads_), log_of(j));
      j.t0 = std::chrono::steady_clock::now();
      j.state = Job::State::running;
      ++running_;
      ++ran_;
    }
  }

  void reap(pid_t pid, int status) {
    for (auto& j : jobs_) {
      if (j.state != Job::State::running || j.pid != pid) continue;
      --running_;
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - j.t0).count();
      const DirState d = inspect(j);
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && d.kind == DirState::finished) {
        j.state = Job::State::done;
        std::printf("[done] %s: %s (%.1f s)\n", j.name.c_str(), d.status.c_str(), wall);
      } else if (d.status == "INTERRUPTED") {
        j.state = Job::State::failed;
        j.note = "interrupted (resumable)";
        std::printf("[interrupted] %s: checkpoint kept; run the sweep again to resume\n",
                    j.name.c_str());
      } else {
        j.state = Job::State::failed;
        std::string why = d.message.empty() ? last_error_line(log_of(j)) : d.message;
        j.note = describe_exit(status) + (why.empty() ? "" : ": " + why);
        ++failed_;
        std::printf("[FAILED] %s: %s (log: %s)\n", j.name.c_str(), j.note.c_str(),
                    log_of(j).string().c_str());
      }
      std::fflush(stdout);
    }
  }

  std::vector<Job>& jobs_;
  fs::path dir_;
  int threads_, njobs_;
  std::string exe_;
  int skipped_ = 0, ran_ = 0, failed_ = 0, running_ = 0;
  bool stopping_ = false;
};

// Takes the folder's lock (one sweep per folder at a time; the lock ends
// with the process).
void lock_folder(const fs::path& dir) {
  const int lock_fd = ::open((dir / "sweep.lock").c_str(), O_WRONLY | O_CREAT, 0644);
  if (lock_fd < 0 || flock(lock_fd, LOCK_EX | LOCK_NB) != 0)
    throw InputError(dir.string() + ": another fiberdem sweep is running in this folder");
}

}  // namespace

SweepPlan sweep_plan(const std::string& file, const std::string& out) {
  const Spec s = sweep::read_spec(fs::path(file));
  sweep::validate(s);
  SweepPlan plan;
  plan.title = s.title;
  plan.piston = s.piston;
  plan.dir = out.empty() ? (fs::path("out") / "sweeps" / s.file.stem()).string() : out;
  for (const Job& j : sweep::make_jobs(s, fs::path(plan.dir))) {
    if (j.is_pour) continue;
    SweepCase c;
    c.name = j.name;
    c.case_name = j.case_name;
    c.knob = j.knob;
    c.replicate = j.replicate;
    c.dir = j.dir.string();
    c.scene = j.scene.string();
    c.sets = j.specs();
    for (const auto& o : j.sets)
      if (o.key != "simulation.seed" && o.key != "packing.from")
        c.labels.push_back({o.key, o.label});
    plan.cases.push_back(c);
  }
  return plan;
}

int cmd_sweep(const SweepOptions& opt) {
  const Spec s = sweep::read_spec(fs::path(opt.file));
  sweep::validate(s);
  const fs::path dir =
      opt.out.empty() ? fs::path("out") / "sweeps" / s.file.stem() : fs::path(opt.out);
  std::vector<Job> jobs = sweep::make_jobs(s, dir);
  if (opt.jobs < 0) throw InputError("--jobs must be >= 1");
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int njobs = opt.jobs > 0 ? opt.jobs : std::max(1, hw / s.threads);
  std::printf("sweep %s: %s%s, %d at a time, %d thread%s each, in %s\n", s.title.c_str(),
              count_of(s, jobs).c_str(), s.pour ? " (each replicate from its own pour)" : "", njobs,
              s.threads, s.threads == 1 ? "" : "s", dir.string().c_str());

  if (opt.table_only) {
    for (auto& j : jobs) {
      const DirState d = inspect(j);
      if (d.kind == DirState::conflict)
        std::printf("[conflict] %s: %s\n", j.name.c_str(), d.message.c_str());
    }
    if (!fs::exists(dir)) throw InputError(dir.string() + ": no such sweep folder");
    sweep::write_table(s, jobs, dir);
    std::printf("table: %s\n", (dir / "sweep.csv").string().c_str());
    return 0;
  }

  Runner runner(jobs, dir, s.threads, njobs);  // finds this executable first, as before
  // What each job needs.
  std::vector<DirState> states;
  for (auto& j : jobs) {
    DirState d = inspect(j);
    if (d.kind == DirState::failed && opt.retry_failed) d.kind = DirState::fresh;
    states.push_back(d);
  }
  if (opt.dry_run) {
    print_dry_run(jobs, states, s.threads);
    return 0;
  }

  fs::create_directories(dir / "logs");
  lock_folder(dir);
  struct sigaction sa {};
  sa.sa_handler = on_sweep_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  struct sigaction old_int {
  }, old_term{};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  runner.mark_known(states);
  runner.run();
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  sweep::write_table(s, jobs, dir);
  return runner.report();
}

}  // namespace fiberdem::app
