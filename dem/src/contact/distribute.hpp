#pragma once
// Force distribution to the nodes of an element (paper Eqs. 11-14).
//
// A force F at `point` on element a = [p0, p1] goes to the nodes by the lever
// rule, f0 = (1 - s) F, f1 = s F (Eqs. 11-14 with lambda1 = s L,
// lambda2 = (1 - s) L). The lever rule carries the moment of F about p0 only
// for the axis point c = p0 + s (p1 - p0); the rest, (point - c) x F (lever
// arm from the axis to the surface point), goes to the nodes as torques
// m0 = (1 - s) M, m1 = s M. Then f0 + f1 = F and
// p0 x f0 + p1 x f1 + m0 + m1 = point x F exactly: total force and total
// torque about any point are preserved.
// For the partner b of a fiber pair call distribute(b, g.t, g.point, -force).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "contact/segment_distance.hpp"

namespace fiberdem::contact {

struct NodeLoads {
  Eigen::Vector3d f0, f1, m0, m1;
};

// The load of F at `point` on a before the split: F, its moment about the
// axis point c = p0 + s (p1 - p0) and s. The fiber-pair loop keeps these
// records (one per side) and sums their splits per element in a fixed order;
// distribute() is split(lever_load(...)). Inline: the pair loop calls it.
// A nearly parallel fiber pair's elastic node forces (contact/fiber_line.hpp)
// are not of that form (f0 and f1 need not be parallel): they add a node
// force pair -c at node 0, +c at node 1 (`couple`; off for every other
// contact, whose split is then bit for bit the former one).
struct LeverLoad {
  Eigen::Vector3d f, m;
  double s;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  bool couple = false;
  static LeverLoad zero() { return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0}; }
};
inline LeverLoad lever_load(const Segment& a, double s, const Eigen::Vector3d& point,
                            const Eigen::Vector3d& force) {
  const Eigen::Vector3d c = a.p0 + s * (a.p1 - a.p0);  // axis point of the contact
  return {force, (point - c).cross(force), s};
}
// Adds node forces e0, e1 to a record: f += e0 + e1, c += (1 - s) e1 - s e0,
// so that its split gets exactly e0 more at node 0 and e1 more at node 1
// (up to round-off).
inline void add_node_forces(LeverLoad& l, const Eigen::Vector3d& e0, const Eigen::Vector3d& e1) {
  l.f += e0 + e1;
  l.c += (1.0 - l.s) * e1 - l.s * e0;
  l.couple = true;
}
// Eqs. 11-14: f0 = (1 - s) F, f1 = s F, m0 = (1 - s) M, m1 = s M.
inline NodeLoads split(const LeverLoad& l) {
  const double w0 = 1.0 - l.s;
  if (l.couple) return {w0 * l.f - l.c, l.s * l.f + l.c, w0 * l.m, l.s * l.m};
  return {w0 * l.f, l.s * l.f, w0 * l.m, l.s * l.m};
}

NodeLoads distribute(const Segment& a, double s, const Eigen::Vector3d& point,
                     const Eigen::Vector3d& force);

// Velocity of a's material point at `point`, the dual of distribute:
// v = (1 - s) v0 + s v1 + ((1 - s) w0 + s w1) x (point - a(s)). With it the
// contact force does the same power on the point as the node loads on the
// nodes (F . v = f0 . v0 + f1 . v1 + m0 . w0 + m1 . w1), so v_rel for
// evaluate_contact is point_velocity(a, ...) - point_velocity(b, ...).
Eigen::Vector3d point_velocity(const Segment& a, double s, const Eigen::Vector3d& point,
                               const Eigen::Vector3d& v0, const Eigen::Vector3d& v1,
                               const Eigen::Vector3d& w0, const Eigen::Vector3d& w1);

}  // namespace fiberdem::contact
