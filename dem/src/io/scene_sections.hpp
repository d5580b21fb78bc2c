#pragma once
#include "io/toml_reader.hpp"

namespace fiberdem::io {
void read_simulation(const TableReader& top, Scene& scene);
void read_materials(const TableReader& top, Scene& scene);
void read_fibers(const TableReader& top, Scene& scene);
void read_constraints(const TableReader& top, Scene& scene);
void read_contact_and_walls(const TableReader& top, Scene& scene);
void read_packing(const TableReader& top, Scene& scene);
}  // namespace fiberdem::io
