#pragma once
// Multi-contact bending (issue 17, item 1): a fiber of the paper's section on
// two fixed rigid crossing rods a span lambda apart, pushed at mid-span by a
// third rigid rod (the indenter) through a prescribed travel, frictionless.
// The continuum reference for the DEM's three-rod test.
//
// Formulation (multi_contact_beam.md): 2D plane stress, small strain. The
// fiber is a beam of depth h = 2 r whose out-of-plane width b = 3 pi r / 8
// makes b h^3 / 12 = pi r^4 / 4, the circular section's I, so E I is the
// fiber's. The rods cross at 90 deg: in the plane they are discs of radius
// R_rod, frictionless Signorini obstacles (signorini.hpp). Neglected: the 3D
// crossed-cylinder contact (point contact, local flattening of a round
// fiber), the circle's shear stiffness (the rectangle's k G A is 0.71x the
// circle's) and geometric nonlinearity (travel / span <= 0.05).
// deal.II stays in the .cpp.
#include <cstdint>
#include <string>
#include <vector>

#include "fiberdem_fem/report.hpp"

namespace fiberdem::fem {

struct MultiContactBeamParameters {
  double radius = 1.2e-3;          // m, fiber radius r (depth h = 2 r)
  double rod_radius = 1.2e-3;      // m, rigid rods (support and indenter)
  double span = 6e-3;              // m, lambda: distance of the two support rods
  double length_over_span = 3.0;   // fiber length L / lambda (free ends beyond the supports)
  double youngs_modulus = 6.35e6;  // Pa
  double poisson_ratio = 0.3;
  // Mesh at refinement 0: square Q2 cells, cells_through_depth across h;
  // graded levels in discs around the three contact points from zone r down
  // to inner_radius r. Each --refine level halves every cell.
  unsigned cells_through_depth = 4;
  unsigned contact_refinements = 4;
  double contact_zone = 0.6;   // / r: candidate surface |x - x_c| <= zone r, graded zone
  double inner_radius = 0.25;  // / r: innermost graded disc
  unsigned fe_degree = 2;
  std::vector<double> travels{0.001, 0.002, 0.005, 0.01, 0.02};  // w / lambda, increasing
  unsigned max_active_set_iterations = 40;
  bool write_vtu = true;

  // Out-of-plane width b = 3 pi r / 8 (equal E I) and the section's I.
  double width() const;
  double second_moment_of_area() const;  // pi r^4 / 4 = b h^3 / 12
  std::string validate() const;
  ParameterList as_list() const;
};

struct MultiContactBeamPoint {
  double travel;               // m, w: indenter travel towards the supports
  double force;                // N, indenter force (= twice one support's)
  double axis_deflection;      // m, u_y(axis, support) - u_y(axis, mid-span)
  double indenter_half_width;  // m, outermost loaded node of the indenter patch
  double support_half_width;   // m, half the extent of the support patch
  double support_centre;       // m, force-weighted x of the support patch - lambda/2
  double max_penetration;      // m
  unsigned iterations;         // LCP solves of the rigid-offset root find
};

struct MultiContactBeamResult : ContactRunInfo {
  std::vector<MultiContactBeamPoint> points;
};

MultiContactBeamParameters read_multi_contact_beam_parameters(const std::string& prm_file);
std::string default_multi_contact_beam_prm();
// out_dir empty: no VTU. Never throws on a failed solve: success = false.
MultiContactBeamResult run_multi_contact_beam(const MultiContactBeamParameters& params,
                                              unsigned refinement, const std::string& out_dir);
// multi_contact_beam_lambda<span in mm>_refine<N>
std::string multi_contact_beam_stem(const MultiContactBeamParameters& params, unsigned refinement);
CsvTable multi_contact_beam_table(const MultiContactBeamParameters& params,
                                  const MultiContactBeamResult& result);
std::string multi_contact_beam_summary_json(const MultiContactBeamParameters& params,
                                            const MultiContactBeamResult& result);

// Three-point bending of a simply supported beam, mid-span load:
// F = w / (lambda^3 / (48 E I) + lambda / (4 k G A)) (Timoshenko; k = 0 or
// infinite shear stiffness: Euler-Bernoulli, pass shear_area = 0).
double three_point_bending_force(double span, double e, double nu, double second_moment,
                                 double shear_area, double travel);

}  // namespace fiberdem::fem
