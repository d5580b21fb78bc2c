#include <gtest/gtest.h>

#include <cmath>

#include "fiberdem/calibration/kappa_fit.hpp"
#include "fiberdem/calibration/synthetic.hpp"

namespace fc = fiberdem::calibration;

namespace {

constexpr double pi = 3.14159265358979323846;
// Noise-free recovery: the brief asks for kappa to 1e-6 relative.
constexpr double recovery_tol = 1e-6;
// Ceres vs the closed-form linear least-squares estimate: both minimize the
// same quadratic; Levenberg-Marquardt stops on its function tolerance (1e-15
// relative cost change), which leaves a few 1e-9 relative in kappa when the
// residuals are noisy (measured 2e-9).
constexpr double closed_form_tol = 1e-8;
// Noise-free data: the rms residual is round-off of forces ~1 N (1e-6 N
// leaves a wide margin; a wrong law leaves percent-level residuals).
constexpr double kNoiseFreeRmsResidual = 1e-6;
// The reported standard error and 95 % interval against the closed-form
// linear least-squares ones: 1e-6 relative (Ceres' covariance at its optimum).
constexpr double kStdAgreement = 1e-6;
// Noisy joint fit: kappa within 4 of its standard errors of the truth.
constexpr double kKappaStdErrors = 4.0;

fc::ContactMaterial rubber_cord() {
  fc::ContactMaterial m;
  m.radius = 0.01;  // 20 mm cords as in the paper's Fig. 5 experiment
  m.youngs = 6.35e6;
  m.poisson = 0.3;
  m.alpha = 0.974;
  return m;
}

fc::KappaSynthOptions synth(double noise, std::uint64_t seed) {
  fc::KappaSynthOptions s;
  s.material = rubber_cord();
  s.kappa = 2.5;
  s.max_overlap = 3e-3;
  s.points = 30;
  s.noise = noise;
  s.seed = seed;
  return s;
}

fc::KappaFitOptions fit_options() {
  fc::KappaFitOptions o;
  o.material = rubber_cord();
  return o;
}

// Eq. 19 written out independently of normal_laws.hpp, per unit kappa.
double eq19_per_kappa(const fc::ContactMaterial& m, double delta) {
  return 2.0 / 3.0 * std::sqrt(m.radius) * std::pow(m.alpha, -1.5) * m.youngs /
         (1.0 - m.poisson * m.poisson) * std::pow(delta, 1.5);
}

}  // namespace

TEST(KappaFit, RecoversKappaFromNoiseFreeCrossedCylinders) {
  const auto c = fc::synth_force_curve(synth(0.0, 1));
  ASSERT_FALSE(c.weighted());
  const auto r = fc::fit_kappa({c}, fit_options());
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(r.kappa, 2.5, recovery_tol * 2.5);
  EXPECT_EQ(r.n_points, 30);
  EXPECT_LT(r.rms_residual_n, kNoiseFreeRmsResidual);
}

TEST(KappaFit, MatchesClosedFormLinearLeastSquares) {
  // F is linear in kappa: kappa_hat = sum w^2 g F / sum w^2 g^2 with g = F/kappa,
  // var = 1 / sum w^2 g^2 (weighted, absolute sigma) or s^2 / sum g^2 (unweighted).
  for (bool weighted : {true, false}) {
    auto s = synth(0.05, 3);
    s.write_std = weighted;
    const auto c = fc::synth_force_curve(s);
    double sgf = 0.0, sgg = 0.0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const double w = weighted ? 1.0 / c.force_std_n[i] : 1.0;
      const double g = eq19_per_kappa(s.material, c.overlap_m[i]);
      sgf += w * w * g * c.force_n[i];
      sgg += w * w * g * g;
    }
    const double k_hat = sgf / sgg;
    double ss = 0.0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const double w = weighted ? 1.0 / c.force_std_n[i] : 1.0;
      const double res = c.force_n[i] - k_hat * eq19_per_kappa(s.material, c.overlap_m[i]);
      ss += w * w * res * res;
    }
    const double var = weighted ? 1.0 / sgg : ss / (static_cast<double>(c.size()) - 1.0) / sgg;
    const auto r = fc::fit_kappa({c}, fit_options());
    ASSERT_TRUE(r.success) << r.message;
    EXPECT_NEAR(r.kappa, k_hat, closed_form_tol * k_hat) << "weighted=" << weighted;
    EXPECT_NEAR(r.kappa_std, std::sqrt(var), kStdAgreement * std::sqrt(var))
        << "weighted=" << weighted;
    const double t = 2.045229642;  // t_{0.975, 29} from tables
    EXPECT_NEAR(r.kappa_ci95[1] - r.kappa_ci95[0], 2.0 * t * std::sqrt(var),
                kStdAgreement * r.kappa_std);
  }
}

