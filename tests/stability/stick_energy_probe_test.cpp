// Probe (not a test: DISABLED_, prints): where does energy enter the open
// stick cases (issue 16 item 2: mu 1.4 at 0.9 atan(mu), beta_b 0, beta_c 0)?
// E = KE + bond + contact elastic (normal + Mindlin springs) - f(t) F . x,
// minus the work the ramp does (integral of -f'(t) F . x dt), step by step;
// prints the first steps at which E rises above its running minimum by more
// than 1e-9 J (1e-3 of the fiber's m g r, 1.2e-6 J) after the ramp, with the change of each term
// and the wall springs (slot, |F_t|, K_ref, anchor, energy); every 0.05 s the energy change booked
// to steps with and without a wall contact. Environment: PROBE_RAMP (s), PROBE_DT (x dt_c),
// PROBE_RISE (J). Findings: docs/stability.md.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>

#include "engine/elements.hpp"
#include "stick_scenes.hpp"

namespace fiberdem::stab {
namespace {

TEST(StickEnergyProbe, DISABLED_FirstEnergyRise) {
  const double mu = 1.4, frac = 0.9;
  const double ramp = std::getenv("PROBE_RAMP") ? std::atof(std::getenv("PROBE_RAMP")) : 0.1;
  const double dt_ratio = std::getenv("PROBE_DT") ? std::atof(std::getenv("PROBE_DT")) : 0.5;
  const Scene s = slope_scene(mu, frac, 0.0, dt_ratio, ramp);
  Simulation sim(s);
  const auto load_dot_x = [&] {
    double e = 0.0;
    for (const auto& l : sim.scene().loads)
      e += l.force.dot(sim.nodes().x[sim.node_index(l.fiber, l.node)]);
    return e;
  };
  struct Terms {
    double ke, bond, contact, spring, load;
  };
  const auto terms = [&] {
    const Energies e = sim.energies();
    double spring = 0.0;
    for (const auto& h : engine(sim).wall_histories()) spring += spring_energy(h);
    const double f = std::min(1.0, sim.time() / ramp);
    return Terms{e.kinetic(), e.bond_elastic, e.contact_elastic - spring, spring,
                 -f * load_dot_x()};
  };
  double ramp_work = 0.0, e_min = 1e300, e_prev = 0.0, de_contact = 0.0, de_free = 0.0;
  Terms prev = terms();
  int printed = 0;
  const auto steps = static_cast<std::int64_t>(std::llround(3.0 / s.dt));
  for (std::int64_t k = 0; k < steps; ++k) {
    const double f0 = std::min(1.0, sim.time() / ramp), fx0 = load_dot_x();
    sim.step();
    const double f1 = std::min(1.0, sim.time() / ramp), fx1 = load_dot_x();
    ramp_work += -(f1 - f0) * 0.5 * (fx0 + fx1);  // d(-f F.x) at fixed x
    const Terms t = terms();
    const double e = t.ke + t.bond + t.contact + t.spring + t.load - ramp_work;
    e_min = std::min(e_min, e);
    // The step's energy change, booked to steps with / without a wall contact.
    if (k > 0) (engine(sim).stats().fiber_wall > 0 ? de_contact : de_free) += e - e_prev;
    e_prev = e;
    const double threshold =
        std::getenv("PROBE_RISE") ? std::atof(std::getenv("PROBE_RISE")) : 1e-9;
    if (printed < 12 && sim.time() > ramp &&
        e - e_min > threshold) {  // closed after the ramp; 1e-3 of m g r
      std::printf(
          "step %lld t %.6f contacts %d E-Emin %.3e: dKE %.3e dbond %.3e dnormal %.3e dspring %.3e "
          "dload %.3e\n",
          static_cast<long long>(sim.step_count()), sim.time(), engine(sim).stats().fiber_wall,
          e - e_min, t.ke - prev.ke, t.bond - prev.bond, t.contact - prev.contact,
          t.spring - prev.spring, t.load - prev.load);
      const auto& hs = engine(sim).wall_histories();
      for (std::size_t q = 0; q < hs.size(); ++q)
        if (hs[q].stiffness > 0.0)
          std::printf("   slot %zu |F_t| %.4e K_ref %.4e anchor %.4f spring %.3e\n", q,
                      hs[q].tangential_force.norm(), hs[q].stiffness, hs[q].anchor_s,
                      spring_energy(hs[q]));
      ++printed;
      e_min = e;  // report the next rise relative to here
    }
    prev = t;
    if (sim.time() < 0.03 && k % static_cast<std::int64_t>(std::llround(0.001 / s.dt)) == 0) {
      const Eigen::Vector3d c = center_of_mass(sim);
      double zmin = 1.0, zmax = -1.0;
      for (std::size_t i = 0; i < sim.nodes().size(); ++i) {
        zmin = std::min(zmin, sim.nodes().x[i].z());
        zmax = std::max(zmax, sim.nodes().x[i].z());
      }
      std::printf("early t %.4f com x %.4e vx %.3e node z - r %.3e .. %.3e wall contacts %d\n",
                  sim.time(), c.x(), sim.nodes().v[2].x(), zmin - kR, zmax - kR,
                  engine(sim).stats().fiber_wall);
    }
    if (k % static_cast<std::int64_t>(std::llround(0.05 / s.dt)) == 0) {
      const Eigen::Vector3d c = center_of_mass(sim);
      std::printf(
          "t %.3f E %.6e KE %.3e bond %.3e normal %.3e spring %.3e com x %.4e z %.4e"
          " dE in contact %.3e free %.3e\n",
          sim.time(), e, t.ke, t.bond, t.contact, t.spring, c.x(), c.z(), de_contact, de_free);
      de_contact = de_free = 0.0;
    }
  }
}

}  // namespace
}  // namespace fiberdem::stab

