#pragma once
// Critical time step estimates (docs/model.md, "Time step").
#include <vector>

#include "fiberdem/model/fiber_state.hpp"

namespace fiberdem {

// Highest angular frequency of the linearized bonded fiber (straight, at
// rest): 6 DOF per node (translation, rotation), stiffness of Eqs. 3-6
// assembled exactly, lumped masses and inertias. Fixed DOFs are removed.
// For velocity Verlet the undamped stability limit is dt < 2 / omega_max.
double fiber_max_frequency(const BondParams& p, const std::vector<double>& mass,
                           const std::vector<double>& inertia,
                           const std::vector<bool>& fixed_translation,
                           const std::vector<bool>& fixed_rotation);

}  // namespace fiberdem