// Coverage of the reported 95 % interval over 200 independent seeds.
// Unweighted, homoscedastic noise (covariance scaled by s^2): the t interval
// is exact, hits ~ Binomial(200, 0.95), mean 190, sd 3.1; accept 180..199
// (200/200 has probability 3.5e-5 and would mean too wide an interval).
// Weighted with the true sigma: sigma is known but the interval still uses
// t_{0.975,29} = 2.045, so the coverage is P(|Z| < 2.045) = 95.9 %: mean
// 191.8, sd 2.8; accept 183..200.
TEST(KappaFit, NinetyFivePercentIntervalCoversTrueKappaAtFivePercentNoise) {
  constexpr int seeds = 200;
  constexpr int min_hits_unweighted = 180;
  constexpr int max_hits_unweighted = 199;
  constexpr int min_hits_weighted = 183;
  int hits_weighted = 0;
  int hits_unweighted = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    // 5 % relative noise with the true sigma in force_std_N.
    const auto cw = fc::synth_force_curve(synth(0.05, static_cast<std::uint64_t>(seed)));
    const auto rw = fc::fit_kappa({cw}, fit_options());
    ASSERT_TRUE(rw.success) << rw.message;
    hits_weighted += rw.kappa_ci95[0] <= 2.5 && 2.5 <= rw.kappa_ci95[1];
    // Homoscedastic noise of 5 % of the largest force, no sigma column.
    auto s = synth(0.0, static_cast<std::uint64_t>(seed) + 1000);
    s.noise_floor = 0.05 * 2.5 * eq19_per_kappa(s.material, s.max_overlap);
    s.write_std = false;
    const auto cu = fc::synth_force_curve(s);
    const auto ru = fc::fit_kappa({cu}, fit_options());
    ASSERT_TRUE(ru.success) << ru.message;
    hits_unweighted += ru.kappa_ci95[0] <= 2.5 && 2.5 <= ru.kappa_ci95[1];
  }
  EXPECT_GE(hits_weighted, min_hits_weighted);
  EXPECT_GE(hits_unweighted, min_hits_unweighted);
  EXPECT_LE(hits_unweighted, max_hits_unweighted);
  RecordProperty("hits_weighted", hits_weighted);
  RecordProperty("hits_unweighted", hits_unweighted);
  std::printf("coverage: weighted %d/%d, unweighted %d/%d\n", hits_weighted, seeds, hits_unweighted,
              seeds);
}

TEST(KappaFit, SkewedAngleUsesEq21Weight) {
  auto s = synth(0.0, 1);
  s.angle_rad = pi / 4.0;
  const auto c = fc::synth_force_curve(s);
  const auto r = fc::fit_kappa({c}, fit_options());
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(r.kappa, 2.5, recovery_tol * 2.5);
  // Read as crossed cylinders, the same data give kappa * w(45 deg) with
  // Eq. 21's w = 2 - 5/(2 pi) (theta - 0.1 pi) = 1.625.
  auto as_crossed = c;
  as_crossed.angle_rad = pi / 2.0;
  const auto r90 = fc::fit_kappa({as_crossed}, fit_options());
  ASSERT_TRUE(r90.success) << r90.message;
  EXPECT_NEAR(r90.kappa, 2.5 * 1.625, recovery_tol * 4.0625);
}

TEST(KappaFit, SmallAngleNeedsContactLengthAndThenRecovers) {
  auto s = synth(0.0, 1);
  s.angle_rad = 10.0 * pi / 180.0;  // below 0.1 pi: F_max of Eq. 20 enters
  s.contact_length = 0.02;
  const auto c = fc::synth_force_curve(s);
  auto no_lc = c;
  no_lc.contact_length.reset();
  const auto refused = fc::fit_kappa({no_lc}, fit_options());
  EXPECT_FALSE(refused.success);
  EXPECT_TRUE(refused.bad_input);
  EXPECT_NE(refused.message.find("--contact-length"), std::string::npos) << refused.message;
  const auto r = fc::fit_kappa({c}, fit_options());
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(r.kappa, 2.5, recovery_tol * 2.5);
}

