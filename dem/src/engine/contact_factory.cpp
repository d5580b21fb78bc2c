#include "engine/contact_engine.hpp"

namespace fiberdem {
std::unique_ptr<ContactSystem> make_contact_system(const Scene& scene, Simulation& sim) {
  if (!scene.has_contacts()) return nullptr;  // a scene pays nothing for contacts it lacks
  return std::make_unique<ContactEngine>(scene, sim);
}
}  // namespace fiberdem
