#include <gtest/gtest.h>

#include <cmath>

#include "fiberdem/calibration/damping_fit.hpp"
#include "fiberdem/calibration/synthetic.hpp"

namespace fc = fiberdem::calibration;

namespace {

// Independent reference: the same contact ODE (Eq. 16 force, Eq. 27 damping
// with c = sqrt(5/6) and m*), written out here and integrated by classical
// RK4 with a step 1/200 of the simulator's; returns the exit speed ratio.
double rk4_restitution(const fc::ImpactModel& m, double beta, double v0) {
  const double e_star = m.youngs / (1.0 - m.poisson * m.poisson);
  const double coeff = std::sqrt(2.0 * m.radius) / 3.0 * e_star;  // F = coeff delta^1.5
  const double mass = m.effective_mass();
  const auto rhs = [&](double delta, double u) {
    const double d = std::max(delta, 0.0);
    const double k = 1.5 * coeff * std::sqrt(d);
    const double f =
        coeff * d * std::sqrt(d) + std::sqrt(5.0 / 6.0) * beta * std::sqrt(2.0 * mass * k) * u;
    return -f / mass;
  };
  const double h = m.dt / 200.0;
  double delta = 0.0, u = v0;
  for (int i = 0; i < 100000000; ++i) {
    const double k1d = u, k1u = rhs(delta, u);
    const double k2d = u + 0.5 * h * k1u, k2u = rhs(delta + 0.5 * h * k1d, u + 0.5 * h * k1u);
    const double k3d = u + 0.5 * h * k2u, k3u = rhs(delta + 0.5 * h * k2d, u + 0.5 * h * k2u);
    const double k4d = u + h * k3u, k4u = rhs(delta + h * k3d, u + h * k3u);
    delta += h / 6.0 * (k1d + 2 * k2d + 2 * k3d + k4d);
    u += h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (delta < 0.0) return -u / v0;
  }
  return -1.0;
}

fc::ImpactModel paper_fiber() { return fc::ImpactModel{}; }  // Table 1 defaults

// The fiber volume 267.8 mm^3 (model-notes) is given to 4 digits: 1e-3.
constexpr double kQuotedVolumePrecision = 1e-3;
// A 10x smaller step must cut the worst restitution error at least 10x
// (first order at least: the damping uses the lagged velocity).
constexpr double kMinFineStepGain = 10.0;
// Undamped restitution error at dt = 6 us: measured 3.2e-5, bound 1e-4.
constexpr double kUndampedEnergyError = 1e-4;
// A 3x smaller step divides a second-order error by 9 (measured 89): > 8.
constexpr double kMinSecondOrderRatio = 8.0;

}  // namespace

TEST(Restitution, ElementAndEffectiveMass) {
  const auto m = paper_fiber();
  // model-notes: one fiber is 267.8 mm^3; 10 elements; rho = 1157.5 kg/m^3.
  EXPECT_NEAR(m.element_mass(), 1157.5 * 267.8e-9 / 10.0,
              kQuotedVolumePrecision * m.element_mass());
  EXPECT_DOUBLE_EQ(m.effective_mass(), 0.5 * m.element_mass());
}

// Velocity Verlet with the half-step velocity in the damping (as the
// simulator) against RK4 at 1/200 of the step, for impact speeds 0.05-1 m/s.
// Measured largest differences: beta_c = 0.016: 3.4e-4 at dt = 6 us, 1.5e-5
// at 0.6 us; beta_c = 0.2: 1.4e-3 and 3.1e-5 (first to second order: the
// damping uses the lagged velocity). Tolerances: about 1.5 x those.
TEST(Restitution, VerletMatchesIndependentRk4AndConverges) {
  struct Case {
    double beta, tol_coarse, tol_fine;
  };
  auto m = paper_fiber();
  for (const Case c : {Case{0.016, 5e-4, 2.5e-5}, Case{0.2, 2e-3, 5e-5}}) {
    double worst_coarse = 0.0, worst_fine = 0.0;
    for (double v : {0.05, 0.3, 1.0}) {
      const double ref = rk4_restitution(m, c.beta, v);
      m.dt = 6e-6;
      const auto coarse = fc::simulate_impact(m, c.beta, v);
      m.dt = 6e-7;
      const auto fine = fc::simulate_impact(m, c.beta, v);
      m.dt = 6e-6;
      ASSERT_TRUE(coarse.ok && fine.ok);
      worst_coarse = std::max(worst_coarse, std::abs(coarse.restitution - ref));
      worst_fine = std::max(worst_fine, std::abs(fine.restitution - ref));
    }
    EXPECT_LT(worst_coarse, c.tol_coarse) << "beta " << c.beta;
    EXPECT_LT(worst_fine, c.tol_fine) << "beta " << c.beta;
    EXPECT_LT(worst_fine, worst_coarse / kMinFineStepGain)
        << "beta " << c.beta;  // 10x smaller step
  }
}

