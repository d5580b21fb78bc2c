// The pre-run warnings of `fiberdem check` (stability_warnings): each fires
// on its side of the limit with the number that triggered it, and stays
// quiet on the other side. The impact overlap is checked against an
// independent integration of the wall law (Eq. 23).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fiberdem/contact/normal_laws.hpp"
#include "fiberdem/model/stability.hpp"
#include "stability_scenes.hpp"
#include "tolerances.hpp"

namespace fiberdem::stab {
namespace {

// The impact overlap against the bisection (80 halvings) of the midpoint-rule
// work integral (4000 panels): 1e-6 relative, the reference's own accuracy
// with margin.
constexpr double kImpactOverlapRel = 1e-6;
// The warnings' values against the same closed forms: ratios of O(1) (the
// shared test::kRelRoundOff), and the modulus ratios 1e-3 and 1e4, one
// division each, to 1e-15 and 1e-9 absolute (~1e-12 relative).
constexpr double kLowModulusRatioRoundOff = 1e-15;
constexpr double kHighModulusRatioRoundOff = 1e-9;
// The locking value l_b phi / D: phi from a sum of 20 fiber volumes, 1e-9.
constexpr double kLockingRoundOff = 1e-9;
// The search for N_n compares lengths in m: 1e-15 m of slack, so an l_b of
// exactly lambda / 3 counts as enough.
constexpr double kSearchSlack = 1e-15;

std::vector<StabilityWarning> warnings_of(const Scene& s) {
  return stability_warnings(s, Simulation(s).critical_time_step());
}

// A pointer into w: keep w alive while it is used (ASan found three tests
// reading a warning of a destroyed temporary).
const StabilityWarning* find(const std::vector<StabilityWarning>& w, const std::string& key) {
  const auto it = std::find_if(w.begin(), w.end(), [&](const auto& x) { return x.key == key; });
  return it == w.end() ? nullptr : &*it;
}

// The paper's compression cell in miniature: the paper fiber and material,
// floor and piston of 3.2 GPa, mu_ff = 1.4, mu_fw = 0.6, the paper's dt and
// piston speed (5 mm/s).
// A piston at height z moving down at 5 mm/s until it reaches `until`.
Wall piston(double z, double until) {
  Wall w = plane("piston", z, -1.0);
  MotionSegment m;
  m.velocity = -5e-3;
  m.until_position = until;
  w.motion = {m};
  return w;
}

Scene paper_cell() {
  return stability_scene()
      .fiber(fiber({-kL / 2, 0, kR}, {1, 0, 0}))
      .fiber_contacts()
      .wall(plane("bottom", 0.0, 1.0))
      .wall(piston(0.05, 0.01))
      .dt(6e-6)
      .build();
}

TEST(HertzImpactOverlap, MatchesTheIntegratedWallLaw) {
  // 1/2 m v^2 = integral_0^delta F(d) dd with F from normal_force (wall_end),
  // solved by bisection with a midpoint-rule integral.
  const double es = contact::wall_effective_modulus(6.35e6, 0.3, kEw, 0.3);
  const double c = 4.0 / 3.0 * std::sqrt(kR) * es;
  const double m = 3.1e-5;
  for (double v : {5e-3, 0.1, 1.0, 10.0}) {
    const double target = 0.5 * m * v * v;
    auto work = [&](double delta) {
      const int n = 4000;
      double w = 0.0;
      for (int k = 0; k < n; ++k)
        w += contact::normal_force<double>(contact::ContactType::wall_end, {}, kR, es,
                                           (k + 0.5) / n * delta, 0.0, 0.0)
                 .force *
             delta / n;
      return w;
    };
    double lo = 0.0, hi = 2.0 * kR;
    for (int k = 0; k < 80; ++k) (work(0.5 * (lo + hi)) < target ? lo : hi) = 0.5 * (lo + hi);
    EXPECT_NEAR(hertz_impact_overlap(c, m, v), 0.5 * (lo + hi), kImpactOverlapRel * lo) << v;
  }
}

TEST(CheckWarnings, PaperCellHasNone) {
  const auto w = warnings_of(paper_cell());
  for (const auto& x : w) ADD_FAILURE() << x.text;
}

TEST(CheckWarnings, TimeStepRatioAboveHalfWithItsValue) {
  Scene s = paper_cell();
  const double dtc = Simulation(s).critical_time_step();
  s.dt = 0.6 * dtc;
  const auto all = warnings_of(s);  // (kept: find points into it)
  const auto* w = find(all, "dt_ratio");
  ASSERT_NE(w, nullptr);
  EXPECT_NEAR(w->value, 0.6, test::kRelRoundOff);
  EXPECT_NE(w->text.find("0.600 x the critical estimate"), std::string::npos) << w->text;
  s.dt = 0.45 * dtc;
  EXPECT_EQ(find(warnings_of(s), "dt_ratio"), nullptr);
}

TEST(CheckWarnings, FastPistonAdvancesTooFarPerStep) {
  // v dt / delta_peak with delta_peak = (1.25 m v^2 / c)^0.4: at 5 mm/s and
  // 6e-6 s it is ~0.02 (no warning); at 1 m/s and 2e-5 s ~0.19 (warning).
  Scene s = paper_cell();
  s.walls[1].motion[0].velocity = -1.0;
  s.dt = 2e-5;
  const auto w = warnings_of(s);
  const auto* x = find(w, "wall_speed");
  ASSERT_NE(x, nullptr);
  const Material& mat = s.materials[0];
  const double m_elem = mat.density * fiber_volume(kL, kR) / 10.0;
  const double c = 4.0 / 3.0 * std::sqrt(kR) *
                   contact::wall_effective_modulus(mat.youngs, mat.poisson, kEw, 0.3);
  EXPECT_NEAR(x->value, 1.0 * 2e-5 / hertz_impact_overlap(c, m_elem, 1.0), test::kRelRoundOff);
  EXPECT_GT(x->value, kWarnWallStepOverOverlap);
  EXPECT_NE(x->text.find("walls[1] ('piston')"), std::string::npos) << x->text;
  EXPECT_EQ(find(w, "impact_overlap"), nullptr);
  EXPECT_EQ(find(warnings_of(paper_cell()), "wall_speed"), nullptr);
}

TEST(CheckWarnings, VeryFastPistonImpactNearTheOverlapGuard) {
  Scene s = paper_cell();
  s.walls[1].motion[0].velocity = -20.0;
  s.dt = 1e-7;
  const auto all = warnings_of(s);  // (kept: find points into it)
  const auto* x = find(all, "impact_overlap");
  ASSERT_NE(x, nullptr);
  EXPECT_GT(x->value, kWarnImpactOverGuard);
}

TEST(CheckWarnings, ModulusRatiosOutsideTheVerifiedRange) {
  Scene s = paper_cell();
  s.materials[0].bond_youngs = 1e-3 * s.materials[0].youngs;
  s.dt = 1e-6;
  auto w = warnings_of(s);
  ASSERT_NE(find(w, "bond_contact_modulus"), nullptr);
  EXPECT_NEAR(find(w, "bond_contact_modulus")->value, 1e-3, kLowModulusRatioRoundOff);
  s.materials[0].bond_youngs = 1e4 * s.materials[0].youngs;
  s.dt = 1e-7;
  ASSERT_NE(find(warnings_of(s), "bond_contact_modulus"), nullptr);
  s.materials[0].bond_youngs = 1e3 * s.materials[0].youngs;  // the tested end
  EXPECT_EQ(find(warnings_of(s), "bond_contact_modulus"), nullptr);

  Scene t = paper_cell();
  t.walls[0].youngs = 1e4 * t.materials[0].youngs;
  w = warnings_of(t);
  ASSERT_NE(find(w, "wall_fiber_modulus"), nullptr);
  EXPECT_NEAR(find(w, "wall_fiber_modulus")->value, 1e4, kHighModulusRatioRoundOff);
  EXPECT_NE(find(w, "wall_fiber_modulus")->text.find("walls[0] ('bottom')"), std::string::npos);
}

TEST(CheckWarnings, FrictionThatTipsASlidingElement) {
  // mu r > l_b / 2: paper fiber l_b / 2 = 2.88 mm, r = 1.2 mm: mu > 2.4.
  Scene s = paper_cell();
  s.walls[0].friction = 10.0;
  const auto all = warnings_of(s);  // (kept: find points into it)
  const auto* x = find(all, "friction_tipping");
  ASSERT_NE(x, nullptr);
  EXPECT_NEAR(x->value, 10.0 * kR / (0.5 * (kL - 2 * kR) / 10), test::kRelRoundOff);
  s.walls[0].friction = 2.3;
  EXPECT_EQ(find(warnings_of(s), "friction_tipping"), nullptr);
}

// Issue 17: the resolution estimate is the random contact model of long
// rods, written out here: z = 2 phi L / D contacts per fiber, lambda = D / phi.
TEST(Resolution, EstimateIsTheRandomContactModel) {
  const double L = 0.06, r = 1.2e-3, d = 2 * r;
  for (double phi : {0.2, 0.4, 0.55}) {
    for (int nodes : {11, 21, 61}) {
      const ResolutionEstimate e = resolution_estimate(L, r, nodes, phi);
      EXPECT_DOUBLE_EQ(e.contacts_per_fiber, 2 * phi * L / d);
      EXPECT_DOUBLE_EQ(e.lambda, d / phi);
      const double lb = (L - 2 * r) / (nodes - 1);
      EXPECT_NEAR(e.lb_over_lambda, lb * phi / d, test::kRelRoundOff);
      // The smallest N_n with l_b <= lambda / 3, by search.
      int need = 2;
      while ((L - 2 * r) / (need - 1) > d / phi / 3 + kSearchSlack) ++need;
      EXPECT_EQ(e.nodes_needed, need) << phi << " " << nodes;
    }
  }
  // The paper's bed at phi 0.40: 20 contacts per fiber (measured 20.4),
  // lambda 6 mm, N_n = 11 has l_b / lambda = 0.96.
  const ResolutionEstimate p = resolution_estimate(L, r, 11, 0.40);
  EXPECT_NEAR(p.contacts_per_fiber, 20.0, test::kRelRoundOff);
  EXPECT_NEAR(p.lb_over_lambda, 0.96, test::kRelRoundOff);
}

// A cell compressed to height H: phi = N V / (pi R^2 H) by hand; the check
// warns with l_b / lambda = l_b phi / D and names the N_n that fixes it, and
// is quiet at that N_n.
TEST(CheckWarnings, LockedBedWarnsAndNamesTheNodesThatFixIt) {
  const double R = 0.02, H = 0.01;  // phi 0.43, above the random packing 0.22
  test::SceneBuilder b = stability_scene();
  b.fiber_contacts();
  for (int k = 0; k < 20; ++k) b.fiber(fiber({-kL / 2, 0, kR + 2.1 * kR * k}, {1, 0, 0}));
  Scene s = b.wall(plane("bottom", 0.0, 1.0))
                .wall(piston(0.1, H))
                .cylinder("container", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), R)
                .build();
  const FiberSpec& f = s.fibers.front();
  const double v = std::numbers::pi * f.radius * f.radius * (f.length - 2 * f.radius) +
                   4.0 / 3.0 * std::numbers::pi * std::pow(f.radius, 3);
  const double phi = 20 * v / (std::numbers::pi * R * R * H);
  const double lb = (f.length - 2 * f.radius) / (f.nodes - 1);
  EXPECT_NEAR(densest_solid_fraction(s), phi, test::kRelRoundOff * phi);
  const auto w = warnings_of(s);
  const StabilityWarning* lock = find(w, "resolution_locking");
  ASSERT_NE(lock, nullptr) << "phi " << phi << " l_b " << lb;
  EXPECT_NEAR(lock->value, lb * phi / (2 * f.radius), kLockingRoundOff);
  const int need = resolution_estimate(f.length, f.radius, f.nodes, phi).nodes_needed;
  EXPECT_NE(lock->text.find("nodes >= " + std::to_string(need)), std::string::npos) << lock->text;
  for (auto& fib : s.fibers) fib.nodes = need;
  EXPECT_EQ(find(warnings_of(s), "resolution_locking"), nullptr);
  // A single fiber has nothing to lock against.
  s.fibers.resize(1);
  s.fibers[0].nodes = 5;
  EXPECT_EQ(find(warnings_of(s), "resolution_locking"), nullptr);
}

}  // namespace
}  // namespace fiberdem::stab
