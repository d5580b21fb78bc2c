// Probe (not a test: DISABLED_, prints): where does energy enter the open
// stick cases (issue 16 item 2: mu 1.4 at 0.9 atan(mu), beta_b 0, beta_c 0)?
// E = KE + bond + contact elastic (normal + Mindlin springs) - f(t) F . x,
// minus the work the ramp does (integral of -f'(t) F . x dt), step by step;
// prints the first steps at which E rises above its running minimum by more
// than 1e-9 J (1e-3 of the fiber's m g r, 1.2e-6 J) after the ramp, with the change of each term and the wall
// springs (slot, |F_t|, K_ref, anchor, energy); every 0.05 s the energy change
// booked to steps with and without a wall contact. Environment: PROBE_RAMP
// (s), PROBE_DT (x dt_c), PROBE_RISE (J). Findings: docs/stability.md.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "engine/elements.hpp"
#include "stick_scenes.hpp"

namespace fiberdem::stab {
namespace {

TEST(StickEnergyProbe, DISABLED_FirstEnergyRise) {
  const double mu = 1.4, frac = 0.9;
  const double ramp = std::getenv("PROBE_RAMP") ? std::atof(std::getenv("PROBE_RAMP")) : 0.1;
  const double dt_ratio = std::getenv("PROBE_DT") ? std::atof(std::getenv("PROBE_DT")) : 0.5;
  Scene s = base_scene();
  s.materials[0].contact_damping = 0.0;
  s.materials[0].bond_damping = 0.0;
  s.contact.tangential = contact::TangentialModel::mindlin;
  s.contact.mu_fw = mu;
  s.fibers = {fiber(Eigen::Vector3d(-0.01, 0.0, kR), Eigen::Vector3d::UnitX(), 0.02, kR, 5)};
  s.walls = {plane("incline", 0.0, 1.0)};
  s.stop.check_interval = 0;
  const double tilt = frac * std::atan(mu);
  const Eigen::Vector3d g(9.81 * std::sin(tilt), 0.0, -9.81 * std::cos(tilt));
  {
    Simulation probe(s);
    s.dt = dt_ratio * probe.critical_time_step();
    for (int k = 0; k < 5; ++k) {
      NodeLoad l;
      l.node = k;
      l.force = probe.nodes().mass[static_cast<std::size_t>(k)] * g;
      l.ramp_time = ramp;
      s.loads.push_back(l);
    }
  }
  Simulation sim(s);
  const auto load_dot_x = [&] {
    double e = 0.0;
    for (const auto& l : sim.scene().loads) e += l.force.dot(sim.nodes().x[sim.node_index(l.fiber, l.node)]);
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
    return Terms{e.kinetic(), e.bond_elastic, e.contact_elastic - spring, spring, -f * load_dot_x()};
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
    const double threshold = std::getenv("PROBE_RISE") ? std::atof(std::getenv("PROBE_RISE")) : 1e-9;
    if (printed < 12 && sim.time() > ramp && e - e_min > threshold) {  // closed after the ramp; 1e-3 of m g r
      std::printf("step %lld t %.6f contacts %d E-Emin %.3e: dKE %.3e dbond %.3e dnormal %.3e dspring %.3e dload %.3e\n",
                  static_cast<long long>(sim.step_count()), sim.time(), engine(sim).stats().fiber_wall, e - e_min, t.ke - prev.ke,
                  t.bond - prev.bond, t.contact - prev.contact, t.spring - prev.spring,
                  t.load - prev.load);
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
      std::printf("t %.3f E %.6e KE %.3e bond %.3e normal %.3e spring %.3e com x %.4e z %.4e"
                  " dE in contact %.3e free %.3e\n",
                  sim.time(), e, t.ke, t.bond, t.contact, t.spring, c.x(), c.z(), de_contact, de_free);
      de_contact = de_free = 0.0;
    }
  }
}

}  // namespace
}  // namespace fiberdem::stab
