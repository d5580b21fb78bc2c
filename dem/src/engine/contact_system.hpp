#pragma once
// Contacts and walls of a scene (internal). Created by Simulation only when
// the scene has contacts or walls, so a bare fiber pays nothing for them.
#include <string>
#include <vector>

#include "fiberdem/simulation.hpp"

namespace fiberdem {

class ContactSystem {
 public:
  virtual ~ContactSystem() = default;
  // Add contact forces and moments to nodes.f / nodes.m (positions at the end
  // of the drift, velocities at the half step).
  virtual void compute(Simulation& sim) = 0;
  // Prescribed wall motion before the drift.
  virtual void advance_walls(double t, double dt) = 0;
  virtual double elastic_energy() const = 0;
  // True when every wall with a motion program has completed it (false when
  // no wall has one).
  virtual bool motion_finished() const = 0;
  virtual void place_walls(const Simulation& sim) = 0;
  // Expected end of the wall motion programs (s), +inf when unknown or none;
  // used for the progress line only.
  virtual double motion_end_time() const = 0;
  virtual double critical_time_step(const Simulation& sim) const = 0;
  // Empty string when healthy; otherwise a diagnostic naming the contact.
  virtual std::string check_health(const Simulation& sim) const = 0;
  // Observables for the time series (names with units) and their values now.
  virtual std::vector<std::string> columns() const = 0;
  virtual void values(const Simulation& sim, std::vector<double>& out) const = 0;
};

}  // namespace fiberdem

namespace fiberdem {
// nullptr when the scene has neither contacts nor walls.
std::unique_ptr<ContactSystem> make_contact_system(const Scene& scene, Simulation& sim);
}  // namespace fiberdem
