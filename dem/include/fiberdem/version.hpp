#pragma once
#include <string_view>
namespace fiberdem {
std::string_view version();
// Provenance of this binary, written at build time (cmake/BuildInfo.cmake):
// the git commit ("<sha>-dirty" with uncommitted changes to tracked files,
// "unknown (...)" outside a checkout) and CMAKE_BUILD_TYPE.
std::string_view git_commit();
std::string_view build_type();
// Checkpoint format version; bump when the binary layout changes.
inline constexpr int checkpoint_format_version = 4;  // 3: Mindlin stiffness in histories; 4: wall friction anchor
}  // namespace fiberdem
