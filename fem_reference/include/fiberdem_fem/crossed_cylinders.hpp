#pragma once
// Two identical elastic cylinders with crossing angle theta pressed together
// without friction (paper Fig. 5): F_n against the approach of the two axes
// delta_n (the DEM overlap). deal.II stays in the .cpp.
#include <cstdint>
#include <string>
#include <vector>

#include "fiberdem_fem/report.hpp"

namespace fiberdem::fem {

struct CrossedCylindersParameters {
  double radius = 10e-3;           // m (paper: 20 mm cords)
  double length = 100e-3;          // m
  double youngs_modulus = 6.35e6;  // Pa
  double poisson_ratio = 0.3;
  double crossing_angle_deg = 90.0;  // angle between the axes, (0, 90]
  // Mesh at refinement 0; --refine N adds N refinements of the contact zone.
  unsigned axial_cells = 8;          // over the modeled length
  unsigned contact_refinements = 5;  // graded levels towards the contact point
  double contact_zone_radius = 0.8;  // / radius: zone refined by --refine
  unsigned fe_degree = 2;
  // Overlaps delta_n / r at which F_n is recorded, increasing.
  std::vector<double> overlaps{0.001, 0.0025, 0.005, 0.01, 0.02, 0.04, 0.07, 0.1, 0.15, 0.2};
  // Contact: Signorini at the candidate nodes, primal-dual active set, then
  // projected Gauss-Seidel if the set cycles.
  unsigned max_active_set_iterations = 40;
  bool rigid_partner = false;  // verification: B rigid, W = 0

  bool write_vtu = true;
  // Diagnostics: the image-weight check on stderr (fiberdem-fem --verbose;
  // not a .prm entry, results unchanged).
  bool verbose = false;
  // Which solver produced the run (not a .prm entry; fiberdem-fem --solver):
  // false: dense compliance + LCP (run_crossed_cylinders), true: the
  // distributed active set (run_crossed_cylinders_distributed). Only adds a
  // preamble line to the CSV.
  bool distributed = false;

  std::string validate() const;
  ParameterList as_list() const;
};

struct CrossedCylindersPoint {
  double overlap;          // m, delta_n
  double force;            // N, F_n
  double patch_area;       // m^2, area with positive pressure
  double patch_radius_x;   // m, extent of the patch along the bisector of the axes
  double patch_radius_y;   // m, extent across it
  double max_penetration;  // m, largest violation of g >= 0 after the LCP solve
  unsigned iterations;     // active-set iterations + projected Gauss-Seidel sweeps
  // Finite-body check (see crossed_cylinders.md): C = 2 (w_FEM(0) - w_halfspace(0)) / F
  // for A loaded by the Hertz pressure of this overlap, and the Hertz force
  // corrected by it, delta = delta_Hertz(F) + C F.
  double bulk_compliance;    // m/N, C (negative: the fixed axial plane stiffens)
  double hertz_finite_body;  // N
};

struct CrossedCylindersResult : PhasedRunInfo {
  std::vector<CrossedCylindersPoint> points;
  // Distributed solver only: MPI ranks, CG iterations over all overlaps, AMG
  // set-up time (slowest rank).
  unsigned n_ranks = 1;
  unsigned linear_iterations = 0;
  double amg_setup_time_s = 0.0;
};

CrossedCylindersParameters read_crossed_cylinders_parameters(const std::string& prm_file);
std::string default_crossed_cylinders_prm();
CrossedCylindersResult run_crossed_cylinders(const CrossedCylindersParameters& params,
                                             unsigned refinement, const std::string& out_dir);
// The distributed solver (crossed_cylinders_mpi.cpp, issue 21): p4est mesh,
// Trilinos, AMG-preconditioned CG, primal-dual active set on the full system,
// no compliance matrix. Runs on all ranks of MPI_COMM_WORLD (MPI must be
// initialised); every rank returns the same result.
CrossedCylindersResult run_crossed_cylinders_distributed(const CrossedCylindersParameters& params,
                                                         unsigned refinement);
CsvTable crossed_cylinders_table(const CrossedCylindersParameters& params,
                                 const CrossedCylindersResult& result);
std::string crossed_cylinders_summary_json(const CrossedCylindersParameters& params,
                                           const CrossedCylindersResult& result);

// Hertz for two equal crossed cylinders: F = (2/3) E/(1-nu^2) sqrt(r) delta^1.5.
double hertz_crossed_cylinders(double r, double e, double nu, double delta);

// Hertz for two equal cylinders whose axes cross at theta (elliptical contact,
// Johnson, Contact Mechanics, 1985, Sec. 4.2): relative curvatures
// A = sin^2(theta/2)/r along the bisector, B = cos^2(theta/2)/r across it,
// E* = E / (2 (1 - nu^2)). Equals hertz_crossed_cylinders at 90 deg.
struct HertzEllipse {
  double force;        // N
  double semi_axis_a;  // m, along the bisector of the axes (the longer one)
  double semi_axis_b;  // m, across it
  double p0;           // Pa, peak pressure
  double k_e;          // complete elliptic integral K(e), e^2 = 1 - b^2/a^2
};
HertzEllipse hertz_crossed_cylinders_angle(double r, double e, double nu, double theta_rad,
                                           double delta);

}  // namespace fiberdem::fem
