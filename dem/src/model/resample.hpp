#pragma once
// Resampling a fiber chain to another node count (scene key
// packing.resample, docs/scene-format.md): a settled packing made at one N_n
// restarts at another, so a convergence study in N_n compares one packing
// instead of independent pours (docs/resolution.md).
//
// Positions: new node j sits at the old chain's index parameter
// u = j (n_old - 1) / (n_new - 1), linear between the old nodes around it, so
// a subsample (41 -> 21 -> 11) keeps old nodes exactly.
// Bond states: the stored shear force, twist moment and bend moment of a
// bond (Eqs. 3-6 accumulated) are the section's resultants, which do not
// depend on the element length; a new bond takes the mean of the old bonds
// its parameter interval covers, weighted by the overlap, with its shear and
// bend parts projected perpendicular to its own axis. For a straight rest
// shape this keeps the fiber's internal loads, so a fiber in equilibrium
// stays (nearly) in equilibrium at the new N_n (tests/model/resample_test.cpp).
#include <span>

#include "fiberdem/model/bond.hpp"
#include "fiberdem/model/fiber_state.hpp"

namespace fiberdem {

// x_old: n_old >= 2 positions, b_old: n_old - 1 states; x_new: n_new >= 2
// slots, b_new: n_new - 1 slots (written).
void resample_chain(std::span<const Vec3> x_old, std::span<const BondState> b_old,
                    std::span<Vec3> x_new, std::span<BondState> b_new);

}  // namespace fiberdem
