#pragma once
// Scene files (TOML) -> validated Scene. Every rule violation is reported as
// InputError naming the file, line, key and the broken rule; nothing is
// written by the parser.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "fiberdem/model/scene.hpp"

namespace fiberdem {

// InputError is declared in fiberdem/model/scene.hpp.

// overrides: "key.path=value" strings from --set (value in TOML syntax, e.g.
// simulation.dt=1e-5, fibers.0.nodes=21, contact.tangential_model="coulomb";
// a bare word is taken as a string).
Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
// The text of a scene file, with load_scene's checks (a regular file, not
// empty or comment-only): `fiberdem run` parses it and keeps this copy.
std::string read_scene_file(const std::filesystem::path& file);
Scene parse_scene(const std::string& text, const std::string& source_name,
                  const std::vector<std::string>& overrides = {});

// Checks that need the built state (critical time step): throws InputError.
void validate_time_step(const Scene& scene, double critical_dt);

// The folder `fiberdem run` writes to without --out: the scene's
// output.dir, else out/<scene file stem>; relative to the working directory.
std::filesystem::path default_output_dir(const Scene& scene);
// The same for a scene file, reading only its [output] dir (the scene is not
// loaded: a compression finds its pour's checkpoint with it). Throws
// InputError when the file cannot be read or dir is not a string.
std::filesystem::path default_output_dir_of(const std::filesystem::path& scene_file);

// Levenshtein-nearest candidate, or empty when nothing is close.
std::string nearest_key(const std::string& key, const std::vector<std::string>& candidates);

}  // namespace fiberdem
