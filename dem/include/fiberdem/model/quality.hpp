#pragma once
// Quality presets (`simulation.quality`, docs/tradeoffs.md): defaults for
// the numerical knobs of a scene, chosen from the speed-accuracy study
// (`fiberdem tradeoff data/tradeoff/study.toml`). A preset sets the time step
// when the scene gives none (an explicit `simulation.dt` wins). It leaves the
// nodes per fiber alone: the study found no cheaper N_n than the paper's 11
// worth having (fewer nodes change F_p by +75 % and more). The physical
// experiment (piston speed, materials, friction) is never changed.
#include <string>
#include <vector>

namespace fiberdem {

struct QualityPreset {
  const char* name;
  double dt;             // s, simulation.dt
  const char* measured;  // the study's measured error and cost (docs/tradeoffs.md)
};

// The presets, "paper" first.
const std::vector<QualityPreset>& quality_presets();
// nullptr when the name is none of them.
const QualityPreset* find_quality_preset(const std::string& name);

}  // namespace fiberdem
