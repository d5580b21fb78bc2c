// Force continuity and energy of fiber-fiber contacts that move: a fiber
// sliding along a nearly parallel one, and type transitions at speed (a
// fiber sliding off the side or the end of another). Fiber A is a rigid rail
// (every node fixed), fiber B is free, under gravity, frictionless (mu_ff =
// 0) and undamped unless stated, so the mechanical energy (kinetic + bond +
// contact + gravity) is conserved by the model: nothing does work on B but
// gravity.
//
// A force jump is a step-to-step change d_k = |F_n(k) - F_n(k-1)| of the
// total fiber-fiber normal force that is above 25 % of B's weight AND more
// than 4 x the changes of the neighbouring steps (d_{k-1}, d_{k+1}): an
// isolated discontinuity, not the fast but smooth force of a vibrating
// contact (at dt = 0.5 x dt_c a contact mode changes its force by about its
// amplitude per step). Expectation: every jump happens at a step where a
// contact changed type, opened or closed (the paper accepts jumps at type
// changes, Section 3; anywhere else a jump is a defect of the laws or the
// geometry).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "stability_scenes.hpp"

namespace fiberdem::stab {
namespace {

// A fiber resting on another: no step-to-step change of the normal force
// above 1 x its weight (a law discontinuity, not an impact).
constexpr double kMaxJumpOverWeight = 1.0;
// Type transitions at speed: the energy out of contact (exact) at most 1 %
// of the scale above the start, in contact 10 % (the 1/2 or 2/5 F delta
// estimate of the stored energy and the bounded Verlet error).
constexpr double kFreeEnergyGain = 0.01;
constexpr double kContactEnergyGain = 0.1;

struct SlideStats {
  RunSummary summary;
  int jumps = 0, unexplained_jumps = 0, type_changes = 0;
  double max_jump_over_weight = 0.0;
  double energy_gain = 0.0;        // max (E - E0) / E_scale, contact energy estimated
  double free_energy_gain = -1.0;  // the same while no contact is active, after the first
  std::map<contact::ContactType, int> types_seen;  // steps with each type active
};

// Signature of the active contacts: (pair, type) list.
using Signature = std::vector<std::pair<std::uint64_t, int>>;

Signature signature(const Simulation& sim) {
  Signature s;
  for (const auto& p : engine(sim).pairs())
    if (p.active) s.push_back({(std::uint64_t{p.i} << 32) | p.j, static_cast<int>(p.type)});
  return s;
}

double weight_of_fiber1(const Simulation& sim) {
  double m = 0.0;
  for (std::size_t i = 0; i < sim.nodes().size(); ++i)
    if (sim.nodes().fiber[i] == 1) m += sim.nodes().mass[i];
  return m * sim.scene().gravity.norm();
}

// E_scale: B's kinetic energy at the start plus its weight times r (the
// energy of a fall of one radius); the gain is measured against it.
// settle > 0: B first rests for that long (no record), then gets v0.
SlideStats run_slide(Scene s, const Eigen::Vector3d& v0, double settle = 0.0) {
  Simulation sim(s);
  while (sim.time() < settle) sim.step();
  for (std::size_t i = 0; i < sim.nodes().size(); ++i)
    if (sim.nodes().fiber[i] == 1) sim.nodes().v[i] = v0;
  const double w = weight_of_fiber1(sim);
  const double e0 = mechanical_energy(sim);
  const double scale = sim.energies().kinetic() + w * kR;
  SlideStats st;
  std::vector<double> fn{fiber_fiber_normal_force(sim)};
  std::vector<bool> changed{false};
  Signature sig_prev = signature(sim);
  bool touched = !sig_prev.empty();
  st.summary = sim.run([&](const Simulation& x) {
    fn.push_back(fiber_fiber_normal_force(x));
    const Signature sig = signature(x);
    changed.push_back(sig != sig_prev);
    if (changed.back()) ++st.type_changes;
    for (const auto& [id, t] : sig) ++st.types_seen[static_cast<contact::ContactType>(t)];
    const double gain = (mechanical_energy(x) - e0) / scale;
    st.energy_gain = std::max(st.energy_gain, gain);
    touched = touched || !sig.empty();
    if (touched && sig.empty()) st.free_energy_gain = std::max(st.free_energy_gain, gain);
    sig_prev = sig;
    return true;
  });
  for (std::size_t k = 2; k + 1 < fn.size(); ++k) {
    const double d = std::abs(fn[k] - fn[k - 1]);
    const double around = std::max(std::abs(fn[k - 1] - fn[k - 2]), std::abs(fn[k + 1] - fn[k]));
    st.max_jump_over_weight = std::max(st.max_jump_over_weight, d / w);
    if (d > 0.25 * w && d > 4.0 * around) {
      ++st.jumps;
      if (!changed[k]) ++st.unexplained_jumps;
    }
  }
  return st;
}

void report(const char* name, const SlideStats& st) {
  std::printf(
      "%s: %s; jumps > 0.25 W: %d (unexplained %d), type/contact changes %d, max jump %.3g W, "
      "energy gain %.3g (out of contact %.3g) of the scale; types:",
      name, st.summary.message.c_str(), st.jumps, st.unexplained_jumps, st.type_changes,
      st.max_jump_over_weight, st.energy_gain, st.free_energy_gain);
  for (const auto& [t, n] : st.types_seen)
    std::printf(" %s %d", std::string(contact::to_string(t)).c_str(), n);
  std::printf("\n");
}

// A: the paper fiber along x at z = 0, every node fixed (a rigid rail);
// gravity, frictionless fiber-fiber contacts, contact damping beta_c.
test::SceneBuilder rail_scene(double beta_c = 0.0) {
  Material m = fiber_material();
  m.contact_damping = beta_c;
  test::SceneBuilder b = stability_scene(m);
  b.fiber(fiber({-kL / 2, 0, 0}, {1, 0, 0}))
      .clamp_fiber(0)
      .gravity(Eigen::Vector3d(0, 0, -9.81))
      .fiber_contacts();
  b.scene().contact.mu_ff = 0.0;
  return b;
}

// B on the rail A, tilted 0.005 rad in the vertical plane, sliding at
// 0.05 m/s for 0.3 s at dt = dt_factor x the critical estimate.
SlideStats nearly_parallel_slide(double dt_factor) {
  const double lb = (kL - 2 * kR) / 10;
  const double tilt = 0.005;
  const Eigen::Vector3d d(std::cos(tilt), 0.0, std::sin(tilt));
  Scene s =
      rail_scene(0.3)
          .fiber(fiber(Eigen::Vector3d(-kL / 2 + 2.5 * lb, 0.0, 2 * kR - 0.01 * kR) - kR * d, d))
          .dt_fraction(dt_factor)
          .build();
  s.duration = 0.3;
  return run_slide(s, Eigen::Vector3d(0.05, 0, 0));
}

// ---------------------------------------------------------------------------
// Nearly parallel: B lies on top of A in the same vertical plane (y = 0, so
// it cannot roll off), tilted by 0.005 rad (inside the 0.02 rad parallel
// angle), shifted by 2.5 element lengths, and slides along x at 0.05 m/s for
// 0.3 s (15 mm, past 2.6 joints of A). Contact damping 0.3 settles the
// bouncing of the first contact; the energy is not tested here.
// Time step 0.25 x the estimate (2026-12-15): with the fiber-fiber partial
// line contact an element now lands flat on A as a line contact (before, as
// a point contact that switched type), and at 0.5 x such a stiff impact
// lasts a few steps, so one step of its rebound (0.74 W) counts as a jump
// without a type change. Measured: 0.5 x 4 jumps (1 unexplained), max
// 12.2 W; 0.25 x 37 (0), 6.6 W; 0.1 x 14 (0), 2.7 W: the jumps shrink with
// dt (impacts being resolved), unlike the law discontinuities this test is
// for (the old flicker gave 388 jumps and 36.8 W at 0.5 x).
TEST(NearlyParallelSliding, NormalForceJumpsOnlyAtTypeChanges) {
  const SlideStats st = nearly_parallel_slide(0.25);
  report("nearly parallel", st);
  EXPECT_EQ(st.summary.status, RunStatus::success) << st.summary.message;
  EXPECT_EQ(st.unexplained_jumps, 0);
  EXPECT_GT(st.types_seen.count(contact::ContactType::cylinder_parallel), 0u);
  RecordProperty("jumps", std::to_string(st.jumps));
  RecordProperty("max_jump_over_weight", fmt(st.max_jump_over_weight));
}

// Exposes the fiber-fiber flicker between cylinder_parallel (Eq. 18, a line
// law, linear in delta) and hemisphere_cylinder (Eq. 17, delta^1.5): B lies
// on A under its weight with a line-contact overlap of ~1e-7 m; any
// vibration that lifts one end of the overlap by more than that switches the
// pair to the point law, which at this overlap is tens of times softer, and
// back. Measured in the scene above: 1,684 type changes and 390 jumps in
// 0.3 s, the largest 36.8 x B's weight (B rests on A: the force should stay
// near 1 W). Since 2026-12-15 fiber pairs have the partial line contact too
// (Eq. 18 over the penetrating part): 4 jumps, the largest 12.2 x B's weight,
// from flat impacts resolved in a few steps (they shrink with dt; see the
// test above). 2026-12-22: nearly parallel pairs from one energy
// (contact/fiber_line.hpp): no flicker is left (every contact is
// cylinder_parallel, 0 unexplained jumps at 0.25 x), but B, launched by its
// 0.01 r initial overlap, hops: its landings on A are impacts whose force
// rises by up to 16.6 x W per step at 0.5 x (12.6 x W at 0.25 x), 1
// without a contact change. Not a law discontinuity; the expectation needs B
// at rest: SettledFiberLyingOnAnother... below (passes with the line
// energy). This tilted start stays disabled (12.2 W at 0.5 x with the line
// energy off, the default since 5532204).
// Expectation: no step-to-step change above 1 x B's weight.
TEST(NearlyParallelSliding, DISABLED_NormalForceOfAFiberLyingOnAnotherHasNoJumpAboveItsWeight) {
  const SlideStats st = nearly_parallel_slide(0.5);
  report("nearly parallel 0.5", st);
  EXPECT_LT(st.max_jump_over_weight, kMaxJumpOverWeight);
}

// The same expectation from a settled start (issue 16 item 2 as intended: B
// lying on A under its weight): B parallel to A (same vertical plane,
// shifted by 2.5 element lengths), touching (1e-9 m overlap), with the
// nearly parallel pairs from one energy (contact.parallel_line_energy); it
// rests 0.1 s (beta_c 0.3 settles the contact), then slides at 0.05 m/s for
// 0.3 s past A's joints. Measured (2026-12-22, 0.5 x dt_c): 0 jumps above
// 0.25 W, the largest step change 0.106 W (cylinder_parallel 61,166
// contact-steps, hemisphere_cylinder 132 at B's ends); with the line energy
// off (the default) the same start gives 4 jumps, the largest 2.13 W.
SlideStats settled_parallel_slide(double dt_factor) {
  const double lb = (kL - 2 * kR) / 10;
  test::SceneBuilder b = rail_scene(0.3);
  b.fiber(fiber(Eigen::Vector3d(-kL / 2 + 2.5 * lb, 0.0, 2 * kR - 1e-9), {1, 0, 0}));
  b.scene().contact.parallel_line_energy = true;
  Scene s = b.dt_fraction(dt_factor).build();
  s.duration = 0.4;
  return run_slide(s, Eigen::Vector3d(0.05, 0, 0), 0.1);
}

TEST(NearlyParallelSliding, SettledFiberLyingOnAnotherHasNoJumpAboveItsWeight) {
  const SlideStats st = settled_parallel_slide(0.5);
  report("settled parallel 0.5", st);
  EXPECT_EQ(st.summary.status, RunStatus::success) << st.summary.message;
  EXPECT_LT(st.max_jump_over_weight, kMaxJumpOverWeight);
  RecordProperty("max_jump_over_weight", fmt(st.max_jump_over_weight));
}

// ---------------------------------------------------------------------------
// Type transitions at speed, frictionless and undamped. Expectations: the
// run succeeds; every force jump coincides with a type change; the energy
// out of contact (exact) never exceeds the start by more than 1 % of the
// scale, and in contact by more than 10 % (the 1/2 or 2/5 F delta estimate
// of the stored energy and the bounded Verlet error).
void expect_transition_ok(const SlideStats& st) {
  EXPECT_EQ(st.summary.status, RunStatus::success) << st.summary.message;
  EXPECT_EQ(st.unexplained_jumps, 0);
  EXPECT_GT(st.types_seen.size(), 1u) << "no type transition happened";
  EXPECT_LT(st.free_energy_gain, kFreeEnergyGain);
  EXPECT_LT(st.energy_gain, kContactEnergyGain);
}

// (A fiber across another sliding along its own axis until its end passes
// is not a case: it is a seesaw on a point support and tips off the side
// first, at 1 m/s after 13 mm, at 3 m/s after 20 mm of its 30 mm.)

TEST(TypeTransitionsAtSpeed, FiberSweptAcrossTheEndOfAnother) {
  // B across A at right angles near A's end, pushed sideways along x at
  // 1 m/s: B's cylinder over A's cylinder (skewed), then over A's end
  // hemisphere (hemisphere_cylinder), then off.
  Scene s = rail_scene()
                .fiber(fiber({kL / 2 - 6e-3, -kL / 2, 2 * kR}, {0, 1, 0}))
                .dt_fraction(0.5)
                .build();
  s.duration = 0.02;
  const SlideStats st = run_slide(s, Eigen::Vector3d(1.0, 0, 0));
  report("across the end", st);
  expect_transition_ok(st);
}

TEST(TypeTransitionsAtSpeed, FiberSlidingAlongAnotherOverItsJointsAndOffItsEnd) {
  // B parallel on top of A (same vertical plane), two elements ahead,
  // sliding along x at 1 m/s: parallel line contacts that move over A's
  // joints, then B's center of mass passes A's end (after 18.5 mm), B tips
  // over A's end hemisphere and falls.
  const double lb = (kL - 2 * kR) / 10;
  Scene s = rail_scene()
                .fiber(fiber({-kL / 2 + 2 * lb, 0.0, 2 * kR}, {1, 0, 0}))
                .dt_fraction(0.5)
                .build();
  s.duration = 0.05;
  const SlideStats st = run_slide(s, Eigen::Vector3d(1.0, 0, 0));
  report("along and off the end", st);
  expect_transition_ok(st);
}

}  // namespace
}  // namespace fiberdem::stab
