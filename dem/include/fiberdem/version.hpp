#pragma once
#include <string_view>
namespace fiberdem {
std::string_view version();
// Checkpoint format version; bump when the binary layout changes.
inline constexpr int checkpoint_format_version = 4;  // 3: Mindlin stiffness in histories; 4: wall friction anchor
}  // namespace fiberdem
