#include "verify/cantilever.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "fiberdem/elastica.hpp"
#include "fiberdem/verify.hpp"

namespace fiberdem::verify {

Scene cantilever_scene(const CantileverSetup& c) {
  Scene s;
  s.source = "cantilever (built-in)";
  Material m;
  m.name = "fiber";
  m.density = c.density;
  m.youngs = m.bond_youngs = c.youngs;
  m.poisson = c.poisson;
  s.materials.push_back(m);
  FiberSpec f;
  f.radius = c.radius;
  f.length = c.length;
  f.nodes = c.nodes;
  f.direction = Vec3::UnitX();
  s.fibers.push_back(f);
  s.fixed.push_back(FixedNode{0, 0, true, true});
  const double pi = std::numbers::pi;
  const double ei = c.youngs * pi * std::pow(c.radius, 4) / 4.0;
  const double span = c.length - 2.0 * c.radius;
  const double force = c.alpha * ei / (span * span);
  // Quasi-static solve: mass-proportional damping at twice the first bending
  // frequency of the continuum cantilever (critically damped first mode).
  const double mass_per_length = c.density * fiber_volume(c.length, c.radius) / c.length;
  const double omega1 = 3.516 * std::sqrt(ei / (mass_per_length * std::pow(span, 4)));
  s.global_damping = 2.0 * omega1;
  const double period = 2.0 * pi / omega1;
  s.loads.push_back(NodeLoad{0, -1, Vec3(0.0, -force, 0.0), Vec3::Zero(), 2.0 * period});
  s.stop.min_time = 2.0 * period;
  s.stop.max_force_below = 1e-7 * force;
  s.stop.check_interval = 200;
  s.duration = 40.0 * period;
  s.output.vtk = false;
  // dt: half the critical estimate of this discretization.
  Simulation probe(s);
  s.dt = 0.5 * probe.critical_time_step();
  return s;
}

CantileverResult solve_cantilever(const CantileverSetup& c) {
  const Scene s = cantilever_scene(c);
  Simulation sim(s);
  CantileverResult r;
  r.summary = sim.run();
  const auto& x0 = sim.nodes().x[sim.node_index(0, 0)];
  const auto& xt = sim.nodes().x[sim.node_index(0, -1)];
  r.span = c.length - 2.0 * c.radius;
  r.y0_over_L = -(xt.y() - x0.y()) / r.span;
  r.shortening_over_L = 1.0 - (xt.x() - x0.x()) / r.span;
  return r;
}

namespace {

// Acceptance of the issue: every y0/L within 1 % of the elastica.
constexpr double kCantileverTolerance = 0.01;

std::vector<Row> run_cantilever(const Context& ctx) {
  std::vector<Row> rows;
  std::ostringstream csv;
  csv << "# fiberdem verify cantilever: DEM tip deflection vs the project's elastica\n"
      << "nodes,alpha,y0_over_L,elastica_y0_over_L,shortening_over_L,elastica_shortening_over_L,steps\n"
      << std::setprecision(10);
  for (int nodes : {7, 11, 21}) {
    for (double alpha : {0.25, 0.5, 1.0, 2.0, 5.0, 10.0}) {
      CantileverSetup c;
      c.nodes = nodes;
      c.alpha = alpha;
      const auto res = solve_cantilever(c);
      const auto ref = elastica_tip_load(alpha);
      std::ostringstream metric;
      metric << "y0/L N_n=" << nodes << " alpha=" << alpha;
      rows.push_back(relative_row("cantilever", metric.str(), res.y0_over_L, ref.y0_over_L,
                                  kCantileverTolerance));
      csv << nodes << "," << alpha << "," << res.y0_over_L << "," << ref.y0_over_L << ","
          << res.shortening_over_L << "," << ref.shortening_over_L << "," << res.summary.steps
          << "\n";
    }
  }
  if (!ctx.out_dir.empty()) {
    std::filesystem::create_directories(ctx.out_dir);
    std::ofstream(ctx.out_dir / "cantilever.csv") << csv.str();
  }
  return rows;
}

}  // namespace

std::vector<Case> model_cases() {
  return {Case{"cantilever",
               "large-deflection cantilever (paper Fig. 2) vs elastica, N_n = 7, 11, 21",
               run_cantilever}};
}

}  // namespace fiberdem::verify
