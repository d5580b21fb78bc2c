#pragma once
// The blocks of a sweep file whose product is the set of cases: [[cases]],
// [zip], [grid] and [one_at_a_time] (docs/sweep.md).
#include "fiberdem/io/toml_reader.hpp"
#include "sweep/spec.hpp"

namespace fiberdem::app::sweep {

// Reads the four blocks, in this order, into s.blocks and s.param_keys.
void read_blocks(const io::TableReader& top, Spec& s);

}  // namespace fiberdem::app::sweep
