#pragma once
// Large-deflection cantilever (paper Fig. 2b) as a 3D continuum with the
// fiber's circular cross-section, or as a faster 2D plane-stress rectangle of
// height h = 2 r: the FEM reference for the bonded-fiber bending test.
// deal.II stays in the .cpp.
#include <cstdint>
#include <string>
#include <vector>

#include "fiberdem_fem/report.hpp"

namespace fiberdem::fem {

struct CantileverParameters {
  // Geometry and material: the paper's fiber (aspect ratio L / (2r) = 25).
  // section "circle": 3D cylinder of radius r; "plane stress rectangle": 2D,
  // height h = 2 r, forces per unit depth (N/m), Saint Venant-Kirchhoff only.
  std::string section = "circle";
  double radius = 1.2e-3;          // m
  double length = 60e-3;           // m, clamp face to loaded face
  double youngs_modulus = 6.35e6;  // Pa
  double poisson_ratio = 0.3;
  std::string material = "neo-Hookean";  // or "Saint Venant-Kirchhoff"
  // Mesh at refinement 0; each --refine level doubles the axial cells.
  unsigned axial_cells = 10;
  // 3D: 0: 5-cell disk, 1: 20 cells, ...; 2D: 2^N cells through the height
  // (doubled per --refine level too).
  unsigned cross_section_refinements = 1;
  unsigned fe_degree = 2;  // Q1 locks in bending
  // Load stepping in alpha = F L^2 / (E I).
  std::vector<double> output_loads{0.25, 0.5, 1.0, 2.0, 5.0, 10.0};
  double max_load_increment = 1.0;
  unsigned max_cutbacks = 6;
  // Newton with backtracking line search.
  unsigned max_newton_iterations = 30;
  double residual_tolerance = 1e-9;  // relative to the external force norm
  bool write_vtu = true;
  // Diagnostics: the Newton history on stderr (fiberdem-fem --verbose; not a
  // .prm entry, results unchanged).
  bool verbose = false;

  bool plane_stress() const { return section == "plane stress rectangle"; }
  // Second moment of area (2D: per unit depth, h^3 / 12 with h = 2 r).
  double second_moment_of_area() const;

  // Empty when valid, else "<entry> = <value>: <rule>".
  std::string validate() const;
  ParameterList as_list() const;  // for the CSV preamble, SI units
};

struct CantileverPoint {
  double alpha;
  double y0_over_L;            // average end-face displacement along the load / L
  double shortening_over_L;    // -average end-face axial displacement / L
  unsigned newton_iterations;  // accumulated since the previous output load
};

struct CantileverResult : RunInfo {
  std::vector<CantileverPoint> points;
  unsigned load_steps = 0;
  unsigned newton_iterations = 0;
};

// Throws ParameterError naming the entry for unknown entries, unparsable or
// non-physical values.
CantileverParameters read_cantilever_parameters(const std::string& prm_file);
// The documented default file (what `fiberdem-fem cantilever --print-prm` shows).
std::string default_cantilever_prm();

// out_dir empty: no VTU output. Never throws on a failed solve: success=false.
CantileverResult run_cantilever(const CantileverParameters& params, unsigned refinement,
                                const std::string& out_dir);

// File stem of the CSV and VTU output: cantilever_refine<N> (3D) or
// cantilever_2d_refine<N> (plane stress).
std::string cantilever_stem(const CantileverParameters& params, unsigned refinement);

// <stem>.csv and the result part of summary.json.
CsvTable cantilever_table(const CantileverParameters& params, const CantileverResult& result);
std::string cantilever_summary_json(const CantileverParameters& params,
                                    const CantileverResult& result);

}  // namespace fiberdem::fem
