#pragma once
// The sweep folder's lock, DIR/sweep.lock (docs/sweep.md, "Locks"): one sweep
// per folder at a time, across the hosts of a shared filesystem.
//
// The lock is a file created with O_EXCL (atomic on local filesystems, NFSv3+
// and Lustre), holding the host, pid and start time of the sweep that holds
// it; the holder refreshes its modification time (the heartbeat) every
// kLockHeartbeat while it runs, and removes it when it ends. A lock is stale,
// and taken over with a message, when
//  - its host is this host and its pid is not alive (a killed sweep), or
//  - its heartbeat is older than kLockStale (a sweep on another host that
//    died with its host, or was killed there).
#include <chrono>
#include <filesystem>
#include <string>

namespace fiberdem::app::sweep {

namespace fs = std::filesystem;

constexpr std::chrono::seconds kLockHeartbeat{10};
constexpr std::chrono::seconds kLockStale{120};

class FolderLock {
 public:
  // Takes DIR/sweep.lock; throws InputError naming the holder when a live
  // sweep holds it.
  explicit FolderLock(const fs::path& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  // Refreshes the heartbeat when kLockHeartbeat has passed (cheap to call often).
  void heartbeat();
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
  std::string text_;  // what this process wrote (removed only while it is ours)
  std::chrono::steady_clock::time_point last_;
};

// This host's name (gethostname).
std::string host_name();

}  // namespace fiberdem::app::sweep