namespace fiberdem::stab {
namespace {

double env_or(const char* key, double fallback) {
  const char* v = std::getenv(key);
  return v ? std::atof(v) : fallback;
}

// Probe (DISABLED_, prints): the four wall contacts of the stick scene
// (stick_scenes.hpp) during the ramp, against the static solution
// (docs/stability.md, issue 16, "The start"): per contact F_n (and its
// share of the mean), |F_t|, |F_t| / (mu F_n), K_ref, the overlap and node
// overlaps, the normal and friction points; the centre of mass; at the end a
// summary (first slip, travel after the ramp, fewest contacts, largest
// ratio). Environment: PROBE_MU (1.4), PROBE_FRAC (0.9), PROBE_BETA_C (0),
// PROBE_NODES (5), PROBE_RAMP (0.1 s), PROBE_RAMP_T (0: the same),
// PROBE_DT (0.5 x dt_c), PROBE_TEND (0.2 s), PROBE_EVERY (0.002 s; 0: the
// summary only), PROBE_SCALING (1: contact.tangential_unload_scaling),
// PROBE_SWITCH and PROBE_BETA_C2 (below).
TEST(StickStartProbe, DISABLED_ContactForcesDuringTheRamp) {
  const double mu = env_or("PROBE_MU", 1.4), frac = env_or("PROBE_FRAC", 0.9);
  const double beta_c = env_or("PROBE_BETA_C", 0.0), ramp = env_or("PROBE_RAMP", 0.1);
  const double dt_ratio = env_or("PROBE_DT", 0.5), t_end = env_or("PROBE_TEND", 0.2);
  const double every = env_or("PROBE_EVERY", 0.002);
  const int nodes = static_cast<int>(env_or("PROBE_NODES", 5));
  Scene s = incline_scene(mu, beta_c, nodes).dt_fraction(dt_ratio).build();
  const double tilt = frac * std::atan(mu);
  // PROBE_RAMP_T > 0: the tangential (x) part ramped over PROBE_RAMP_T instead.
  const double ramp_t = env_or("PROBE_RAMP_T", 0.0);
  for (NodeLoad l : test::weight_loads(s, tilted_gravity(tilt), ramp)) {
    if (ramp_t > 0.0) {
      NodeLoad lt = l;
      lt.force = Eigen::Vector3d(l.force.x(), 0.0, 0.0);
      lt.ramp_time = ramp_t;
      l.force.x() = 0.0;
      s.loads.push_back(lt);
    }
    s.loads.push_back(l);
  }
  double weight = 0.0;
  const Simulation masses(s);
  for (const double m : masses.nodes().mass) weight += m * 9.81;
  s.contact.tangential_unload_scaling = env_or("PROBE_SCALING", 1.0) > 0.5;
  auto sim_ptr = std::make_unique<Simulation>(s);
  // PROBE_SWITCH > 0: at that time continue with contact damping PROBE_BETA_C2
  // (the state, bonds and contact histories carried over, as a resume does).
  const double t_switch = env_or("PROBE_SWITCH", 0.0), beta_c2 = env_or("PROBE_BETA_C2", 0.0);
  Simulation& sim0 = *sim_ptr;
  std::printf("dt %.4e s, weight %.6e N, tan(a) %.5f, mu %.3f, tan/mu %.5f\n", s.dt, weight,
              std::tan(tilt), mu, std::tan(tilt) / mu);
  const auto steps = static_cast<std::int64_t>(std::llround(t_end / s.dt));
  const auto stride = std::max<std::int64_t>(1, std::llround(every / s.dt));
  const double x0 = center_of_mass(sim0).x();
  int first_element = -1;
  double first_slip = -1.0, slip_hold = -1.0, x_ramp = 0.0, creep = 0.0, max_ratio_hold = 0.0;
  int min_contacts = nodes - 1;
  for (std::int64_t k = 1; k <= steps; ++k) {
    if (t_switch > 0.0 && k == std::llround(t_switch / s.dt)) {
      Scene s2 = s;
      s2.materials[0].contact_damping = beta_c2;
      auto next = std::make_unique<Simulation>(s2);
      carry_state(*sim_ptr, *next);
      sim_ptr = std::move(next);
      x_ramp = center_of_mass(*sim_ptr).x();
      creep = 0.0;
      std::printf("switched to beta_c %g at t %.4f\n", beta_c2, sim_ptr->time());
    }
    Simulation& sim = *sim_ptr;
    sim.step();
    for (const WallHit& h : engine(sim).wall_hits()) {
      if (first_slip < 0.0 && !h.sticking) {
        first_slip = sim.time();
        first_element = static_cast<int>(h.element);
      }
      const bool hold = sim.time() > std::max(ramp, t_switch);
      if (hold) max_ratio_hold = std::max(max_ratio_hold, h.ft / (mu * h.fn));
      if (hold && slip_hold < 0.0 && !h.sticking) slip_hold = sim.time();
    }
    if (sim.time() <= std::max(ramp, t_switch)) {
      x_ramp = center_of_mass(sim).x();
    } else {
      creep = std::max(creep, std::abs(center_of_mass(sim).x() - x_ramp));
      min_contacts = std::min(min_contacts, engine(sim).stats().fiber_wall);
    }
    if (every <= 0.0 || k % stride != 0) continue;
    const double f = std::min(1.0, sim.time() / ramp);
    const Eigen::Vector3d c = center_of_mass(sim);
    std::printf("t %.4f load %.3f com dx %.4e z-r %.4e contacts %d\n", sim.time(), f, c.x() - x0,
                c.z() - kR, engine(sim).stats().fiber_wall);
    const auto& hs = engine(sim).wall_histories();
    for (const WallHit& h : engine(sim).wall_hits()) {
      const double fn_share = f * weight * std::cos(tilt) / (nodes - 1);
      std::printf(
          "  e %u fn %.4e (%.3f of mean) ft %.4e ft/(mu fn) %.4f ft/fn %.4f stick %d delta %.3e "
          "p0 %.3e p1 %.3e K_ref %.3e s %.3f sf %.3f\n",
          h.element, h.fn, h.fn / fn_share, h.ft, h.ft / (mu * h.fn), h.ft / h.fn,
          h.sticking ? 1 : 0, h.delta, h.line_p0, h.line_p1, hs[h.slot].stiffness, h.s,
          h.friction_s);
    }
  }
  std::printf(
      "SUMMARY first slip %.5f s (element %d), com dx at ramp end %.4e m, creep after %.4e m, "
      "final dx %.4e m, min contacts %d, max ft/(mu fn) after ramp %.4f, first slip after %.5f\n",
      first_slip, first_element, x_ramp - x0, creep, center_of_mass(*sim_ptr).x() - x0,
      min_contacts, max_ratio_hold, slip_hold);
}

}  // namespace
}  // namespace fiberdem::stab
