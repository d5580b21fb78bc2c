// `fiberdem sweep SWEEP.toml`: parameter studies of one scene (docs/sweep.md).
// The parts: sweep/spec (the file), sweep/jobs (cases, folders, child
// processes), sweep/metrics and sweep/table (DIR/sweep.csv), sweep/lock (the
// folder's lock), sweep/schedule and sweep/mpi_session (`mpirun -np N`: the
// cases spread over ranks); this file runs the jobs.
#include "sweep.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "fiberdem/io/scene_io.hpp"
#include "sweep/jobs.hpp"
#include "sweep/lock.hpp"
#include "sweep/mpi_session.hpp"
#include "sweep/schedule.hpp"
#include "sweep/spec.hpp"
#include "sweep/table.hpp"

namespace fiberdem::app {

namespace fs = std::filesystem;
using sweep::describe_exit;
using sweep::DirState;
using sweep::Job;
using sweep::job_cost;
using sweep::last_error_line;
using sweep::launch;
using sweep::MpiSession;
using sweep::run_args;
using sweep::self_exe;
using sweep::Spec;
using sweep::Tag;

namespace {

volatile std::sig_atomic_t g_sweep_stop = 0;
extern "C" void on_sweep_signal(int) { g_sweep_stop = 1; }

// SIGINT/SIGTERM set g_sweep_stop while this lives.
class StopSignals {
 public:
  StopSignals() {
    struct sigaction sa {};
    sa.sa_handler = on_sweep_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_{};
};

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

bool to_run(const DirState& d) {
  return d.kind != DirState::finished && d.kind != DirState::failed && d.kind != DirState::conflict;
}

void print_dry_run(const std::vector<Job>& jobs, const std::vector<DirState>& states, int threads) {
  double total = 0.0;
  std::size_t unknown = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const auto& j = jobs[i];
    if (!to_run(states[i])) continue;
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
    for (const auto& a : run_args(j, d, threads)) std::printf(" %s", a.c_str());
    std::printf("\n");
  }
}

// The jobs of one sweep invocation run as child processes, njobs at a time
// per rank, each case after its pour; SIGINT/SIGTERM stop them (they
// checkpoint). Without MPI (mpi == nullptr) every job is a child of this
// process, started in file order. Under mpirun this is rank 0: it starts
// jobs in the given order (longest first) on whichever rank has a free
// slot, itself included; the workers (run_worker) start the child and
// report its waitpid status. The outcome of a job is read from its folder
// on the shared filesystem, whichever rank ran it.
class Runner {
 public:
  static constexpr std::chrono::seconds kRemoteGrace{5};

  Runner(std::vector<Job>& jobs, const fs::path& dir, int threads, int njobs, MpiSession* mpi,
         std::vector<std::size_t> order, std::vector<std::string> hosts)
      : jobs_(jobs),
        dir_(dir),
        threads_(threads),
        njobs_(njobs),
        exe_(self_exe()),
        mpi_(mpi),
        order_(std::move(order)),
        hosts_(std::move(hosts)),
        busy_(hosts_.size(), 0),
        dead_(hosts_.size(), false),
        heard_(hosts_.size(), false),
        silent_(hosts_.size(), 0),
        cwd_(fs::current_path().string()) {}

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

