#include "fiberdem/version.hpp"
namespace fiberdem {
std::string_view version() { return "0.1.0"; }
}  // namespace fiberdem
