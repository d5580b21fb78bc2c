#include "io/run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "fiberdem/io/output.hpp"
#include "fiberdem/model/scene.hpp"

namespace fiberdem {

namespace fs = std::filesystem;

namespace {
constexpr const char* kLockFile = ".fiberdem.lock";
constexpr const char* kMarksFile = "checkpoint_outputs.json";

nlohmann::json to_json(const OutputMarks& m) {
  nlohmann::json j;
  j["step"] = m.step;
  j["time_s"] = m.time;
  j["sizes"] = m.sizes;
  j["finished"] = m.finished;
  return j;
}
}  // namespace

FolderLock::FolderLock(const fs::path& dir) {
  const fs::path file = dir / kLockFile;
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(dir.string() + ": cannot lock the output folder (" + file.string() + ": " +
                     std::strerror(errno) + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    std::string who = "another fiberdem run";
    if (n > 0) who += " (pid " + std::string(buf, static_cast<std::size_t>(n)) + ")";
    throw InputError(dir.string() + ": " + who +
                     " is writing this output folder; wait for it to end or choose another folder");
  }
  // The holder's pid, for the message above (the lock itself is the flock).
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // Informational only: the flock is the lock.
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

void write_output_marks(const fs::path& dir, const std::optional<OutputMarks>& previous,
                        const OutputMarks& current) {
  nlohmann::json j;
  j["about"] =
      "what each output held when checkpoint.bin was written (bytes; VTK: snapshots); "
      "fiberdem run --resume cuts the outputs back to the record of the checkpoint's step";
  j["checkpoints"] = nlohmann::json::array();
  if (previous && previous->step != current.step) j["checkpoints"].push_back(to_json(*previous));
  j["checkpoints"].push_back(to_json(current));
  write_file_atomic(dir / kMarksFile, j.dump(2) + "\n");
}

std::optional<OutputMarks> find_output_marks(const fs::path& dir, std::int64_t step) {
  const fs::path file = dir / kMarksFile;
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    const auto j = nlohmann::json::parse(in);
    for (const auto& c : j.at("checkpoints")) {
      if (c.at("step").get<std::int64_t>() != step) continue;
      OutputMarks m;
      m.step = step;
      m.time = c.at("time_s").get<double>();
      m.sizes = c.at("sizes").get<std::map<std::string, std::uint64_t>>();
      m.finished = c.value("finished", "");
      return m;
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not a valid output record (corrupt or edited: " + e.what() +
                     ")");
  }
  return std::nullopt;
}

namespace {
constexpr char kNeighborMagic[8] = {'F', 'D', 'E', 'M', 'N', 'B', 'R', '1'};
template <class T>
void put(std::string& b, const T& v) {
  b.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
bool get(const std::string& b, std::size_t& pos, T& v) {
  if (pos + sizeof(T) > b.size()) return false;
  std::memcpy(static_cast<void*>(&v), b.data() + pos, sizeof(T));
  pos += sizeof(T);
  return true;
}
}  // namespace

void write_neighbor_records(const fs::path& dir, const std::optional<NeighborRecord>& previous,
                            const NeighborRecord& current) {
  std::string b(kNeighborMagic, sizeof kNeighborMagic);
  const bool two = previous && previous->step != current.step;
  put<std::uint64_t>(b, two ? 2 : 1);
  for (const NeighborRecord* r : {two ? &*previous : nullptr, &current}) {
    if (!r) continue;
    put(b, r->step);
    put(b, r->builds);
    put<std::uint64_t>(b, r->reference.size());
    for (const auto& x : r->reference) put(b, Eigen::Vector3d(x));
  }
  put(b, fnv1a(b));
  write_file_atomic(dir / "checkpoint_neighbor.bin", b);
}

std::optional<NeighborRecord> find_neighbor_record(const fs::path& dir, std::int64_t step) {
  std::ifstream in(dir / "checkpoint_neighbor.bin", std::ios::binary);
  if (!in) return std::nullopt;
  const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (b.size() < sizeof kNeighborMagic + 16 ||
      std::memcmp(b.data(), kNeighborMagic, sizeof kNeighborMagic) != 0)
    return std::nullopt;
  std::uint64_t sum = 0;
  std::memcpy(&sum, b.data() + b.size() - 8, 8);
  if (fnv1a(std::string_view(b.data(), b.size() - 8)) != sum) return std::nullopt;
  std::size_t pos = sizeof kNeighborMagic;
  std::uint64_t count = 0;
  if (!get(b, pos, count)) return std::nullopt;
  for (std::uint64_t k = 0; k < count; ++k) {
    NeighborRecord r;
    std::uint64_t n = 0;
    if (!get(b, pos, r.step) || !get(b, pos, r.builds) || !get(b, pos, n) ||
        n > (b.size() - pos) / 24)
      return std::nullopt;
    r.reference.resize(n);
    for (auto& x : r.reference)
      if (!get(b, pos, x)) return std::nullopt;
    if (r.step == step) return r;
  }
  return std::nullopt;
}

void truncate_csv_output(const fs::path& dir, const std::string& name, std::uint64_t bytes) {
  const fs::path file = dir / name;
  std::error_code ec;
  const auto size = fs::exists(file, ec) ? fs::file_size(file, ec) : std::uintmax_t{0};
  if (size < bytes)
    throw InputError(file.string() + ": holds " + std::to_string(size) + " bytes, but it held " +
                     std::to_string(bytes) +
                     " at the checkpoint (the file was cut or edited); "
                     "the run cannot be resumed with complete outputs");
  if (size > bytes) fs::resize_file(file, bytes);
}

void append_run_log(const fs::path& dir, const std::vector<std::string>& lines) {
  std::ofstream out(dir / "run.log", std::ios::app);
  for (const auto& l : lines) out << l << "\n";
}

std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

std::string content_hash(std::string_view bytes) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a(bytes)));
  return buf;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace fiberdem