  void run(sweep::FolderLock& lock) {
    for (;;) {
      lock.heartbeat();
      fail_orphans();
      if (g_sweep_stop && !stopping_) {
        stopping_ = true;
        stop_t0_ = std::chrono::steady_clock::now();
        std::printf("sweep: interrupted; stopping the running cases (they keep a checkpoint)\n");
        for (auto& j : jobs_)
          if (j.state == Job::State::running && j.rank == 0) kill(j.pid, SIGTERM);
        for (std::size_t r = 1; r < hosts_.size(); ++r)
          if (!dead_[r]) (void)mpi_->send(static_cast<int>(r), Tag::halt, "");
      }
      start_ready();
      if (running_ == 0 && !waiting_) break;
      // Interrupted under mpirun, the launcher is taking the job down: this
      // rank's own cases have checkpointed (waited for); a worker that died
      // never reports, and its case is resumed by the next sweep anyway.
      if (stopping_ && busy_[0] == 0 &&
          std::chrono::steady_clock::now() - stop_t0_ > kRemoteGrace) {
        std::printf("sweep: %d case(s) on other ranks did not report after the interrupt\n", running_);
        break;
      }
      // Poll (a signal between the stop check and a blocking wait would
      // otherwise go unnoticed until a case ends; a blocking MPI receive
      // would spin a core).
      bool progressed = false;
      int status = 0;
      const pid_t pid = waitpid(-1, &status, WNOHANG);
      if (pid > 0) {
        reap(pid, status);
        progressed = true;
      }
      while (mpi_ != nullptr) {
        const auto m = mpi_->poll();
        if (!m) break;
        heard_[static_cast<std::size_t>(m->from)] = true;
        on_message(*m);
        progressed = true;
      }
      if (mpi_ != nullptr) watch_workers();
      if (!progressed) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }

  bool interrupted() const { return stopping_; }
  bool lost_a_rank() const { return std::find(dead_.begin(), dead_.end(), true) != dead_.end(); }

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
  const Job& pour_of(const Job& j) const { return jobs_[static_cast<std::size_t>(j.pour_index)]; }
  std::string where(int rank) const {
    if (mpi_ == nullptr) return "";
    return " (rank " + std::to_string(rank) + " on " + hosts_[static_cast<std::size_t>(rank)] + ")";
  }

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

  // The rank with a free slot and the fewest running jobs (-1: none).
  int free_rank() const {
    int best = -1;
    for (std::size_t r = 0; r < hosts_.size(); ++r)
      if (!dead_[r] && busy_[r] < njobs_ && (best < 0 || busy_[r] < busy_[static_cast<std::size_t>(best)]))
        best = static_cast<int>(r);
    return best;
  }

  void start_ready() {
    waiting_ = false;
    for (const std::size_t i : order_) {
      if (stopping_) break;
      auto& j = jobs_[i];
      if (j.state != Job::State::pending) continue;
      if (j.pour_index >= 0 && pour_of(j).state != Job::State::done) continue;
      const int rank = free_rank();
      if (rank < 0) break;
      // A run of this case from an earlier, killed sweep (or rank) that is
      // still writing its checkpoint: wait for it, then see what it left.
      if (sweep::case_running_elsewhere(sweep::case_lock_path(dir_, j))) {
        if (announced_wait_.insert(j.name).second) {
          std::printf("[wait] %s: a run of it from an earlier sweep is still ending (%s held)\n",
                      j.name.c_str(), sweep::case_lock_path(dir_, j).string().c_str());
          std::fflush(stdout);
        }
        waiting_ = true;
        continue;
      }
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
      const auto args = run_args(j, d, threads_);
      if (rank == 0) {
        j.pid = launch(exe_, args, sweep::log_path(dir_, j), sweep::case_lock_path(dir_, j));
      } else {
        std::vector<std::string> f = {std::to_string(i), cwd_, sweep::log_path(dir_, j).string(),
                                      sweep::case_lock_path(dir_, j).string()};
        f.insert(f.end(), args.begin(), args.end());
        if (!mpi_->send(rank, Tag::assign, sweep::pack_list(f))) {
          mark_dead(rank, "cannot be reached (MPI_Send failed)");
          continue;  // this job again, on another rank
        }
      }
      std::printf("[%s] %s%s\n", resume ? "resume" : "run", j.name.c_str(), where(rank).c_str());
      std::fflush(stdout);
      j.rank = rank;
      j.t0 = std::chrono::steady_clock::now();
      j.state = Job::State::running;
      ++busy_[static_cast<std::size_t>(rank)];
      ++running_;
      ++ran_;
    }
  }

  // Once a second of this loop: a worker heard from since the last tick is
  // alive; one silent for kWorkerSilence ticks is taken as dead.
  void watch_workers() {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_tick_ < std::chrono::seconds(1)) return;
    last_tick_ = now;
    for (std::size_t r = 1; r < hosts_.size(); ++r) {
      if (dead_[r]) continue;
      silent_[r] = heard_[r] ? 0 : silent_[r] + 1;
      heard_[r] = false;
      if (silent_[r] >= sweep::kWorkerSilence.count())
        mark_dead(static_cast<int>(r), "sent nothing for " + std::to_string(silent_[r]) + " s");
    }
  }

