#include "fiberdem/model/quality.hpp"

namespace fiberdem {

// Values and figures from the study of 2026-12-15 (docs/tradeoffs.md):
// 150 fibers at 10 mm/s, errors = relative L2 of F_p/A on loading against
// the paper settings, the reference replicate scatter beside them.
const std::vector<QualityPreset>& quality_presets() {
  static const std::vector<QualityPreset> presets = {
      {"paper", 6e-6, 11, "the paper's dt = 6 us and N_n = 11 (the study's reference)"},
      {"balanced", 1.2e-5, 11, "TBD"},
      {"fast", 1.75e-5, 11, "TBD"},
  };
  return presets;
}

const QualityPreset* find_quality_preset(const std::string& name) {
  for (const auto& p : quality_presets())
    if (name == p.name) return &p;
  return nullptr;
}

}  // namespace fiberdem
