#pragma once
// The three VTK PolyData snapshots of a run (docs/visualization.md):
//   fibers:   each fiber a polyline through its nodes (point data radius,
//             node force magnitude, velocity; cell data fiber index);
//   walls:    each wall as polygons at its current position: a flat wall as
//             a disc of the container's radius where the scene has a
//             cylinder (else a square around the fibers), the cylinder as a
//             ring of quads spanning the flat walls and the fibers along its
//             axis; cell data wall index, normal force, force vector;
//   contacts: each active contact of the last step as a vertex with its
//             force on element a, normal, F_n, |F_t|, type, sticking, wall.
#include <string>

#include "fiberdem/simulation.hpp"

namespace fiberdem::vtk {

std::string fibers_vtp(const Simulation& sim, VtkFormat format);
// Only for a simulation with walls (sim.contacts() with walls).
std::string walls_vtp(const Simulation& sim, VtkFormat format);
// Only for a simulation with a contact system (sim.contacts()).
std::string contacts_vtp(const Simulation& sim, VtkFormat format);

// Polygon sides of a disc or cylinder.
inline constexpr int kRoundSides = 48;

}  // namespace fiberdem::vtk
