// DIR/sweep.lock (sweep/lock.hpp, docs/sweep.md "Locks").
#include "sweep/lock.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <fcntl.h>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

#include "fiberdem/io/run_record.hpp"
#include "fiberdem/model/scene.hpp"

namespace fiberdem::app::sweep {

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown-host";
  return buf;
}

namespace {

struct Holder {
  std::string host;
  long pid = -1;
  std::string started;
  bool readable = false;
};

Holder read_holder(const fs::path& p) {
  Holder h;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string k = line.substr(0, eq), v = line.substr(eq + 1);
    if (k == "host") h.host = v;
    if (k == "pid") {
      try {
        h.pid = std::stol(v);
      } catch (const std::exception&) {
      }
    }
    if (k == "started") h.started = v;
  }
  h.readable = !h.host.empty() && h.pid > 0;
  return h;
}

// Whether process pid runs on this host. A zombie does not: a rank killed
// with its job stays one until its new parent reaps it.
bool alive_here(long pid) {
  if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return false;
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  std::getline(in, stat);
  const auto paren = stat.rfind(')');
  if (paren == std::string::npos || paren + 2 >= stat.size())
    return true;  // no /proc: trust kill()
  const char state = stat[paren + 2];
  return state != 'Z' && state != 'X';
}

// Seconds since the holder's last heartbeat (the file's mtime), on the
// filesystem's clock as seen from here.
double heartbeat_age(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return 0.0;
  return std::difftime(std::time(nullptr), st.st_mtim.tv_sec);
}

}  // namespace

FolderLock::FolderLock(const fs::path& dir) : path_(dir / "sweep.lock") {
  std::ostringstream os;
  os << "host=" << host_name() << "\npid=" << static_cast<long>(getpid())
     << "\nstarted=" << fiberdem::utc_now() << "\n";
  text_ = os.str();
  for (int attempt = 0; attempt < 3; ++attempt) {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      const bool ok = ::write(fd, text_.data(), text_.size()) == static_cast<ssize_t>(text_.size());
      ::close(fd);
      if (!ok) throw std::runtime_error(path_.string() + ": cannot write the lock");
      last_ = std::chrono::steady_clock::now();
      return;
    }
    if (errno != EEXIST)
      throw std::runtime_error(path_.string() +
                               ": cannot create the lock: " + std::strerror(errno));
    const Holder h = read_holder(path_);
    const double age = heartbeat_age(path_);
    const bool here = h.readable && h.host == host_name();
    const bool dead_here = here && !alive_here(h.pid);
    const bool silent = age > static_cast<double>(kLockStale.count());
    if (!dead_here && !silent) {
      std::ostringstream msg;
      msg << dir.string() << ": another fiberdem sweep is running in this folder ("
          << path_.string() << ": ";
      if (h.readable)
        msg << "host " << h.host << ", pid " << h.pid << ", started " << h.started;
      else
        msg << "being written";
      msg << ", heartbeat " << static_cast<long>(age) << " s ago). A lock whose process is gone is "
          << "taken over: at once on the same host, after " << kLockStale.count()
          << " s without heartbeat from another host; or delete " << path_.string()
          << " once no sweep runs there";
      throw InputError(msg.str());
    }
    std::printf(
        "sweep: taking over the stale lock %s (host %s, pid %ld: %s)\n", path_.c_str(),
        h.host.c_str(), h.pid,
        dead_here ? "no such process on this host"
                  : ("no heartbeat for " + std::to_string(static_cast<long>(age)) + " s").c_str());
    std::fflush(stdout);
    // Move it aside before deleting: of two sweeps taking over the same
    // stale lock, only one rename succeeds.
    const fs::path aside = path_.string() + ".stale." + host_name() + "." +
                           std::to_string(static_cast<long>(getpid()));
    if (::rename(path_.c_str(), aside.c_str()) == 0) ::unlink(aside.c_str());
  }
  throw InputError(dir.string() + ": another fiberdem sweep is running in this folder (" +
                   path_.string() + " changed while it was being taken over)");
}

FolderLock::~FolderLock() {
  // Removed only while it is still this process's lock (a lock taken over
  // as stale by another sweep is that sweep's).
  std::ifstream in(path_);
  std::stringstream ss;
  ss << in.rdbuf();
  if (ss.str() == text_) ::unlink(path_.c_str());
}

void FolderLock::heartbeat() {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < kLockHeartbeat) return;
  last_ = now;
  (void)::utimensat(AT_FDCWD, path_.c_str(), nullptr, 0);
}

}  // namespace fiberdem::app::sweep
