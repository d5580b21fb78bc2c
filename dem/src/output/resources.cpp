#include "fiberdem/resources.hpp"

#include <system_error>

namespace fiberdem {

std::filesystem::path executable_path() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : p;
}

Resources find_resources(const std::filesystem::path& root) {
  if (!root.empty()) return {root};
  const auto exe = executable_path();
  return {exe.parent_path().parent_path() / "share" / "fiberdem"};
}

std::string python_interpreter() { return FIBERDEM_PYTHON; }

}  // namespace fiberdem
