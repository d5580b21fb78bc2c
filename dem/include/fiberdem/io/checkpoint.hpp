#pragma once
// Checkpoints: the complete dynamic state of a Simulation (nodes incl. the
// forces of the last step, bond increments, contact histories by pair
// identity, wall positions and motion-program state, time and step count),
// written atomically with a version header and a checksum. Restoring and
// continuing gives the same bits as an uninterrupted run.
#include <filesystem>
#include <string>

#include "fiberdem/simulation.hpp"

namespace fiberdem {

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void save_checkpoint(const Simulation& sim, const std::filesystem::path& file);

// What to take from a checkpoint.
enum class RestoreMode {
  resume,   // everything: the same scene continues
  packing,  // fibers (nodes, bonds, fiber-fiber histories); time reset to 0,
            // walls keep the new scene's definition
  resample, // as packing, but the fibers' chains are resampled from the
            // file's node count to the scene's (model/resample.hpp) and the
            // fiber-fiber histories dropped (scene key packing.resample)
};
// Throws CheckpointError (corrupt, truncated, version or size mismatch)
// without modifying `sim` unless the whole file is valid.
void load_checkpoint(Simulation& sim, const std::filesystem::path& file, RestoreMode mode);

}  // namespace fiberdem
