#pragma once
// What `fiberdem run` and `fiberdem sweep` write about a run (run.json,
// run.log, sweep.lock): the hash of the frozen scene copy and UTC time
// stamps. Implemented in dem/src/io/run_folder.cpp.
#include <string>
#include <string_view>

namespace fiberdem {

// The hash of a scene copy as 16 hex digits (64-bit FNV-1a; run.json's
// scene_copy_hash, checked by `fiberdem run --resume`).
std::string content_hash(std::string_view bytes);

// UTC time as 2026-12-22T06:00:00Z.
std::string utc_now();

}  // namespace fiberdem
