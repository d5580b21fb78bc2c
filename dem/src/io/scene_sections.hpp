#pragma once
#include "fiberdem/io/toml_reader.hpp"

namespace fiberdem::io {
void read_simulation(const TableReader& top, Scene& scene);
void read_materials(const TableReader& top, Scene& scene);
void read_fibers(const TableReader& top, Scene& scene);
void read_constraints(const TableReader& top, Scene& scene);
void read_contact_and_walls(const TableReader& top, Scene& scene);
void read_packing(const TableReader& top, Scene& scene);
// The packing's fibers, after Scene::validate() accepted its spec.
void place_packing(const TableReader& top, Scene& scene);
// dem/src/io/fiber_motion.cpp: a fiber's initial motion (the rules, including
// that a fixed node starts at rest, are Scene::validate()'s).
void read_initial_motion(const TableReader& r, FiberSpec& f);
// File rule: a fixed node starts at rest (code-built scenes may differ).
void check_fixed_at_rest(const TableReader& r, const Scene& s, const FixedNode& fx);
}  // namespace fiberdem::io
