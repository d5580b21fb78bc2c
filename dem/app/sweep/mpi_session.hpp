#pragma once
// The MPI of a distributed sweep (`mpirun -np N fiberdem sweep FILE`,
// docs/sweep.md "Many hosts: MPI"): initialisation, and small tagged
// messages between rank 0 (the scheduler) and the workers. Only
// sweep/mpi_session.cpp includes mpi.h; in a build without MPI, a session
// cannot be opened and a launch under mpirun is refused.
#include <chrono>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fiberdem::app::sweep {

// True when this process was started by an MPI launcher (mpirun, mpiexec,
// srun) for a job of more than one rank, by its environment
// (OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX_RANK / SLURM_NTASKS).
bool launched_as_mpi_job();
// This process's rank by the launcher's environment (OMPI_COMM_WORLD_RANK,
// PMI_RANK, PMIX_RANK; 0 when none is set).
int launcher_rank();
// Whether this build has MPI (FIBERDEM_WITH_MPI and an MPI found at configure time).
bool have_mpi();

enum class Tag : int {
  hello = 1,   // worker -> 0: its host name
  assign = 2,  // 0 -> worker: job index, folder, log, lock, run arguments
  done = 3,    // worker -> 0: job index, waitpid status
  halt = 4,    // 0 -> worker: stop the running cases (they checkpoint)
  stop = 5,    // 0 -> worker: the sweep is over; leave
  alive = 6,   // worker -> 0: heartbeat, every kWorkerHeartbeat
};

// A worker says it is alive every kWorkerHeartbeat; rank 0 takes a worker
// that has sent nothing for kWorkerSilence (counted in rank 0's own loop, so
// a stalled rank 0 does not declare its workers dead) as dead and gives its
// cases to the others. Only an MPI that keeps the job running when a rank
// dies (OpenMPI: mpirun --enable-recovery) gets that far.
constexpr std::chrono::seconds kWorkerHeartbeat{1};
constexpr std::chrono::seconds kWorkerSilence{15};

struct Message {
  int from = 0;
  Tag tag = Tag::hello;
  std::string payload;
};

class MpiSession {
 public:
  // MPI_Init; errors on MPI_COMM_WORLD return (MPI_ERRORS_RETURN) rather
  // than abort, so that a failed send names the rank. Throws without MPI.
  MpiSession();
  ~MpiSession();  // MPI_Finalize
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // False when MPI reports an error (the peer is gone).
  bool send(int to, Tag tag, const std::string& payload);
  // Leave without MPI_Finalize (which waits for every rank): for a job that
  // the launcher is ending after an interrupt or a dead rank.
  void abandon() { abandoned_ = true; }
  bool abandoned() const { return abandoned_; }
  // A waiting message, if any (never blocks: an idle rank must not spin a
  // core that a case on its host uses, so callers sleep between polls).
  std::optional<Message> poll();

 private:
  int rank_ = 0, size_ = 1;
  bool abandoned_ = false;
};

// Fields joined by '\0' and split again.
std::string pack(const std::initializer_list<std::string>& fields);
std::string pack_list(const std::vector<std::string>& fields);
std::vector<std::string> unpack(const std::string& payload);

}  // namespace fiberdem::app::sweep
