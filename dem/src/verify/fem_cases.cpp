// DEM vs the deal.II FEM reference curves shipped in data/reference/fem/
// (made by `fiberdem fem`; see fem_reference/README.md). The DEM runs here;
// the FEM numbers are read, never recomputed.
#include <cmath>
#include <fstream>
#include <sstream>

#include "fiberdem/elastica.hpp"
#include "fiberdem/verify.hpp"
#include "verify/cantilever.hpp"

namespace fiberdem::verify {

namespace {

// Issue "FEM reference": the finest FEM mesh within 1.5 % of the elastica.
constexpr double kFemElasticaTolerance = 0.015;
// DEM (N_n = 11, 21) against the finest FEM: both sit within ~0.5 % of the
// elastica, so 1.5 % leaves room for either discretization error.
constexpr double kDemFemTolerance = 0.015;
// FEM crossed cylinders vs Hertz (issue acceptance: 5 % at delta/r <= 0.01).
// Hertz's delta is the approach of distant half-space points, the FEM's that
// of the axial planes of finite cylinders; the two differ by C F (below), so
// that F_FEM / F_Hertz = 1 + 0.87 sqrt(delta/r) with the axes' delta. With
// that delta the 5 % holds to delta/r = 0.0025 (the term is 4.4 % there);
// up to 0.01 the acceptance is checked with Hertz's own delta (rows "Hertz +
// finite-body C", 2 %), which is what Hertz's law states.
constexpr double kFemHertzTolerance = 0.05;
constexpr double kFemRawHertzMaxOverlap = 0.0025;  // delta/r, axes' approach
// The same against Hertz + the finite-body compliance C: refine 2 is within
// 0.3 % of it for delta/r <= 0.01, refinements within 0.6 % of each other.
constexpr double kFemFiniteBodyTolerance = 0.02;

// Rows of a reference CSV (comment lines start with '#'), by column name.
std::vector<std::vector<double>> read_csv(const std::filesystem::path& file,
                                          const std::vector<std::string>& want) {
  std::ifstream in(file);
  std::string line;
  std::vector<int> idx;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (idx.empty()) {
      for (const auto& w : want) {
        int k = -1;
        for (std::size_t i = 0; i < cells.size(); ++i)
          if (cells[i] == w) k = static_cast<int>(i);
        if (k < 0) throw std::runtime_error(file.string() + ": no column " + w);
        idx.push_back(k);
      }
      continue;
    }
    std::vector<double> r;
    for (int k : idx) r.push_back(std::stod(cells[static_cast<std::size_t>(k)]));
    rows.push_back(r);
  }
  return rows;
}

std::filesystem::path finest(const std::filesystem::path& dir, const std::string& stem) {
  std::filesystem::path best;
  for (int k = 0; k < 10; ++k) {
    const auto p = dir / (stem + "_refine" + std::to_string(k) + ".csv");
    if (std::filesystem::exists(p)) best = p;
  }
  return best;
}

std::vector<Row> run_fem_cantilever(const Context& ctx) {
  std::vector<Row> rows;
  const auto file = finest(ctx.data_dir / "reference" / "fem", "cantilever");
  if (file.empty()) {
    rows.push_back(absolute_row("fem_cantilever", "reference CSV present", 0.0, 1.0, 0.0));
    return rows;
  }
  for (const auto& r : read_csv(file, {"alpha", "y0_over_L"})) {
    const double alpha = r[0], fem = r[1];
    std::ostringstream m;
    m << "FEM y0/L vs elastica alpha=" << alpha;
    rows.push_back(relative_row("fem_cantilever", m.str(), fem, elastica_tip_load(alpha).y0_over_L,
                                kFemElasticaTolerance));
    for (int nodes : {11, 21}) {
      CantileverSetup c;
      c.nodes = nodes;
      c.alpha = alpha;
      std::ostringstream md;
      md << "DEM N_n=" << nodes << " y0/L vs FEM alpha=" << alpha;
      rows.push_back(relative_row("fem_cantilever", md.str(), solve_cantilever(c).y0_over_L, fem,
                                  kDemFemTolerance));
    }
  }
  return rows;
}

std::vector<Row> run_fem_crossed(const Context& ctx) {
  std::vector<Row> rows;
  const auto file = ctx.data_dir / "reference" / "fem" / "crossed_cylinders_90deg.csv";
  if (!std::filesystem::exists(file)) {
    rows.push_back(absolute_row("fem_crossed_cylinders", "reference CSV present", 0.0, 1.0, 0.0));
    return rows;
  }
  // Hertz for two equal crossed cylinders, written out independently of the
  // FEM program and of normal_laws.hpp: F = (2/3) E/(1-nu^2) sqrt(r) delta^1.5.
  const double e = 6.35e6, nu = 0.3, r = 0.01;
  for (const auto& row : read_csv(file, {"overlap_m", "force_N"})) {
    if (row[0] > kFemRawHertzMaxOverlap * r * (1 + 1e-9)) continue;
    const double hertz = 2.0 / 3.0 * e / (1.0 - nu * nu) * std::sqrt(r) * std::pow(row[0], 1.5);
    std::ostringstream m;
    m << "FEM F_n vs Hertz delta/r=" << row[0] / r;
    rows.push_back(relative_row("fem_crossed_cylinders", m.str(), row[1], hertz, kFemHertzTolerance));
  }
  // The FEM delta is the approach of the axial planes (depth r) of finite
  // cylinders, Hertz's that of distant half-space points: delta = delta_H(F) +
  // C F, C read from the CSV (the FEM's prescribed-Hertz-pressure solve, no
  // contact; fem_reference/crossed_cylinders.md). Hertz written out again here.
  for (const auto& row : read_csv(file, {"overlap_m", "force_N", "bulk_compliance_m_per_N"})) {
    if (row[0] > 0.01 * r * (1 + 1e-9)) continue;
    const double k = 2.0 / 3.0 * e / (1.0 - nu * nu) * std::sqrt(r);
    double lo = 0.0, hi = 4.0 * k * std::pow(row[0], 1.5);
    for (int i = 0; i < 200; ++i) {
      const double f = 0.5 * (lo + hi);
      (std::pow(f / k, 2.0 / 3.0) + row[2] * f < row[0] ? lo : hi) = f;
    }
    std::ostringstream m;
    m << "FEM F_n vs Hertz + finite-body C delta/r=" << row[0] / r;
    rows.push_back(relative_row("fem_crossed_cylinders", m.str(), row[1], 0.5 * (lo + hi),
                                kFemFiniteBodyTolerance));
  }
  return rows;
}

}  // namespace

std::vector<Case> fem_cases() {
  return {Case{"fem_cantilever", "DEM cantilever vs the shipped deal.II curve (and FEM vs elastica)",
               run_fem_cantilever},
          Case{"fem_crossed_cylinders", "shipped deal.II crossed-cylinder curve vs Hertz at small overlap",
               run_fem_crossed}};
}

}  // namespace fiberdem::verify
