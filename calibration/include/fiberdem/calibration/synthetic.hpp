#pragma once
// Synthetic calibration data from known parameters plus noise, for tests and
// for the example files in data/calibration/. Files written from these are
// labelled SYNTHETIC in their '#' comment lines, with the true values and the
// command that made them: none may pose as a measurement.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fiberdem/calibration/cantilever_decay.hpp"
#include "fiberdem/calibration/damping_fit.hpp"
#include "fiberdem/calibration/force_curve.hpp"

namespace fiberdem::calibration {

struct KappaSynthOptions {
  ContactMaterial material;
  CurveLaw law = CurveLaw::skewed_cylinders;
  double kappa = 2.5;
  double modulus_factor = 1.0;  // true E_c = modulus_factor * material.youngs
  double angle_rad = 0.5 * pi;
  std::optional<double> contact_length;
  double max_overlap = 2e-3;  // [m]; points at max_overlap * i / n, i = 1..n
  int points = 30;
  double noise = 0.0;        // relative standard deviation of the force
  double noise_floor = 0.0;  // absolute standard deviation added in quadrature [N]
  std::uint64_t seed = 1;
  double outlier_fraction = 0.0;  // share of points multiplied by outlier_factor
  double outlier_factor = 3.0;
  bool write_std = true;  // fill force_std_N with the true sigma (if noise > 0)
  std::string validate() const;
};

// Points F_i = F_true(delta_i) + sigma_i z_i, sigma_i^2 = (noise F_true)^2 +
// noise_floor^2, z_i standard normal (NormalGenerator(seed)); outliers chosen
// by the same generator (drawn for every point, so the noise does not
// depend on outlier_fraction).
ForceCurve synth_force_curve(const KappaSynthOptions& o);

struct DampingSynthOptions {
  ImpactModel model;
  double beta_c = 0.016;
  double speed_min = 0.05;  // [m/s]
  double speed_max = 1.0;
  int points = 20;     // speeds evenly spaced in [speed_min, speed_max]
  double noise = 0.0;  // absolute standard deviation of the restitution
  std::uint64_t seed = 1;
  bool write_std = true;
  std::string validate() const;
};

struct SynthRestitution {
  RestitutionData data;
  std::string error;  // a forward simulation failed
};
SynthRestitution synth_restitution(const DampingSynthOptions& o);

struct RingDownSynthOptions {
  CantileverDecayModel model;
  double beta_b = 0.0335;
  double tip_speed = 0.05;  // v0 [m/s]
  double periods = 20.0;    // record length in continuum first-mode periods
  int points = 400;         // samples evenly spaced in (0, end]
  double noise = 0.0;       // absolute displacement noise (std) [m]
  std::uint64_t seed = 1;
  std::string validate() const;
};
struct SynthRingDown {
  DecayData data;
  std::string error;
};
SynthRingDown synth_ring_down(const RingDownSynthOptions& o);

// CSV writers. `comments` are written first, one '# ' line each.
bool write_force_curve_csv(const std::string& path, const ForceCurve& c,
                           const std::vector<std::string>& comments, std::string& error);
bool write_restitution_csv(const std::string& path, const RestitutionData& d,
                           const std::vector<std::string>& comments, std::string& error);

bool write_decay_csv(const std::string& path, const DecayData& d,
                     const std::vector<std::string>& comments, std::string& error);

}  // namespace fiberdem::calibration
