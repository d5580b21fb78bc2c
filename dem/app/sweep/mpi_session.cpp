// MPI for distributed sweeps (sweep/mpi_session.hpp).
#include "sweep/mpi_session.hpp"

#include <cstdlib>
#include <stdexcept>
#include <thread>

#ifdef FIBERDEM_HAVE_MPI
#include <mpi.h>
#endif

namespace fiberdem::app::sweep {

bool launched_as_mpi_job() {
  // The size of the job, as each launcher tells its processes.
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* v = std::getenv(var)) return std::atoi(v) > 1;
  }
  // PMIx (srun --mpi=pmix) names no size: Slurm's task count.
  if (std::getenv("PMIX_RANK") != nullptr) {
    const char* n = std::getenv("SLURM_NTASKS");
    return n == nullptr || std::atoi(n) > 1;
  }
  return false;
}

int launcher_rank() {
  for (const char* var : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"})
    if (const char* v = std::getenv(var)) return std::atoi(v);
  return 0;
}

std::string pack_list(const std::vector<std::string>& fields) {
  std::string s;
  for (const auto& f : fields) {
    s += f;
    s.push_back('\0');
  }
  return s;
}
std::string pack(const std::initializer_list<std::string>& fields) {
  return pack_list(std::vector<std::string>(fields));
}
std::vector<std::string> unpack(const std::string& payload) {
  std::vector<std::string> v;
  std::size_t a = 0;
  while (a < payload.size()) {
    const std::size_t b = payload.find('\0', a);
    if (b == std::string::npos) {
      v.push_back(payload.substr(a));
      break;
    }
    v.push_back(payload.substr(a, b - a));
    a = b + 1;
  }
  return v;
}

#ifdef FIBERDEM_HAVE_MPI

bool have_mpi() { return true; }

MpiSession::MpiSession() {
  int provided = 0;
  // Only the main thread calls MPI (the cases are child processes).
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (!abandoned_) MPI_Finalize();
}

bool MpiSession::send(int to, Tag tag, const std::string& payload) {
  return MPI_Send(payload.data(), static_cast<int>(payload.size()), MPI_CHAR, to,
                  static_cast<int>(tag), MPI_COMM_WORLD) == MPI_SUCCESS;
}

std::optional<Message> MpiSession::poll() {
  int flag = 0;
  MPI_Status st;
  if (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st) != MPI_SUCCESS || !flag)
    return std::nullopt;
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  Message m;
  m.from = st.MPI_SOURCE;
  m.tag = static_cast<Tag>(st.MPI_TAG);
  m.payload.resize(static_cast<std::size_t>(n));
  MPI_Recv(m.payload.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return m;
}

#else

bool have_mpi() { return false; }

MpiSession::MpiSession() {
  throw std::runtime_error(
      "this fiberdem is built without MPI (FIBERDEM_WITH_MPI=OFF or no MPI found)");
}
MpiSession::~MpiSession() = default;
bool MpiSession::send(int, Tag, const std::string&) { return false; }
std::optional<Message> MpiSession::poll() { return std::nullopt; }

#endif

}  // namespace fiberdem::app::sweep
