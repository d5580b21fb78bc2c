// Initial motion of [[fibers]] (velocity, angular_velocity, node_velocities,
// node_angular_velocities). The rules (finite, one entry per node, a fixed
// node starts at rest) are Scene::validate()'s (docs/scene-format.md,
// "Initial velocities").
#include <string>

#include "io/scene_sections.hpp"

namespace fiberdem::io {

// Initial velocity and spin of a fiber (rigid body about its centre of mass)
// and the optional per-node additions.
void read_initial_motion(const TableReader& r, FiberSpec& f) {
  f.velocity = r.vec3("velocity", f.velocity);
  f.angular_velocity = r.vec3("angular_velocity", f.angular_velocity);
  f.node_velocities = r.vec3_list("node_velocities");
  f.node_angular_velocities = r.vec3_list("node_angular_velocities");
}

// A node fixed in translation (rotation) must start at rest: no rigid-body
// velocity (spin) on its fiber and a zero per-node entry.
void check_fixed_at_rest(const TableReader& r, const Scene& s, const FixedNode& fx) {
  const FiberSpec& f = s.fibers[static_cast<std::size_t>(fx.fiber)];
  const auto k = static_cast<std::size_t>(fx.node < 0 ? f.nodes + fx.node : fx.node);
  const std::string fib = "fibers[" + std::to_string(fx.fiber) + "]";
  if (fx.translation) {
    r.require(f.velocity.isZero(0.0) && f.angular_velocity.isZero(0.0), "translation",
              "the node is on " + fib +
                  ", which has an initial velocity or angular_velocity; a fixed "
                  "node must start at rest (give the other nodes node_velocities instead)");
    r.require(f.node_velocities.size() <= k || f.node_velocities[k].isZero(0.0), "translation",
              "the node has a non-zero " + fib + ".node_velocities entry; a fixed node must start at rest");
  }
  if (fx.rotation) {
    r.require(f.angular_velocity.isZero(0.0), "rotation",
              "the node is on " + fib + ", which has an initial angular_velocity; a fixed node must start at rest");
    r.require(f.node_angular_velocities.size() <= k || f.node_angular_velocities[k].isZero(0.0), "rotation",
              "the node has a non-zero " + fib +
                  ".node_angular_velocities entry; a fixed node must start at rest");
  }
}

}  // namespace fiberdem::io
