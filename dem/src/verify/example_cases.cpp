// Verification of a shipped example scene (`fiberdem verify head_on_example`):
// data/scenes/examples/head_on.toml, two rigid one-element fibers launched
// head on by their initial velocities (fibers[].velocity). The case runs the
// file as `fiberdem run` would build it and measures the restitution
// coefficient and the contact duration of the end-to-end impact. Reference:
// the one-degree-of-freedom ODE of the contact the geometry selects
// (hemisphere-hemisphere, Eq. 16) with the normal damping of Eq. 27 and the
// mass convention of docs/model.md, integrated here by RK4 at a step far
// below the impact's time scale. Not the closed form exp(-pi z/sqrt(1-z^2)):
// it holds only for a linear spring.
#include <cmath>
#include <stdexcept>

#include "engine/contact_engine.hpp"
#include "fiberdem/io/scene_io.hpp"
#include "fiberdem/simulation.hpp"
#include "fiberdem/verify.hpp"

namespace fiberdem::verify {
namespace {

using Eigen::Vector3d;

// The contact law of the impact and the masses of the 1-DOF model:
// mu_in x'' = -max(0, k x^1.5 + c beta sqrt(2 m_damp K(x)) x'), K = dF/dx.
struct HertzImpact {
  double k = 0.0;        // Eq. 16 prefactor sqrt(2r)/3 E* (N/m^1.5)
  double beta = 0.0;     // beta_c
  double m_inertia = 0;  // reduced mass of the two rigid bodies (kg)
  double m_damp = 0.0;   // Eq. 27 mass: m* of the two elements (docs/model.md)
  double v0 = 0.0;       // approach speed (m/s)
};

struct ImpactResult {
  double duration = 0.0, restitution = 0.0;
};

// Classical RK4 on (x, x') from first touch (x = 0, x' = v0) to separation
// (x back to 0, linear interpolation inside the last step).
ImpactResult solve_rk4(const HertzImpact& p) {
  const double c = std::sqrt(5.0 / 6.0);  // Eq. 27: F proportional to delta^1.5
  const auto acc = [&](double x, double v) {
    if (x <= 0.0) return 0.0;
    const double stiffness = 1.5 * p.k * std::sqrt(x);
    const double f =
        p.k * std::pow(x, 1.5) + c * p.beta * std::sqrt(2.0 * p.m_damp * stiffness) * v;
    return -std::max(0.0, f) / p.m_inertia;
  };
  // Undamped Hertz duration 3.2187 (m/k)^(2/5) v0^(-1/5); 2e5 steps per impact.
  const double t_hertz = 3.2187 * std::pow(p.m_inertia / p.k, 0.4) * std::pow(p.v0, -0.2);
  const double h = t_hertz / 2e5;
  double x = 0.0, v = p.v0, t = 0.0;
  for (long n = 0; n < 10000000; ++n) {
    const double a1 = acc(x, v);
    const double x2 = x + 0.5 * h * v, v2 = v + 0.5 * h * a1, a2 = acc(x2, v2);
    const double x3 = x + 0.5 * h * v2, v3 = v + 0.5 * h * a2, a3 = acc(x3, v3);
    const double x4 = x + h * v3, v4 = v + h * a3, a4 = acc(x4, v4);
    const double xn = x + h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4);
    const double vn = v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    if (n > 0 && xn <= 0.0) {
      const double s = x / (x - xn);
      return {t + s * h, -(v + s * (vn - v)) / p.v0};
    }
    x = xn;
    v = vn;
    t += h;
  }
  throw std::runtime_error("head_on_example: the reference impact did not end");
}

struct Body {
  Vector3d centre = Vector3d::Zero(), velocity = Vector3d::Zero();
  double mass = 0.0;
};
Body body(const Simulation& sim, std::size_t f) {
  const auto& r = sim.fibers()[f];
  const auto& nd = sim.nodes();
  Body b;
  for (std::uint32_t k = 0; k < r.nodes; ++k) {
    const auto i = r.first_node + k;
    b.mass += nd.mass[i];
    b.centre += nd.mass[i] * nd.x[i];
    b.velocity += nd.mass[i] * nd.v[i];
  }
  b.centre /= b.mass;
  b.velocity /= b.mass;
  return b;
}

// Engine restitution: one fiber is a step or two of rebound after the opening
// away from the value of the ODE (Verlet's O(dt) at the onset and the end);
// the impact is resolved by ~2000 steps, so 1e-3 holds it (as the in-code
// head_on_collision case).
constexpr double restitution_tolerance = 1e-3;
// Duration counted in whole steps (2000 per impact) plus the onset: 0.5 %.
constexpr double duration_tolerance = 5e-3;

std::vector<Row> head_on_example(const Context& ctx) {
  const std::string name = "head_on_example";
  const auto file = ctx.data_dir / "scenes" / "examples" / "head_on.toml";
  const Scene scene = load_scene(file);
  if (scene.fibers.size() != 2 || !scene.contact.fiber_fiber)
    throw std::runtime_error(file.string() + ": expected two fibers with fiber-fiber contacts");
  Simulation sim(scene);  // applies the initial velocities of the file
  sim.set_threads(ctx.threads);
  auto& ce = *sim.contacts();

  // The 1-DOF model from the scene's own parameters.
  const Body a0 = body(sim, 0), b0 = body(sim, 1);
  const Vector3d n = (b0.centre - a0.centre).normalized();  // line of impact
  HertzImpact p;
  p.v0 = (a0.velocity - b0.velocity).dot(n);
  const Material& ma = scene.materials[static_cast<std::size_t>(scene.fibers[0].material)];
  const Material& mb = scene.materials[static_cast<std::size_t>(scene.fibers[1].material)];
  const double e_star = 2.0 / ((1.0 - ma.poisson * ma.poisson) / ma.youngs +
                               (1.0 - mb.poisson * mb.poisson) / mb.youngs);  // E/(1-nu^2) if equal
  p.k = std::sqrt(2.0 * scene.fibers[0].radius) / 3.0 * e_star;               // Eq. 16
  p.beta = ma.contact_damping;
  p.m_inertia = a0.mass * b0.mass / (a0.mass + b0.mass);
  const double ea = a0.mass / (scene.fibers[0].nodes - 1),
               eb = b0.mass / (scene.fibers[1].nodes - 1);
  p.m_damp = ea * eb / (ea + eb);
  const ImpactResult ref = solve_rk4(p);

  // The engine: step until the contact has opened again.
  const auto steps = static_cast<std::int64_t>(std::llround(scene.duration / scene.dt));
  std::int64_t touching = 0, other_type = 0;
  bool started = false;
  for (std::int64_t s = 0; s < steps; ++s) {
    sim.step();
    const auto& st = ce.stats();
    if (st.fiber_fiber > 0) {
      ++touching;
      started = true;
      const int hh =
          st.by_type[static_cast<std::size_t>(contact::ContactType::hemisphere_hemisphere)];
      if (hh != st.fiber_fiber) ++other_type;
    } else if (started) {
      break;
    }
  }
  const Body a1 = body(sim, 0), b1 = body(sim, 1);
  const double v_out = (b1.velocity - a1.velocity).dot(n);  // separation speed
  const double e = started ? v_out / p.v0 : std::nan("");
  std::vector<Row> rows;
  rows.push_back(absolute_row(name, "restitution vs 1-DOF RK4 (Eq. 16 + Eq. 27)", e,
                              ref.restitution, restitution_tolerance));
  rows.push_back(relative_row(name, "contact duration (s) vs 1-DOF RK4",
                              static_cast<double>(touching) * sim.dt(), ref.duration,
                              duration_tolerance));
  rows.push_back(absolute_row(name, "contact steps not hemisphere-hemisphere",
                              static_cast<double>(other_type), 0.0, 0.0));
  // The initial velocities reached the engine (0.2 m/s approach in the file).
  rows.push_back(relative_row(name, "approach speed at t = 0 (m/s)", p.v0, 0.2, 1e-12));
  return rows;
}

}  // namespace

Case head_on_example_case() {
  return {"head_on_example",
          "data/scenes/examples/head_on.toml (initial velocities): restitution vs 1-DOF RK4 of Eq. "
          "16 + 27",
          head_on_example};
}

}  // namespace fiberdem::verify
