// The sweep's jobs and their child processes (docs/sweep.md).
#include "sweep/jobs.hpp"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <sys/file.h>
#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "fiberdem/io/scene_io.hpp"

namespace fiberdem::app::sweep {

std::vector<Job> make_jobs(const Spec& s, const fs::path& dir) {
  std::vector<Job> jobs;
  // Pours, one per replicate and distinct set of pour overrides (a case's
  // pour_set gives it a pour of its own: pour/<case>_rep<k>).
  std::map<std::pair<std::string, int>, int> pour_jobs;
  const auto pour_for = [&](const std::vector<const Variant*>& c, int k) {
    std::vector<Override> sets = s.pour_sets;
    std::string key, name;
    for (const Variant* v : c) {
      if (v->pour_sets.empty()) continue;
      name += (name.empty() ? "" : "_") + v->name;
      for (const auto& o : v->pour_sets) {
        sets.push_back(o);
        key += o.spec() + "\n";
      }
    }
    const auto it = pour_jobs.find({key, k});
    if (it != pour_jobs.end()) return it->second;
    Job j;
    const std::string folder = (name.empty() ? "" : name + "_") + "rep" + std::to_string(k);
    j.name = "pour/" + folder;
    j.dir = dir / "pour" / folder;
    j.replicate = k;
    j.is_pour = true;
    j.scene = *s.pour;
    j.sets = sets;
    j.sets.push_back({"simulation.seed", std::to_string(k), std::to_string(k), "sweep"});
    const int idx = static_cast<int>(jobs.size());
    pour_jobs[{key, k}] = idx;
    jobs.push_back(j);
    return idx;
  };
  if (s.pour)
    for (int k = 1; k <= s.replicates; ++k) (void)pour_for({}, k);
  // Cartesian product of the blocks (the first block varies slowest).
  std::vector<std::vector<const Variant*>> combos = {{}};
  for (const auto& block : s.blocks) {
    std::vector<std::vector<const Variant*>> next;
    for (const auto& c : combos)
      for (const auto& v : block) {
        auto n = c;
        n.push_back(&v);
        next.push_back(n);
      }
    combos = next;
  }
  std::set<std::string> names;
  for (int k = 1; k <= s.replicates; ++k) {
    for (const auto& c : combos) {
      bool wanted = true;
      for (const Variant* v : c)
        if (v->replicates > 0 && k > v->replicates) wanted = false;
      if (!wanted) continue;
      Job j;
      std::string name;
      j.sets = s.common;
      for (const Variant* v : c) {
        name += (name.empty() ? "" : "_") + v->name;
        if (!v->case_name.empty()) j.case_name = v->case_name;
        if (!v->knob.empty()) j.knob = v->knob;
        j.sets.insert(j.sets.end(), v->sets.begin(), v->sets.end());
      }
      if (name.empty()) name = "base";
      j.name = name + "_rep" + std::to_string(k);
      if (!names.insert(j.name).second)
        throw InputError(s.file.string() + ": two cases get the folder name '" + j.name +
                         "' (give the [[cases]] distinct names)");
      j.dir = dir / "cases" / j.name;
      j.replicate = k;
      j.scene = s.scene;
      j.sets.push_back({"simulation.seed", std::to_string(k), std::to_string(k), "sweep"});
      if (s.pour) {
        j.pour_index = pour_for(c, k);
        const fs::path ck =
            fs::absolute(jobs[static_cast<std::size_t>(j.pour_index)].dir / "checkpoint.bin");
        j.sets.push_back(
            {"packing.from", toml_quote(ck.lexically_normal().string()), ck.string(), "sweep"});
      }
      jobs.push_back(j);
    }
  }
  return jobs;
}

DirState inspect(const Job& j) {
  DirState d;
  const fs::path run = j.dir / "run.json", sum = j.dir / "summary.json",
                 ck = j.dir / "checkpoint.bin";
  if (!fs::exists(run)) return d;  // never started (or refused before writing anything)
  try {
    std::ifstream in(run);
    const auto r = nlohmann::json::parse(in);
    const auto ov = r.at("overrides").get<std::vector<std::string>>();
    const fs::path scene = r.at("scene").get<std::string>();
    if (ov != j.specs() ||
        fs::path(scene).lexically_normal() != fs::absolute(j.scene).lexically_normal()) {
      d.kind = DirState::conflict;
      d.message = "the folder holds a run of other settings (run.json); delete it to run this case";
      return d;
    }
  } catch (const std::exception& e) {
    d.kind = DirState::conflict;
    d.message = std::string("unreadable run.json: ") + e.what();
    return d;
  }
  if (fs::exists(sum)) {
    try {
      std::ifstream in(sum);
      const auto js = nlohmann::json::parse(in);
      d.status = js.value("status", "");
      d.message = js.value("message", "");
    } catch (const std::exception&) {
      d.status.clear();
    }
  }
  if (d.status == "SUCCESS")
    d.kind = DirState::finished;
  else if (d.status == "FAILURE")
    d.kind = DirState::failed;
  else
    d.kind = fs::exists(ck) ? DirState::resumable : DirState::fresh;
  return d;
}

std::string self_exe() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot find this executable (/proc/self/exe)");
  return std::string(buf, static_cast<std::size_t>(n));
}

