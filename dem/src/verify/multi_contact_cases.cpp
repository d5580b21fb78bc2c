// `fiberdem verify fem_multi_contact` (issue 17): the DEM's three-rod test
// against the deal.II multi-contact beam (data/reference/fem/
// multi_contact_beam_lambda<L>.csv, made by `fiberdem fem multi-contact-beam`;
// fem_reference/multi_contact_beam.md). The FEM numbers are read, never
// recomputed.
//
// Scene: the paper's fiber (L = 60 mm, r = 1.2 mm, E = 6.35 MPa) of N_n nodes
// along x on two fixed rigid rods (2-node fibers along z, 1000x stiffer, r_rod
// = 1.2 mm) at x = +-lambda/2 below it, an indenter rod above it at x = 0
// lowered at a slow constant speed through the travel w, then held until the
// fiber is at rest. Frictionless, gravity off, mass-proportional damping. The
// fiber is shifted by l_b / 2 along x so that the indenter acts mid-element;
// a second set of runs puts a node under the indenter (reported only).
//
// Compared: the indenter force against the FEM's at the same deflection of
// the axis (the DEM's node line) at mid-span relative to the supports. The
// travel itself differs between the models by the contact indentations (3D
// crossed-cylinder law in the DEM, 2D line contact in the FEM).
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "fiberdem/simulation.hpp"
#include "fiberdem/verify.hpp"

