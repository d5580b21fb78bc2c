// Lever-rule distribution of a contact force to the nodes (Eqs. 11-14).
#include "contact/distribute.hpp"

#include <Eigen/Geometry>

namespace fiberdem::contact {

NodeLoads distribute(const Segment& a, double s, const Eigen::Vector3d& point,
                     const Eigen::Vector3d& force) {
  return split(lever_load(a, s, point, force));
}

Eigen::Vector3d point_velocity(const Segment& a, double s, const Eigen::Vector3d& point,
                               const Eigen::Vector3d& v0, const Eigen::Vector3d& v1,
                               const Eigen::Vector3d& w0, const Eigen::Vector3d& w1) {
  const Eigen::Vector3d c = a.p0 + s * (a.p1 - a.p0);
  return (1.0 - s) * v0 + s * v1 + ((1.0 - s) * w0 + s * w1).cross(point - c);
}

}  // namespace fiberdem::contact
