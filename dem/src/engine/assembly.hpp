#pragma once
// The assembly pass: the loads of a step's contacts and bonds into the node
// forces and moments, in one fixed order per node, whatever the thread count:
//   1. fiber pairs: per element, the split (Eqs. 11-14, contact::split) of
//      its records in ascending pair order, i-side then j-side; the two end
//      sums go to its nodes (node n gets element n-1's end-1 sum, then
//      element n's end-0 sum);
//   2. walls: the hits in slot order (element-major), each through
//      contact::distribute (Eqs. 11-14), and the walls' force sums;
//   3. bonds: per fiber, bond by bond (Eqs. 1-10 loads, computed by the
//      bond stage in Simulation::apply_bonds).
// Changing this order changes the bits of every result.
#include <vector>

#include "engine/fiber_contacts.hpp"
#include "engine/wall_contacts.hpp"
#include "fiberdem/model/bond.hpp"

namespace fiberdem {

// 1. Fiber pairs (fibers own disjoint nodes: a thread per block of fibers).
void assemble_pairs(NodeArrays& nd, const ElementTable& el, const FiberPairContacts& pairs,
                    int threads);

// 2. Walls: node loads, the walls' force sums and stats.fiber_wall.
void assemble_walls(NodeArrays& nd, const ElementTable& el, const FiberWallContacts& contacts,
                    WallSet& walls, ContactStats& stats);

// 3. Bonds of one fiber (called per fiber inside the bond stage's parallel
// region, after the loads of every bond are made).
inline void assemble_bonds_of_fiber(NodeArrays& nd, const FiberRange& fr,
                                    const std::vector<BondLoad>& loads) {
  for (std::uint32_t k = 0; k + 1 < fr.nodes; ++k) {
    const auto& l = loads[fr.first_bond + k];
    const std::uint32_t i = fr.first_node + k;
    nd.f[i] -= l.force_j;
    nd.m[i] += l.moment_i;
    nd.f[i + 1] += l.force_j;
    nd.m[i + 1] += l.moment_j;
  }
}

}  // namespace fiberdem
