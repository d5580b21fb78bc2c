// Checking a sweep file's overrides against its scenes before anything runs.
#include <string>
#include <vector>

#include "fiberdem/io/scene_io.hpp"
#include "fiberdem/io/toml_reader.hpp"
#include "sweep/spec.hpp"

namespace fiberdem::app::sweep {

namespace {

// Does the base scene have a [packing] table for the pour's bed?
bool scene_has_packing(const fs::path& scene) {
  try {
    const toml::table t = toml::parse_file(scene.string());
    return t.contains("packing");
  } catch (const toml::parse_error&) {
    return true;  // load_scene reports the syntax error
  }
}

}  // namespace

void validate(const Spec& s) {
  std::vector<std::string> base;
  for (const auto& o : s.common) base.push_back(o.spec());
  if (s.pour) {
    if (!scene_has_packing(s.scene))
      throw InputError(s.file.string() + ": scene: " + s.scene.string() +
                       " has no [packing] table to start from the pour's bed");
    // packing.from must name an existing file to validate; the pour does not
    // exist yet, so any existing file stands in (nothing is loaded here).
    base.push_back("packing.from=" + toml_quote(fs::absolute(s.file).string()));
    std::vector<std::string> ps;
    for (const auto& o : s.pour_sets) ps.push_back(o.spec());
    for (const auto& o : s.pour_sets) {
      try {
        (void)load_scene(*s.pour, {o.spec()});
      } catch (const InputError& e) {
        throw InputError(o.where + ": " + e.what());
      }
    }
    try {
      (void)load_scene(*s.pour, ps);
    } catch (const InputError& e) {
      throw InputError(s.file.string() + ": pour.scene: " + e.what());
    }
  }
  const auto check = [&](const std::vector<std::string>& sets, const std::string& where) {
    try {
      (void)load_scene(s.scene, sets);
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
  };
  // Each override alone first (its own line in the message), then together.
  std::vector<std::string> placeholder(base.begin() + static_cast<long>(s.common.size()),
                                       base.end());
  for (const auto& o : s.common) {
    std::vector<std::string> one = {o.spec()};
    one.insert(one.end(), placeholder.begin(), placeholder.end());
    check(one, o.where);
  }
  check(base, s.file.string() + ": scene with [set]");
  for (const auto& block : s.blocks)
    for (const auto& v : block) {
      if (v.pour_sets.empty()) continue;
      std::vector<std::string> ps;
      for (const auto& o : s.pour_sets) ps.push_back(o.spec());
      for (const auto& o : v.pour_sets) ps.push_back(o.spec());
      try {
        (void)load_scene(*s.pour, ps);
      } catch (const InputError& e) {
        throw InputError(v.pour_sets.front().where + ": pour.scene: " + e.what());
      }
    }
  // A variant's overrides together (keys that constrain each other, e.g. a
  // piston's lower and upper positions, may only be valid together); when
  // they fail, the first override that fails alone names the line.
  for (const auto& block : s.blocks)
    for (const auto& v : block) {
      if (v.sets.empty()) continue;
      std::vector<std::string> all = base;
      for (const auto& o : v.sets) all.push_back(o.spec());
      try {
        (void)load_scene(s.scene, all);
        continue;
      } catch (const InputError&) {
      }
      for (const auto& o : v.sets) {
        std::vector<std::string> sets = base;
        sets.push_back(o.spec());
        check(sets, o.where);
      }
      check(all, v.sets.front().where);
    }
}

}  // namespace fiberdem::app::sweep