std::vector<std::string> run_args(const Job& j, const DirState& d, int threads) {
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

namespace {
std::string file_name_of(const Job& j) {
  std::string n = j.name;
  std::replace(n.begin(), n.end(), '/', '_');
  return n;
}
}  // namespace

fs::path log_path(const fs::path& dir, const Job& j) {
  return dir / "logs" / (file_name_of(j) + ".log");
}
fs::path case_lock_path(const fs::path& dir, const Job& j) {
  return dir / "logs" / (file_name_of(j) + ".lock");
}

bool case_running_elsewhere(const fs::path& lock) {
  const int fd = ::open(lock.c_str(), O_RDWR | O_CLOEXEC);  // NFS: write mode for the lock
  if (fd < 0) return false;  // no case run has taken it yet
  const bool held = flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  close(fd);  // releases it when this process took it
  return held;
}

pid_t launch(const std::string& exe, const std::vector<std::string>& args, const fs::path& log,
             const fs::path& lock, const std::string& cwd) {
  // Everything the child needs is prepared before fork (after fork only
  // async-signal-safe calls: the parent may have threads, e.g. MPI's).
  const fs::path base = cwd.empty() ? fs::current_path() : fs::path(cwd);
  const fs::path log_abs = log.is_absolute() ? log : base / log;
  const fs::path lock_abs = lock.is_absolute() ? lock : base / lock;
  fs::create_directories(log_abs.parent_path());
  fs::create_directories(lock_abs.parent_path());
  std::vector<std::string> a = args;
  a.insert(a.begin(), exe);
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  const std::string base_s = base.string(), log_s = log_abs.string(), lock_s = lock_abs.string();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    // A child outliving a killed sweep would race with the next sweep's
    // resume of its folder: stop it (it checkpoints) when the sweep dies,
    // and hold the case lock (kept across exec, released when the run
    // ends) so that the next sweep waits for it.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (chdir(base_s.c_str()) != 0) _exit(126);
    const int lk = ::open(lock_s.c_str(), O_WRONLY | O_CREAT, 0644);
    if (lk >= 0) (void)flock(lk, LOCK_EX);
    const int fd = ::open(log_s.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execv(exe.c_str(), argv.data());
    std::perror("execv");
    _exit(127);
  }
  return pid;
}

std::string describe_exit(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return std::string("killed by signal ") + std::to_string(WTERMSIG(status));
  return "ended";
}

std::string last_error_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.rfind("error:", 0) == 0) last = line;
  return last;
}

}  // namespace fiberdem::app::sweep
