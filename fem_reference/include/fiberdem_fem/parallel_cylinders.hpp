#pragma once
// Two identical parallel elastic cylinders pressed together without friction,
// plane strain (force per unit length F' against the approach of the axes
// delta, the DEM overlap), to check the shape of the paper's Eq. 18. By
// symmetry the interface is the mid-plane: one quarter disc (the half below
// the axis, one side of the vertical symmetry plane) on a rigid frictionless
// flat. deal.II stays in the .cpp.
#include <cstdint>
#include <string>
#include <vector>

#include "fiberdem_fem/report.hpp"

namespace fiberdem::fem {

struct ParallelCylindersParameters {
  double radius = 10e-3;           // m
  double youngs_modulus = 6.35e6;  // Pa
  double poisson_ratio = 0.3;
  // Eq. 18 is per contact length L_c only up to its log term: L_c for the
  // eq18_* columns (the 100 mm cords of the paper's calibration test).
  double eq18_contact_length = 0.1;  // m
  double eq18_kappa = 2.5;
  // Mesh: global refinements of the 3-cell quarter disc, then graded levels
  // towards the contact point; --refine N adds N graded levels.
  unsigned global_refinements = 2;
  unsigned contact_refinements = 8;
  double contact_zone = 0.6;   // / radius: candidate surface x <= zone r, graded zone
  double inner_radius = 0.01;  // / radius: innermost graded ring
  unsigned fe_degree = 2;
  std::vector<double> overlaps{0.001, 0.002, 0.005, 0.01, 0.02, 0.05};  // delta / r
  unsigned max_active_set_iterations = 40;

  std::string validate() const;
  ParameterList as_list() const;
};

struct ParallelCylindersPoint {
  double overlap;           // m, delta (approach of the two axes)
  double force_per_length;  // N/m, F'
  double half_width;        // m, 2 sqrt(sum f x^2 / sum f) (exact for Hertz's pressure)
  double last_active_x;     // m, outermost node with positive force
  double first_free_x;      // m, next candidate node outwards (gap open)
  double max_penetration;   // m
  unsigned iterations;
};

struct ParallelCylindersResult : PhasedRunInfo {
  std::vector<ParallelCylindersPoint> points;
};

ParallelCylindersParameters read_parallel_cylinders_parameters(const std::string& prm_file);
std::string default_parallel_cylinders_prm();
ParallelCylindersResult run_parallel_cylinders(const ParallelCylindersParameters& params,
                                               unsigned refinement);
CsvTable parallel_cylinders_table(const ParallelCylindersParameters& params,
                                  const ParallelCylindersResult& result);
std::string parallel_cylinders_summary_json(const ParallelCylindersParameters& params,
                                            const ParallelCylindersResult& result);

// Plane-strain Hertz for two equal cylinders (Johnson 1985, Ch. 4, 2D contact):
// b = sqrt(4 F' R / (pi E*)), 1/R = 2/r, 1/E* = 2 (1 - nu^2) / E.
double hertz_2d_half_width(double r, double e, double nu, double force_per_length);
// Eq. 18 divided by L_c: F' = kappa pi E/(1-nu^2) delta / (2 (1.8864 + ln(L_c / (2 b)))),
// b = sqrt(2 r delta).
double eq18_force_per_length(double r, double e, double nu, double contact_length, double kappa,
                             double delta);

}  // namespace fiberdem::fem
