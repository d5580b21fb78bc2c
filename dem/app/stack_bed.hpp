#pragma once
// The cost-growth beds of `fiberdem bench growth_*` (issue 22 item 6): a
// poured, densified bed stacked into a taller bed of any fiber count in the
// same cylinder, so that the lateral structure (contacts per element, the
// container's share per unit height, solid fraction) stays the bed's and only
// the height changes. No pour: an 8,000-fiber pour takes hours on this machine.
//
// Copy k of the bed is rotated by k x `angle` about the container axis (the
// z axis through x = y = 0) and shifted up by k x `shift`, shift = the bed's
// extent (lowest to highest node, plus one fiber diameter) + `clearance`, so
// the element envelopes (capsules of radius r around the node chains) of two
// copies are at least `clearance` apart. Then the `count` fibers with the
// lowest centre (mean node height) are kept, in stack order (copy by copy,
// each in the bed's own fiber order).
#include <cstddef>
#include <span>
#include <vector>

#include "fiberdem/model/bond.hpp"
#include "fiberdem/model/fiber_state.hpp"

namespace fiberdem::app {

struct StackedBed {
  std::vector<Vec3> x;             // nodes, fiber after fiber
  std::vector<BondState> bonds;    // bonds, fiber after fiber
  std::vector<std::size_t> source; // bed fiber of each kept fiber
  std::vector<std::size_t> copy;   // copy of each kept fiber
  std::size_t copies = 0;          // copies stacked
  double shift = 0.0;              // height between copies (m)
};

// x: the bed's nodes (fibers of `nodes` nodes each, fiber after fiber);
// bonds: its bonds (nodes - 1 per fiber). Bond vectors (shear force, bend
// moment, axis) turn with their copy; the twist moment is a scalar.
// Throws std::invalid_argument on inconsistent sizes, count == 0, nodes < 2,
// radius or clearance < 0.
StackedBed stack_bed(std::span<const Vec3> x, std::span<const BondState> bonds, std::size_t nodes,
                     double radius, std::size_t count, double clearance, double angle);

}  // namespace fiberdem::app