  // A worker that is gone (a failed send, or silent): its jobs go back to
  // the queue (their folders are resumed or started afresh, after their runs
  // there end: the case locks). OpenMPI 4 ends the whole job when a rank
  // dies unless run with --enable-recovery (docs/sweep.md, "When a rank dies").
  void mark_dead(int rank, const std::string& why) {
    const auto r = static_cast<std::size_t>(rank);
    if (dead_[r]) return;
    dead_[r] = true;
    std::printf("sweep: rank %d on %s %s; taken as dead, its cases go to other ranks\n", rank,
                hosts_[r].c_str(), why.c_str());
    for (auto& j : jobs_)
      if (j.state == Job::State::running && j.rank == rank) {
        j.state = Job::State::pending;
        --running_;
        --ran_;
      }
    busy_[r] = 0;
    std::fflush(stdout);
  }

  void on_message(const sweep::Message& m) {
    if (m.tag == Tag::hello) return;  // (a late one)
    if (m.tag != Tag::done) return;
    const auto f = sweep::unpack(m.payload);
    if (f.size() < 4) return;
    const std::size_t i = std::stoul(f[0]);
    if (i >= jobs_.size()) return;
    Job& j = jobs_[i];
    if (j.state != Job::State::running || j.rank != m.from) return;
    --busy_[static_cast<std::size_t>(m.from)];
    --running_;
    if (f[2] == "0") {  // not started (the worker was stopping)
      j.state = Job::State::pending;
      --ran_;
      return;
    }
    settle(j, std::stoi(f[1]), f[3]);
  }

  void reap(pid_t pid, int status) {
    for (auto& j : jobs_) {
      if (j.state != Job::State::running || j.rank != 0 || j.pid != pid) continue;
      --busy_[0];
      --running_;
      settle(j, status, "");
    }
  }

  // What a job that ended (waitpid status) left in its folder.
  void settle(Job& j, int status, const std::string& start_error) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - j.t0).count();
    const fs::path log = sweep::log_path(dir_, j);
    const DirState d = inspect(j);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && d.kind == DirState::finished) {
      j.state = Job::State::done;
      std::printf("[done] %s: %s (%.1f s)%s\n", j.name.c_str(), d.status.c_str(), wall, where(j.rank).c_str());
    } else if (d.status == "INTERRUPTED") {
      j.state = Job::State::failed;
      j.note = "interrupted (resumable)";
      std::printf("[interrupted] %s: checkpoint kept; run the sweep again to resume\n", j.name.c_str());
    } else {
      j.state = Job::State::failed;
      std::string why = !start_error.empty() ? start_error
                        : d.message.empty()  ? last_error_line(log)
                                             : d.message;
      j.note = describe_exit(status) + (why.empty() ? "" : ": " + why);
      ++failed_;
      std::printf("[FAILED] %s: %s (log: %s)%s\n", j.name.c_str(), j.note.c_str(), log.string().c_str(),
                  where(j.rank).c_str());
    }
    std::fflush(stdout);
  }

  std::vector<Job>& jobs_;
  fs::path dir_;
  int threads_, njobs_;
  std::string exe_;
  MpiSession* mpi_;
  std::vector<std::size_t> order_;
  std::vector<std::string> hosts_;  // per rank
  std::vector<int> busy_;           // running jobs per rank
  std::vector<bool> dead_;
  std::vector<bool> heard_;      // a message since the last tick
  std::vector<long> silent_;     // ticks without one
  std::chrono::steady_clock::time_point last_tick_ = std::chrono::steady_clock::now();
  std::string cwd_;  // the workers run their cases from this folder
  std::set<std::string> announced_wait_;
  int skipped_ = 0, ran_ = 0, failed_ = 0, running_ = 0;
  bool stopping_ = false, waiting_ = false;
  std::chrono::steady_clock::time_point stop_t0_;
};