// Hertz contact with damping ~ sqrt(K) has a speed-independent restitution
// (Tsuji et al. 1992), and with c = sqrt(5/6) it is close to the linear
// dashpot's exp(-pi zeta / sqrt(1 - zeta^2)), zeta = beta_c / sqrt(2)
// (model-notes). Checked on the RK4 reference, i.e. on the ODE itself.
TEST(Restitution, HertzRestitutionIsSpeedIndependentAndNearLinearFormula) {
  constexpr double speed_tol = 1e-6;    // RK4 at dt/200: discretization ~1e-8
  constexpr double formula_tol = 2e-6;  // measured 1e-8 at beta 0.016, 6e-7 at 0.3
  const auto m = paper_fiber();
  for (double beta : {0.016, 0.1, 0.3}) {
    const double e_slow = rk4_restitution(m, beta, 0.05);
    EXPECT_NEAR(rk4_restitution(m, beta, 1.0), e_slow, speed_tol) << "beta " << beta;
    EXPECT_NEAR(e_slow, fc::linear_restitution(beta), formula_tol) << "beta " << beta;
    std::printf("beta %g: Hertz %.8f linear formula %.8f\n", beta, e_slow,
                fc::linear_restitution(beta));
  }
}

TEST(Restitution, NoDampingConservesEnergyToSecondOrder) {
  auto m = paper_fiber();
  m.dt = 6e-6;
  const double err6 = fc::simulate_impact(m, 0.0, 1.0).restitution - 1.0;
  m.dt = 2e-6;
  const double err2 = fc::simulate_impact(m, 0.0, 1.0).restitution - 1.0;
  EXPECT_LT(std::abs(err6), kUndampedEnergyError);  // measured 3.2e-5
  // Error ratio for a 3x smaller step: 9 for second order (measured 89: the
  // exit-step error vanishes even faster); demand at least 2nd order.
  EXPECT_GT(std::abs(err6 / err2), kMinSecondOrderRatio);
}

TEST(Restitution, FailingSimulationIsReported) {
  auto m = paper_fiber();
  m.max_steps = 5;  // the contact lasts ~60-110 steps
  const auto r = fc::simulate_impact(m, 0.016, 0.1);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("no separation"), std::string::npos);
  EXPECT_FALSE(fc::simulate_impact(m, -0.1, 0.1).ok);
  EXPECT_FALSE(fc::simulate_impact(m, 0.016, 0.0).ok);
}

namespace {
fc::DampingSynthOptions damping_synth(double noise, std::uint64_t seed) {
  fc::DampingSynthOptions s;
  s.beta_c = 0.016;
  s.points = 20;
  s.noise = noise;
  s.seed = seed;
  return s;
}
}  // namespace

TEST(DampingFit, RecoversBetaFromNoiseFreeRestitution) {
  constexpr double recovery_tol = 1e-6;  // relative, as for kappa
  for (auto method : {fc::DiffMethod::central, fc::DiffMethod::ridders}) {
    for (double beta : {0.016, 0.2}) {
      auto s = damping_synth(0.0, 1);
      s.beta_c = beta;
      const auto d = fc::synth_restitution(s);
      ASSERT_TRUE(d.error.empty()) << d.error;
      fc::DampingFitOptions o;
      o.method = method;
      const auto r = fc::fit_beta_c(d.data, o);
      ASSERT_TRUE(r.success) << r.message;
      EXPECT_NEAR(r.beta_c, beta, recovery_tol * beta);
      EXPECT_GT(r.forward_simulations, 20);
    }
  }
}

// Noise 0.002 in the restitution (about the scatter of a good drop test),
// sigma given: interval coverage over 100 seeds.
// The sigma is known (restitution_std), but the interval uses Student t with
// 19 dof (t = 2.093), so its true coverage is P(|Z| < 2.093) = 96.4 %:
// Binomial(100, 0.964), mean 96.4, sd 1.9; accept >= 90 (-3.4 sd).
TEST(DampingFit, IntervalCoversTrueBetaWithNoise) {
  constexpr int seeds = 100;
  constexpr int min_hits = 90;
  int hits = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto d = fc::synth_restitution(damping_synth(0.002, static_cast<std::uint64_t>(seed)));
    const auto r = fc::fit_beta_c(d.data, fc::DampingFitOptions{});
    ASSERT_TRUE(r.success) << r.message;
    hits += r.beta_ci95[0] <= 0.016 && 0.016 <= r.beta_ci95[1];
  }
  std::printf("beta_c coverage %d/%d\n", hits, seeds);
  EXPECT_GE(hits, min_hits);
}

TEST(DampingFit, FailingForwardModelFailsTheFit) {
  const auto d = fc::synth_restitution(damping_synth(0.0, 1));
  fc::DampingFitOptions o;
  o.model.max_steps = 5;
  const auto r = fc::fit_beta_c(d.data, o);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.bad_input);
}

TEST(DampingFit, RejectsBadData) {
  auto d = fc::synth_restitution(damping_synth(0.0, 1)).data;
  d.source = "r.csv";
  auto bad = d;
  bad.restitution[2] = 1.2;
  auto r = fc::fit_beta_c(bad, fc::DampingFitOptions{});
  EXPECT_TRUE(r.bad_input);
  EXPECT_NE(r.message.find("r.csv:3: restitution"), std::string::npos) << r.message;
  bad = d;
  bad.impact_speed_m_s[0] = 0.0;
  EXPECT_NE(fc::fit_beta_c(bad, fc::DampingFitOptions{}).message.find("r.csv:1"),
            std::string::npos);
}