namespace fiberdem::verify {

namespace {

using Eigen::Vector3d;

// Converged DEM against the FEM. The DEM's own continuum limit is a
// Timoshenko beam with shear area pi r^2 (K_t = G A / l_b, Eq. 4), the FEM a
// plane-stress rectangle with the circle's E I and k A = 0.625 pi r^2: beam
// theory puts the DEM limit 1.3 % (lambda = 12 mm) and 4.0 % (6 mm) above the
// FEM's axis stiffness. Measured (2026-12-18): Richardson limits 1.038 and
// 1.087, N_n = 81 at 12 mm 1.054; the locked N_n = 11 is 1.87 / 2.0. 10 %
// separates converged from locked; at 6 mm its margin is small (1.3 %).
constexpr double kConvergedTolerance = 0.10;
// Coarser meshes and the on-node placement are reported against the FEM with no tolerance yet
// (issue 17 item 3 sets 5 % at N_n = 11 as the target of a new formulation).
constexpr double kReportOnly = 1e9;
// Curved elements: F/F_FEM at every N_n and placement (measured 2026-12-22:
// 1.032-1.037 at 12 mm, 1.054-1.068 at 6 mm), and N_n = 11 against N_n = 81
// (within 0.3 % at 12 mm, 1.3 % at 6 mm).
constexpr double kCurvedTolerance12 = 0.05;
constexpr double kCurvedTolerance6 = 0.08;
constexpr double kResolutionTolerance = 0.02;
// Indenter travel w / lambda: the DEM's axis deflection then falls inside the
// FEM curve's range (axis deflection 0.0006-0.0139 lambda at lambda = 6, 12 mm).
constexpr double kTravelOverSpan = 0.015;
constexpr std::array<int, 4> kNodes{11, 21, 41, 81};
// The FEM's section (plane stress, height 2 r, width 3 pi r / 8 for the
// circle's E I) as a Timoshenko beam: Cowper's rectangle coefficient
// 10 (1 + nu) / (12 + 11 nu) on its area 3 pi r^2 / 4, i.e. kappa_s = 0.637
// of pi r^2 at nu = 0.3 (5/6 in place of Cowper's gives 0.625). The case
// fem_multi_contact_matched gives the DEM fiber this shear area
// (Material::shear_coefficient), so both sides model one continuum and the
// difference left is the DEM's discretization and contact laws.
constexpr double kFemShearCoefficient = 0.75 * 10.0 * (1.0 + 0.3) / (12.0 + 11.0 * 0.3);
// Issue 17 item 3's target, within 5 % of the continuum at N_n = 11 either
// placement, checked at 12 mm; at 6 mm (span / depth 2.5, where the 2D
// elasticity solution is no beam) the curved case's 8 %. Measured
// 2026-12-22: 0.992-1.025 (12 mm), 0.930-1.054 (6 mm). The elements'
// interior is Euler-Bernoulli (arc, Hermite load mapping), so the softer
// shear area (Phi = 12 E I / (kappa_s G A l^2) = 0.53 at N_n 11, 9.3 at 41
// and 6 mm) makes the result depend on the mesh: N_n 11 against 41 differs
// by 2.6 % (12 mm) and 8.3 % (6 mm), against 0.3 / 1.3 % with kappa_s = 1
// (reported at 10 %; docs/resolution.md).
constexpr double kMatchedTolerance12 = 0.05;
constexpr double kMatchedTolerance6 = 0.08;
constexpr double kMatchedResolution = 0.10;
constexpr double kRadius = 1.2e-3, kPoisson = 0.3;  // the fiber of run_three_rod

struct ThreeRodResult {
  double force = 0.0;            // N, on the indenter
  double slide = 0.0;            // m, axial rigid drift of the fiber (frictionless: free)
  double axis_deflection = 0.0;  // m, centreline at x = 0 below its mean at +-lambda/2
  double element_length = 0.0;   // m, l_b
  std::int64_t steps = 0;
  bool ok = false;
  std::string message;
};

FiberSpec rod(double x, double y, double radius) {
  FiberSpec f;
  f.material = 1;
  f.radius = radius;
  f.length = 0.02;
  f.nodes = 2;
  f.direction = Vector3d::UnitZ();
  f.start = Vector3d(x, y, -0.01);
  return f;
}

// y of the centreline of fiber 0 (nodes [first, first + n)) at x: the
// polyline of nodes (linear in the element), plus for curved elements the
// arc's offset from the chord (docs/model.md "Curved elements": -(l/2) s (1-s)
// (dtheta x t), dtheta = -M / K_bend of the element's bond).
double centreline_y(const Simulation& sim, std::uint32_t first, int n, double x, bool curved,
                    const std::vector<std::pair<double, double>>& loads = {}) {
  const NodeArrays& nd = sim.nodes();
  for (int k = 0; k + 1 < n; ++k) {
    const Vector3d& a = nd.x[first + static_cast<std::uint32_t>(k)];
    const Vector3d& b = nd.x[first + static_cast<std::uint32_t>(k) + 1];
    if ((a.x() - x) * (b.x() - x) <= 0 && a.x() != b.x()) {
      const double s = (x - a.x()) / (b.x() - a.x());
      double y = a.y() + (b.y() - a.y()) * s;
      if (curved) {
        const auto bond = static_cast<std::size_t>(k);  // fiber 0's bonds come first
        const Vector3d d = b - a;
        const Vector3d bend =
            (-1.0 / sim.params_of_bond(bond).kbend) * sim.bond_states()[bond].bend_moment;
        y += (-0.5 * d.norm() * s * (1 - s)) * bend.cross(d.normalized()).y();
        // The element's own bending between its nodes under the contacts on
        // it (contact.local_compliance): at a contact point, its compliance
        // times its force (+y: the fiber is pushed up by the supports, down
        // by the indenter).
        for (const auto& [xc, fy] : loads) {
          if ((a.x() - xc) * (b.x() - xc) > 0 || std::abs(xc - x) > 1e-12) continue;
          const double q = s * (1 - s), l = d.norm();
          const double ei = sim.params_of_bond(bond).kbend * sim.params_of_bond(bond).rest_length;
          // G_b A (Eq. 4 times l_b, before any shear correction)
          const double ga = ei / (0.25 * kRadius * kRadius) / (2 * (1 + kPoisson));
          y += fy * (l * l * l * q * q * q / (3 * ei) + l * q / ga);
        }
      }
      return y;
    }
  }
  return std::nan("");
}

ThreeRodResult run_three_rod(int nodes, double span, double travel, bool on_node, bool curved,
                             double shear_coefficient) {
  const double r = 1.2e-3, rod_r = 1.2e-3, length = 0.06, e = 6.35e6;
  Scene s;
  s.source = "three-rod bending (built-in)";
  Material fiber;
  fiber.name = "fiber";
  fiber.youngs = fiber.bond_youngs = e;
  Material rigid = fiber;
  fiber.shear_coefficient = shear_coefficient;
  rigid.name = "rod";
  rigid.youngs = rigid.bond_youngs = 1000 * e;
  s.materials = {fiber, rigid};
  FiberSpec f;
  f.radius = r;
  f.length = length;
  f.nodes = nodes;
  const double lb = (length - 2 * r) / (nodes - 1);
  // N_n odd: a node at x = 0; shifted by l_b / 2 the indenter acts mid-element.
  f.start = Vector3d(-0.5 * length + (on_node ? 0.0 : 0.5 * lb), 0, 0);
  s.fibers = {f, rod(-0.5 * span, -(r + rod_r), rod_r), rod(0.5 * span, -(r + rod_r), rod_r),
              rod(0, r + rod_r, rod_r)};
  for (int k = 1; k <= 3; ++k)
    for (int n = 0; n < 2; ++n) s.fixed.push_back(FixedNode{k, n, true, true});
  s.contact.fiber_fiber = true;
  s.contact.mu_ff = 0.0;
  s.contact.mu_fw = 0.0;
  s.contact.curved_elements = curved;
  s.output.vtk = false;
  // Slowest mode: the free overhang as a cantilever, 3.516 sqrt(EI / (rho A)) / L_o^2;
  // critical damping of it, ramp over 4 of its time constants.
  const double area = std::numbers::pi * r * r, ei = e * area * r * r / 4;
  const double overhang = 0.5 * (length - span);
  const double omega = 3.516 * std::sqrt(ei / (fiber.density * area)) / (overhang * overhang);
  s.global_damping = 2 * omega;
  Scene probe_scene = s;  // dt of the bent fiber alone (the rods are fixed)
  probe_scene.fibers.resize(1);
  probe_scene.fixed.clear();
  probe_scene.contact.fiber_fiber = false;
  s.dt = 0.4 * Simulation(probe_scene).critical_time_step();
  const double ramp = 4 / omega, speed = travel / ramp;
  s.duration = 1e9;
  Simulation sim(s);
  const std::uint32_t first = sim.node_index(0, 0), ind0 = sim.node_index(3, 0);
  auto& nd = sim.nodes();
  nd.v[ind0] = nd.v[ind0 + 1] = Vector3d(0, -speed, 0);
  ThreeRodResult res;
  res.element_length = lb;
  const auto ramp_steps = static_cast<std::int64_t>(std::ceil(ramp / s.dt));
  auto indenter_force = [&] { return nd.f[ind0].y() + nd.f[ind0 + 1].y(); };  // fiber pushes up
  double previous = -1;
  const std::int64_t max_steps = ramp_steps + static_cast<std::int64_t>(200 / omega / s.dt);
  const std::int64_t window = std::max<std::int64_t>(1000, ramp_steps / 20);
  for (std::int64_t k = 0; k < max_steps; ++k) {
    if (k == ramp_steps) {  // travel reached: hold (the last step's overshoot is removed)
      nd.v[ind0] = nd.v[ind0 + 1] = Vector3d::Zero();
      const double dy = (r + rod_r - travel) - nd.x[ind0].y();
      nd.x[ind0].y() += dy, nd.x[ind0 + 1].y() += dy;
    }
    sim.step();
    if (const auto d = sim.health_diagnostic(); !d.empty()) {
      res.message = d;
      return res;
    }
    if (k > ramp_steps && (k - ramp_steps) % window == 0) {
      const double fnow = indenter_force();
      if (std::abs(fnow - previous) < 1e-5 * fnow && sim.max_unbalanced_force() < 1e-4 * fnow) {
        res.ok = true;
        break;
      }
      previous = fnow;
    }
  }
  res.steps = sim.step_count();
  res.slide = nd.x[first].x() - (f.start.x() + r);
  res.force = indenter_force();
  // Contacts on the fiber (x, force along y): the indenter and the supports.
  std::vector<std::pair<double, double>> loads;
  if (curved && s.contact.local_compliance)
    loads = {{0.0, -res.force}, {-0.5 * span, 0.5 * res.force}, {0.5 * span, 0.5 * res.force}};
  const double mid = centreline_y(sim, first, nodes, 0.0, curved, loads);
  const double sup = 0.5 * (centreline_y(sim, first, nodes, -0.5 * span, curved, loads) +
                            centreline_y(sim, first, nodes, 0.5 * span, curved, loads));
  res.axis_deflection = sup - mid;
  if (!res.ok) res.message = "not at rest after " + std::to_string(res.steps) + " steps";
  if (!(res.force > 0) || !std::isfinite(res.axis_deflection)) {
    res.ok = false;
    res.message = "no indenter force or no centreline at the contacts";
  }
  return res;
}

// FEM (axis deflection, force) rows of the shipped CSV; empty when missing.
std::vector<std::pair<double, double>> read_fem_curve(const std::filesystem::path& file) {
  std::vector<std::pair<double, double>> rows;
  std::ifstream in(file);
  std::string line;
  int i_axis = -1, i_force = -1;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (i_axis < 0) {
      for (std::size_t k = 0; k < cells.size(); ++k) {
        if (cells[k] == "axis_deflection_m") i_axis = static_cast<int>(k);
        if (cells[k] == "force_N") i_force = static_cast<int>(k);
      }
      if (i_axis < 0 || i_force < 0) return {};
      continue;
    }
    rows.emplace_back(std::stod(cells[static_cast<std::size_t>(i_axis)]),
                      std::stod(cells[static_cast<std::size_t>(i_force)]));
  }
  return rows;
}

// FEM force at axis deflection w: linear in the stiffness F / w between the
// shipped points (F / w varies by < 2 % over them), held beyond the ends.
double fem_force_at(const std::vector<std::pair<double, double>>& curve, double w) {
  auto k = [&](std::size_t i) { return curve[i].second / curve[i].first; };
  if (w <= curve.front().first) return k(0) * w;
  for (std::size_t i = 1; i < curve.size(); ++i)
    if (w <= curve[i].first) {
      const double t = (w - curve[i - 1].first) / (curve[i].first - curve[i - 1].first);
      return ((1 - t) * k(i - 1) + t * k(i)) * w;
    }
  return k(curve.size() - 1) * w;
}

// The variants: the paper's elements, curved elements, curved elements with
// the FEM's shear area (N_n up to 41: the finest is the resolution check).
enum class Variant { straight, curved, matched };

std::vector<Row> run_three_rod_rows(const Context& ctx, Variant variant) {
  const bool curved = variant != Variant::straight, matched = variant == Variant::matched;
  const std::string name = matched  ? "fem_multi_contact_matched"
                           : curved ? "fem_multi_contact_curved"
                                    : "fem_multi_contact";
  const double kappa = matched ? kFemShearCoefficient : 1.0;
  const std::size_t meshes = matched ? kNodes.size() - 1 : kNodes.size();
  std::vector<Row> rows;
  std::ostringstream csv;
  csv << "# fiberdem verify fem_multi_contact: DEM three-rod bending vs the deal.II "
         "multi-contact beam at the same axis deflection (docs/resolution.md)\n"
      << "span_m,nodes,element_length_m,lb_over_span,travel_m,force_N,axis_deflection_m,"
         "fem_force_N,ratio,slide_m,steps,indenter_on_node\n"
      << std::setprecision(10);
  for (const double span_mm : {6.0, 12.0}) {
    std::ostringstream stem;
    stem << "multi_contact_beam_lambda" << span_mm << ".csv";
    const auto file = ctx.data_dir / "reference" / "fem" / stem.str();
    const auto curve = read_fem_curve(file);
    if (curve.size() < 2) {
      rows.push_back(absolute_row(name, "FEM CSV present: " + stem.str(), 0.0, 1.0, 0.0));
      continue;
    }
    const double span = span_mm * 1e-3, travel = kTravelOverSpan * span;
    std::vector<double> ratio;  // mid-element placement
    std::vector<double> mid_ratio, node_ratio;  // curved: by N_n, both placements
    for (const bool on_node : {false, true})
      for (std::size_t mesh = 0; mesh < meshes; ++mesh) {
        const int nodes = kNodes[mesh];
        const auto r = run_three_rod(nodes, span, travel, on_node, curved, kappa);
        std::ostringstream m;
        m << "lambda=" << span_mm << "mm N_n=" << nodes << (on_node ? " on node" : "")
          << " F/F_FEM l_b/lambda=" << std::setprecision(3) << r.element_length / span;
        if (!r.ok) {
          rows.push_back(absolute_row(name, m.str() + " run: " + r.message, 0.0, 1.0, 0.0));
          if (!on_node) ratio.push_back(std::nan(""));
          continue;
        }
        const double fem = fem_force_at(curve, r.axis_deflection);
        if (!on_node) ratio.push_back(r.force / fem);
        // The finest mid-element mesh at the longer span is the converged
        // check; the rest are reported (N_n = 11: the locking error; on a
        // node: plus the kink double count of docs/contact.md).
        const bool checked = !on_node && mesh + 1 == meshes && span_mm == 12.0;
        // Curved elements (issue 17 item 3): every mesh and placement is
        // checked, against the FEM at the model's own offset (its limit is
        // 1.03 at 12 mm, 1.06 at 6 mm: shear area pi r^2 against the FEM
        // rectangle's 0.625 pi r^2) and against the finest mesh.
        const double tol =
            matched  ? (span_mm == 12.0 ? kMatchedTolerance12 : kMatchedTolerance6)
            : curved ? (span_mm == 12.0 ? kCurvedTolerance12 : kCurvedTolerance6)
                     : (checked ? kConvergedTolerance : kReportOnly);
        rows.push_back(relative_row(name, m.str(), r.force / fem, 1.0, tol));
        if (curved) (on_node ? node_ratio : mid_ratio).push_back(r.force / fem);
        csv << span << "," << nodes << "," << r.element_length << "," << r.element_length / span
            << "," << travel << "," << r.force << "," << r.axis_deflection << "," << fem << ","
            << r.force / fem << "," << r.slide << "," << r.steps << "," << on_node << "\n";
      }
    // Richardson limit of the two finest (l_b halved, second order: the
    // observed order of N_n = 21, 41, 81 is 1.9).
    const std::size_t n = ratio.size();
    const double limit = ratio[n - 1] + (ratio[n - 1] - ratio[n - 2]) / 3;
    std::ostringstream m;
    m << "lambda=" << span_mm << "mm DEM limit (Richardson N_n=" << kNodes[meshes - 2] << ","
      << kNodes[meshes - 1] << ")/F_FEM";
    rows.push_back(relative_row(name, m.str(), limit, 1.0, kConvergedTolerance));
    if (curved && mid_ratio.size() == meshes && node_ratio.size() == meshes) {
      // Resolution independence: N_n = 11 (either placement) against the
      // finest mid-element mesh.
      for (const bool on_node : {false, true}) {
        std::ostringstream q;
        q << "lambda=" << span_mm << "mm N_n=11" << (on_node ? " on node" : "") << " / N_n="
          << kNodes[meshes - 1] << " mid-element";
        rows.push_back(relative_row(name, q.str(), (on_node ? node_ratio : mid_ratio).front(),
                                    mid_ratio.back(),
                                    matched ? kMatchedResolution : kResolutionTolerance));
      }
    }
  }
  if (!ctx.out_dir.empty()) {
    std::filesystem::create_directories(ctx.out_dir);
    std::ofstream(ctx.out_dir / (name + ".csv")) << csv.str();
  }
  return rows;
}

std::vector<Row> run_fem_multi_contact(const Context& ctx) {
  return run_three_rod_rows(ctx, Variant::straight);
}
std::vector<Row> run_fem_multi_contact_curved(const Context& ctx) {
  return run_three_rod_rows(ctx, Variant::curved);
}
std::vector<Row> run_fem_multi_contact_matched(const Context& ctx) {
  return run_three_rod_rows(ctx, Variant::matched);
}

}  // namespace

std::vector<Case> multi_contact_cases() {
  return {Case{"fem_multi_contact",
               "DEM three-rod bending (lambda 6, 12 mm; N_n 11, 21, 41) vs the deal.II "
               "multi-contact beam",
               run_fem_multi_contact},
          Case{"fem_multi_contact_curved",
               "the same with curved elements (contact.element_shape = \"curved\", issue 17)",
               run_fem_multi_contact_curved},
          Case{"fem_multi_contact_matched",
               "curved elements with the FEM section's shear area (materials.shear_coefficient "
               "0.637): one continuum on both sides (issue 17 item 3)",
               run_fem_multi_contact_matched}};
}

}  // namespace fiberdem::verify
