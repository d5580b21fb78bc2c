#pragma once
// The contacts and walls of a simulation's last force evaluation, one record
// each (the Python module's structured arrays, docs/python.md). Read from the
// contact stages' own state, the same that contact_forces.csv and
// timeseries.csv are written from: fn, ft, type and the static flag are the
// pair slot's (or wall hit's) values, the force vectors the loads that were
// assembled onto the nodes. Nothing is evaluated again except the contact
// geometry of a fiber pair (point and normal, which the pair table does not
// keep): contact::chain_contact at the node positions the forces were
// computed at, the stage's own classification (docs/architecture.md, stage 3).
//
// Valid after construction, a step, or a fresh start; not between a
// checkpoint restore (load_checkpoint with RestoreMode::resume) and the next
// step, when the stages hold the checkpoint's slots but no loads yet
// (contact_records then throws std::logic_error).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fiberdem/contact/types.hpp"
#include "fiberdem/model/scene.hpp"

namespace fiberdem {

class Simulation;

// One active contact. Element ids are global (fiber by fiber, the bond
// index: fiber f's elements start at FiberRange::first_bond).
struct ContactRecord {
  std::int64_t a = -1;                      // element
  std::int64_t b = -1;                      // partner element (a < b), -1 for a wall contact
  std::int32_t wall = -1;                   // wall index (scene order) of a wall contact, else -1
  std::int32_t fiber_a = -1, fiber_b = -1;  // fibers of a and b (-1 for a wall)
  contact::ContactType type = contact::ContactType::hemisphere_hemisphere;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // middle of the overlap (m)
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, from b (the wall) to a
  // Force on a (b receives minus it), split along the normal: normal_force =
  // fn * normal, tangential_force = the rest (friction with its damping), N.
  Eigen::Vector3d normal_force = Eigen::Vector3d::Zero();
  Eigen::Vector3d tangential_force = Eigen::Vector3d::Zero();
  double fn = 0.0;        // normal force incl. damping, >= 0 (contact_forces.csv normal_force_N)
  double ft = 0.0;        // |tangential force| (contact_forces.csv tangential_force_N)
  double overlap = 0.0;   // delta > 0 (m)
  bool sticking = false;  // static contact, |F_t| < mu F_n (contact_forces.csv static)
};

// Fiber pairs first (ascending (a, b): the rows of contact_forces.csv at
// this step, in their order), then wall contacts (by element, wall, end:
// the assembly order). Empty for a scene without contacts and walls.
std::vector<ContactRecord> contact_records(const Simulation& sim);

// One wall: its place and motion now and the force sums of the last step
// (the timeseries.csv columns <name>_position_m, _force_N, _fx/_fy/_fz_N).
struct WallStatus {
  std::string name;
  Wall::Kind kind = Wall::Kind::plane;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // plane: a point; cylinder: on the axis
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // plane: into the fibers; cylinder: axis
  double radius = 0.0;                                // cylinder inner radius
  double position = 0.0;                              // point . travel_axis (m)
  // Velocity of the coming step (the motion program's current segment; zero
  // when there is none or it has ended), m/s.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // total contact force on the wall (N)
  // Planes: compressive force along -normal; cylinder: the outward radial
  // sum (the container's radial force), N.
  double normal_force = 0.0;
  double shear_axial = 0.0;  // cylinder: force along -axis (drag of the fibers), N
  int contacts = 0;
  std::int64_t motion_segment = -1;  // index in the program, -1 without a program
  bool motion_finished = false;
};

std::vector<WallStatus> wall_status(const Simulation& sim);

}  // namespace fiberdem
