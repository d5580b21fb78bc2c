#include "fiberdem/model/quality.hpp"

namespace fiberdem {

// Values and figures from the study of 2026-12-15 (docs/tradeoffs.md,
// data/tradeoff/study.toml): 150 fibers at 10 mm/s; error = relative L2 of
// F_p/A on loading against the paper-settings run of the same bed, mean of
// 3 beds; the replicate scatter (different beds) beside it.
const std::vector<QualityPreset>& quality_presets() {
  static const std::vector<QualityPreset> presets = {
      {"paper", 6e-6,
       "the paper's settings, the study's reference (369-450 s CPU per run on its 150-fiber bed)"},
      {"balanced", 1.2e-5,
       "F_p/A error 12.5 % on loading (3 beds; replicate scatter 10.4 %), mean ratio 0.985, "
       "236 s CPU (1.6-1.9x cheaper than paper)"},
      {"fast", 1.75e-5,
       "F_p/A error 8.6 % on loading (3 beds; replicate scatter 10.4 %), mean ratio 0.977, "
       "175 s CPU (2.1-2.6x cheaper than paper)"},
  };
  return presets;
}

const QualityPreset* find_quality_preset(const std::string& name) {
  for (const auto& p : quality_presets())
    if (name == p.name) return &p;
  return nullptr;
}

}  // namespace fiberdem