// A worker rank of `mpirun -np N fiberdem sweep`: runs the cases rank 0
// assigns as child processes and reports their waitpid status; prints
// nothing (rank 0 reports).
int run_worker(MpiSession& mpi) {
  const StopSignals signals;
  (void)mpi.send(0, Tag::hello, sweep::host_name());
  const std::string exe = self_exe();
  std::map<pid_t, std::string> running;  // child -> job index
  bool stopping = false, leaving = false;
  auto last_alive = std::chrono::steady_clock::now();
  const auto halt = [&] {
    stopping = true;
    for (const auto& [pid, job] : running) kill(pid, SIGTERM);
  };
  for (;;) {
    if (g_sweep_stop && !stopping) halt();
    // Interrupted (the launcher takes the job down) or told to leave: go
    // once the cases have checkpointed.
    if ((leaving || g_sweep_stop) && running.empty()) {
      if (g_sweep_stop) mpi.abandon();
      return 0;
    }
    if (const auto now = std::chrono::steady_clock::now(); now - last_alive >= sweep::kWorkerHeartbeat) {
      last_alive = now;
      (void)mpi.send(0, Tag::alive, "");
    }
    bool progressed = false;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      progressed = true;
      if (const auto it = running.find(pid); it != running.end()) {
        (void)mpi.send(0, Tag::done, sweep::pack({it->second, std::to_string(status), "1", ""}));
        running.erase(it);
      }
    }
    if (const auto m = mpi.poll()) {
      progressed = true;
      if (m->tag == Tag::stop) {
        leaving = true;
        if (m->payload == "abandon") mpi.abandon();
        halt();  // (none run when rank 0 ends normally)
      }
      if (m->tag == Tag::halt) halt();
      if (m->tag == Tag::assign) {
        const auto f = sweep::unpack(m->payload);
        if (f.size() < 5) continue;
        if (stopping) {
          (void)mpi.send(0, Tag::done, sweep::pack({f[0], "0", "0", ""}));
          continue;
        }
        try {
          const std::vector<std::string> args(f.begin() + 4, f.end());
          running[launch(exe, args, f[2], f[3], f[1])] = f[0];
        } catch (const std::exception& e) {
          (void)mpi.send(0, Tag::done,
                         sweep::pack({f[0], std::to_string(127 << 8), "1",
                                      "rank " + std::to_string(mpi.rank()) + " on " + sweep::host_name() +
                                          " cannot start it: " + e.what()}));
        }
      }
    }
    if (!progressed) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

// Rank 0 of a distributed sweep tells the workers to leave when it is done,
// whichever way (a bad sweep file included).
class ReleaseWorkers {
 public:
  explicit ReleaseWorkers(MpiSession* mpi) : mpi_(mpi) {}
  ~ReleaseWorkers() {
    if (mpi_ == nullptr) return;
    // After a lost rank MPI_Finalize waits for it (spinning): all leave
    // without it (payload "abandon").
    for (int r = 1; r < mpi_->size(); ++r) (void)mpi_->send(r, Tag::stop, mpi_->abandoned() ? "abandon" : "");
  }
  ReleaseWorkers(const ReleaseWorkers&) = delete;
  ReleaseWorkers& operator=(const ReleaseWorkers&) = delete;

 private:
  MpiSession* mpi_;
};

// The host of each rank (rank 0 waits for the workers' hello, 60 s at most).
std::vector<std::string> gather_hosts(MpiSession& mpi) {
  std::vector<std::string> hosts(static_cast<std::size_t>(mpi.size()));
  hosts[0] = sweep::host_name();
  int missing = mpi.size() - 1;
  const auto t0 = std::chrono::steady_clock::now();
  while (missing > 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    const auto m = mpi.poll();
    if (!m) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    if (m->tag == Tag::hello && m->from > 0 && hosts[static_cast<std::size_t>(m->from)].empty()) {
      hosts[static_cast<std::size_t>(m->from)] = m->payload;
      --missing;
    }
  }
  for (auto& h : hosts)
    if (h.empty()) h = "?";
  return hosts;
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

namespace {

int sweep_rank0(const SweepOptions& opt, MpiSession* mpi) {
  const ReleaseWorkers release(mpi);
  const std::vector<std::string> hosts =
      mpi != nullptr ? gather_hosts(*mpi) : std::vector<std::string>{sweep::host_name()};
  const Spec s = sweep::read_spec(fs::path(opt.file));
  sweep::validate(s);
  const fs::path dir =
      opt.out.empty() ? fs::path("out") / "sweeps" / s.file.stem() : fs::path(opt.out);
  std::vector<Job> jobs = sweep::make_jobs(s, dir);
  if (opt.jobs < 0) throw InputError("--jobs must be >= 1");
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // Under mpirun each rank runs one case at a time unless told (the ranks
  // are the slots: place them, and the threads, with the launcher).
  const int njobs = opt.jobs > 0 ? opt.jobs : mpi != nullptr ? 1 : std::max(1, hw / s.threads);
  if (mpi == nullptr) {
    std::printf("sweep %s: %s%s, %d at a time, %d thread%s each, in %s\n", s.title.c_str(),
                count_of(s, jobs).c_str(), s.pour ? " (each replicate from its own pour)" : "", njobs,
                s.threads, s.threads == 1 ? "" : "s", dir.string().c_str());
  } else {
    std::printf("sweep %s: %s%s, %d rank%s x %d at a time, %d thread%s each, in %s\n", s.title.c_str(),
                count_of(s, jobs).c_str(), s.pour ? " (each replicate from its own pour)" : "", mpi->size(),
                mpi->size() == 1 ? "" : "s", njobs, s.threads, s.threads == 1 ? "" : "s",
                dir.string().c_str());
    for (std::size_t r = 0; r < hosts.size(); ++r) std::printf("  rank %zu on %s\n", r, hosts[r].c_str());
  }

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

  (void)self_exe();  // found before anything is written, as before
  // What each job needs.
  std::vector<DirState> states;
  for (auto& j : jobs) {
    DirState d = inspect(j);
    if (d.kind == DirState::failed && opt.retry_failed) d.kind = DirState::fresh;
    states.push_back(d);
  }
  // The order: file order in one process (as before MPI); longest first by
  // the `check` estimate over ranks.
  std::vector<std::size_t> order(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) order[i] = i;
  if (mpi != nullptr) {
    std::vector<double> cost(jobs.size(), 0.0);
    for (std::size_t i = 0; i < jobs.size(); ++i)
      if (to_run(states[i]))
        if (const auto c = job_cost(jobs[i])) cost[i] = c->seconds;
    order = sweep::longest_first(jobs, cost);
    std::printf("order (longest first by the check estimate):");
    for (const std::size_t i : order)
      if (to_run(states[i])) std::printf(" %s", jobs[i].name.c_str());
    std::printf("\n");
  }
  if (opt.dry_run) {
    print_dry_run(jobs, states, s.threads);
    return 0;
  }

  fs::create_directories(dir / "logs");
  sweep::FolderLock lock(dir);
  Runner runner(jobs, dir, s.threads, njobs, mpi, order, hosts);
  {
    const StopSignals signals;
    runner.mark_known(states);
    runner.run(lock);
  }
  sweep::write_table(s, jobs, dir);
  // Interrupted under mpirun: the launcher (or a dead rank) ends the job;
  // MPI_Finalize would wait for ranks that are gone. Likewise after a rank
  // was lost and the job went on (mpirun --enable-recovery).
  if (mpi != nullptr && (runner.interrupted() || runner.lost_a_rank())) mpi->abandon();
  return runner.report();
}

}  // namespace

bool is_sweep_worker() { return sweep::launched_as_mpi_job() && sweep::launcher_rank() > 0; }

int cmd_sweep(const SweepOptions& opt) {
  if (!sweep::launched_as_mpi_job()) return sweep_rank0(opt, nullptr);
  if (!sweep::have_mpi())
    throw InputError(
        "this fiberdem is built without MPI (FIBERDEM_WITH_MPI=OFF or no MPI at configure time): "
        "run `fiberdem sweep` without mpirun (--jobs N on one machine), or rebuild with MPI");
  MpiSession mpi;
  if (mpi.rank() != 0) return run_worker(mpi);
  return sweep_rank0(opt, &mpi);
}

}  // namespace fiberdem::app