// 5 % noise, about 10 % of the points tripled. A robust loss must bring the
// fit back within 2 % of the fit of the same data without outliers, where
// plain least squares is pulled much further away.
TEST(KappaFit, RobustLossDownweightsOutliers) {
  constexpr double robust_tol = 0.02;  // from the brief
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    auto s = synth(0.05, seed);
    s.points = 60;
    s.write_std = false;
    const auto clean = fc::synth_force_curve(s);
    s.outlier_fraction = 0.1;
    const auto dirty = fc::synth_force_curve(s);
    int n_out = 0;
    for (std::size_t i = 0; i < clean.size(); ++i) n_out += dirty.force_n[i] != clean.force_n[i];
    ASSERT_GE(n_out, 2) << "seed " << seed << " draws too few outliers for the test";
    const auto ref = fc::fit_kappa({clean}, fit_options());
    ASSERT_TRUE(ref.success);
    const auto plain = fc::fit_kappa({dirty}, fit_options());
    ASSERT_TRUE(plain.success);
    EXPECT_GT(std::abs(plain.kappa / ref.kappa - 1.0), robust_tol) << "seed " << seed;
    for (auto loss : {fc::LossKind::huber, fc::LossKind::cauchy}) {
      auto o = fit_options();
      o.loss = loss;
      const auto r = fc::fit_kappa({dirty}, o);
      ASSERT_TRUE(r.success) << r.message;
      EXPECT_NEAR(r.kappa / ref.kappa, 1.0, robust_tol)
          << "seed " << seed << " loss " << fc::to_string(loss) << " outliers " << n_out;
      EXPECT_GT(r.loss_scale, 0.0);
    }
  }
}

TEST(KappaFit, FittingModulusFromOneLawIsRefused) {
  auto s = synth(0.05, 1);
  const auto c45 = [&] {
    auto t = s;
    t.angle_rad = pi / 4;
    return fc::synth_force_curve(t);
  }();
  auto o = fit_options();
  o.fit_modulus = true;
  // Two angles do not help: Eq. 21 is w(theta) F_min, still kappa * E_c.
  const auto r = fc::fit_kappa({fc::synth_force_curve(s), c45}, o);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.bad_input);
  EXPECT_NE(r.message.find("product"), std::string::npos) << r.message;
}

TEST(KappaFit, HemisphereCurveSeparatesKappaAndModulus) {
  auto s = synth(0.0, 1);
  s.modulus_factor = 1.2;  // true E_c = 1.2 * the nominal modulus given to the fit
  const auto crossed = fc::synth_force_curve(s);
  s.law = fc::CurveLaw::hemisphere_hemisphere;
  const auto sphere = fc::synth_force_curve(s);
  auto o = fit_options();
  o.fit_modulus = true;
  const auto r = fc::fit_kappa({crossed, sphere}, o);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(r.kappa, 2.5, recovery_tol * 2.5);
  EXPECT_NEAR(r.youngs, 1.2 * 6.35e6, recovery_tol * 1.2 * 6.35e6);
  ASSERT_TRUE(r.correlation.has_value());
  // kappa = (kappa E)/E: with E pinned by Eq. 16, kappa and E are anti-correlated.
  // Noisy data give a finite, negative correlation.
  auto sn = synth(0.05, 2);
  sn.modulus_factor = 1.2;
  const auto cn = fc::synth_force_curve(sn);
  sn.law = fc::CurveLaw::hemisphere_hemisphere;
  sn.seed = 3;
  const auto hn = fc::synth_force_curve(sn);
  const auto rn = fc::fit_kappa({cn, hn}, o);
  ASSERT_TRUE(rn.success) << rn.message;
  ASSERT_TRUE(rn.correlation.has_value());
  EXPECT_LT(*rn.correlation, 0.0);
  EXPECT_GT(*rn.correlation, -1.0);
  EXPECT_GT(rn.youngs_std, 0.0);
  EXPECT_LE(std::abs(rn.kappa - 2.5), kKappaStdErrors * rn.kappa_std);
}

TEST(KappaFit, RejectsBadCurves) {
  auto c = fc::synth_force_curve(synth(0.0, 1));
  c.source = "f.csv";
  auto neg = c;
  neg.overlap_m[3] = -1e-4;
  const auto r = fc::fit_kappa({neg}, fit_options());
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.bad_input);
  EXPECT_NE(r.message.find("f.csv:4: overlap_m"), std::string::npos) << r.message;
  auto zero = c;
  for (double& f : zero.force_n) f = 0.0;
  EXPECT_NE(fc::fit_kappa({zero}, fit_options()).message.find("all force_N values are zero"),
            std::string::npos);
  auto one = c;
  one.overlap_m.resize(1);
  one.force_n.resize(1);
  one.lines.resize(1);
  EXPECT_NE(fc::fit_kappa({one}, fit_options()).message.find("more points than parameters"),
            std::string::npos);
}
