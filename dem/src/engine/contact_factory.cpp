#include "engine/contact_system.hpp"

namespace fiberdem {
std::unique_ptr<ContactSystem> make_contact_system(const Scene&, Simulation&) { return nullptr; }
}  // namespace fiberdem
