#pragma once
// The walls of a scene, the piston included (a piston is a plane wall with a
// prescribed motion and a force sum): per wall its spec (position), its
// motion program, its fiber-wall law parameters per fiber material and the
// force sums of the last step. Owns the walls; the wall-contact stage reads
// them, the assembly pass fills the force sums.
#include <cstdint>
#include <vector>

#include "engine/elements.hpp"
#include "prescribe/wall_motion.hpp"

namespace fiberdem {

struct WallState {
  Wall spec;
  WallMotion motion;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // total force on the wall
  double normal_force = 0.0;  // compressive force along -normal (planes) / radial sum (cylinder)
  double shear_axial = 0.0;   // cylinder: force on the wall along -axis (downward drag)
  int contacts = 0;
};

class WallSet {
 public:
  WallSet() = default;
  explicit WallSet(const Scene& scene);

  const std::vector<WallState>& walls() const { return walls_; }
  std::vector<WallState>& walls() { return walls_; }
  std::size_t size() const { return walls_.size(); }
  bool empty() const { return walls_.empty(); }
  const contact::PairParams& params(std::size_t w, int material) const {
    return fw_params_[w * nmat_ + static_cast<std::size_t>(material)];
  }

  // Prescribed motion over dt (before the drift), driven by the last step's
  // normal forces.
  void advance(double dt);
  // Start-of-run placement: walls with start_gap move to rest that far above
  // the fibers; cycles without `upper` learn their start position.
  void place(const NodeArrays& nodes, const std::vector<FiberRange>& fibers);
  // True when every wall with a motion program has completed it (false when
  // no wall has one).
  bool motion_finished() const;
  // Expected end of the motion programs (s), +inf when unknown or none.
  double motion_end_time() const;
  // The walls' travel since the last call, summed over walls and over calls
  // (a bound on how far any one wall moved; see TravelBounds).
  double update_travel();

  // The force sums of a step: cleared, then one call per wall contact in
  // the assembly order, with the force on the wall at `point`.
  void clear_force_sums();
  void add_contact_force(std::size_t w, const Eigen::Vector3d& force_on_wall,
                         const Eigen::Vector3d& point);

  // Largest wall contact stiffness of element e at the reference overlap
  // (for the critical time step), with the scene's normal law.
  double reference_stiffness(const ContactElement& e, const Material& m, double len) const;

 private:
  std::vector<WallState> walls_;
  std::vector<contact::PairParams> fw_params_;  // per wall and material (w * nmat + m)
  std::size_t nmat_ = 1;
  contact::NormalLawParams normal_;
  std::vector<Eigen::Vector3d> prev_;  // wall points at the last update_travel
  double travel_ = 0.0;
};

}  // namespace fiberdem
