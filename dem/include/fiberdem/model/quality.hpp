#pragma once
// Quality presets (`simulation.quality`, docs/tradeoffs.md): defaults for
// the numerical knobs of a scene, chosen from the speed-accuracy study
// (`fiberdem tradeoff data/tradeoff/study.toml`). A preset only fills keys the
// scene leaves out (an explicit `simulation.dt` or `nodes` wins). The
// physical experiment (piston speed, materials, friction) is never changed.
#include <string>
#include <vector>

namespace fiberdem {

struct QualityPreset {
  const char* name;
  double dt;             // s, simulation.dt
  int nodes;             // N_n of packed and listed fibers
  const char* measured;  // the study's measured error and cost (docs/tradeoffs.md)
};

// The presets, "paper" first.
const std::vector<QualityPreset>& quality_presets();
// nullptr when the name is none of them.
const QualityPreset* find_quality_preset(const std::string& name);

}  // namespace fiberdem
