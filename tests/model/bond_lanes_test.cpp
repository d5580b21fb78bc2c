// The bond update in SIMD lanes (dem/src/model/bond_lanes.hpp, Eqs. 3-10):
// 4 lanes must give bitwise the bits of the 1-lane update_bond() for every
// lane, whatever the mix of branches within a block (zero angular velocity,
// zero stored vectors, large rotations that take the exact-spin and cos/sin
// fix-ups, the magnitude restore, a collapsed stored vector), and the engine
// (blocks of 4 + remainder, 1 or 2 threads) must reproduce update_bond()
// followed by the per-fiber gather bit for bit. A reference one-bond Eigen
// code (the former one, with the half-step frame of issue 16 written with
// Eigen's quaternions) checks the physics (equal to round-off).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "model/bond_lanes.hpp"  // library-internal header (dem/src)
#include "fiberdem/model/bond.hpp"
#include "fiberdem/simulation.hpp"
#include "test_fiber.hpp"
#include "tolerances.hpp"

namespace fiberdem {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}
bool same_bits(const BondState& a, const BondState& b) {
  return same_bits(a.shear_force, b.shear_force) && same_bits(a.twist_moment, b.twist_moment) &&
         same_bits(a.bend_moment, b.bend_moment) && same_bits(a.axis, b.axis);
}
bool same_bits(const BondLoad& a, const BondLoad& b) {
  return same_bits(a.force_j, b.force_j) && same_bits(a.moment_i, b.moment_i) &&
         same_bits(a.moment_j, b.moment_j);
}

// The one-bond Eigen implementation before the lane version (reference for
// the physics only; operation order differs, so round-off may differ).
Vec3 legacy_carry(const Vec3& u, const Vec3& k, double inv_1pc, const Vec3& n, double cs,
                  double sn) {
  const double mag2 = u.squaredNorm();
  if (mag2 == 0.0) return u;
  const Vec3 ku = k.cross(u);
  Vec3 r = u + ku + inv_1pc * k.cross(ku);
  r = cs * r + sn * n.cross(r);
  r = r - r.dot(n) * n;
  const double r2 = r.squaredNorm();
  if (!(r2 > 0.0)) return Vec3::Zero();
  if (std::abs(r2 / mag2 - 1.0) < 1e-12) return r;
  return r * std::sqrt(mag2 / r2);
}
// The physics written again with Eigen's quaternions (reference; operation
// order differs, so round-off may differ): the frame rotation R = T(n, spin)
// S(axis -> n) of the stored vectors as before, and since issue 16 the
// increments made in the half-step frame (R^(1/2) by slerp, its axis
// R^(1/2) axis), with the relative velocity at the mid-step chord and the
// Cayley rate of the node spin, then carried by R^(1/2).
BondLoad legacy_update_bond(const BondParams& p, const BondKinematics& k, BondState& s,
                            double dt) {
  const Vec3 d = k.xj - k.xi;
  const double len = d.norm();
  const Vec3 n = d / len;
  const Vec3 half = 0.5 * d;
  const Vec3 wm = 0.5 * (k.wi + k.wj);
  const double w2 = wm.squaredNorm();
  double spin = 0.0, cayley = 1.0;
  if (w2 > 0.0) {
    const double wn_dt = wm.dot(n) * dt;
    const double phi2 = w2 * dt * dt;
    const double phi = std::sqrt(phi2);
    if (phi2 < 1e-4) {
      spin = wn_dt * (1.0 + (phi2 - wn_dt * wn_dt) / 12.0);
    } else {
      spin = 2.0 * std::atan(std::tan(0.5 * phi) * (wn_dt / phi));
    }
    cayley = std::tan(0.5 * phi) / (0.5 * phi);
  }
  double cs, sn;
  if (std::abs(spin) < 1e-2) {
    const double s2 = spin * spin;
    cs = 1.0 - s2 * (0.5 - s2 / 24.0);
    sn = spin * (1.0 - s2 * (1.0 / 6.0 - s2 / 120.0));
  } else {
    cs = std::cos(spin);
    sn = std::sin(spin);
  }
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(spin, n)) *
                               Eigen::Quaterniond::FromTwoVectors(s.axis, n);
  const Eigen::Quaterniond qh = Eigen::Quaterniond::Identity().slerp(0.5, q);
  const Vec3 nh = qh * s.axis;
  const Vec3 kk = s.axis.cross(n);
  const double inv_1pc = 1.0 / (1.0 + s.axis.dot(n));
  s.shear_force = legacy_carry(s.shear_force, kk, inv_1pc, n, cs, sn);
  s.bend_moment = legacy_carry(s.bend_moment, kk, inv_1pc, n, cs, sn);
  s.axis = n;
  const Vec3 d_mid = d - 0.5 * dt * (k.vj - k.vi);  // (d(t) + d(t - dt)) / 2
  const Vec3 v_rel = k.vj - k.vi - cayley * (k.wi + k.wj).cross(0.5 * d_mid);
  const double v_n = v_rel.dot(n);
  const Vec3 v_t = v_rel - v_n * n;
  const Vec3 w_rel = k.wj - k.wi;
  const double twist_rate = w_rel.dot(n);
  const Vec3 bend_rate = w_rel - twist_rate * n;
  s.shear_force -= p.kt * dt * (qh * (v_rel - v_rel.dot(nh) * nh));
  s.twist_moment -= p.ktwist * dt * w_rel.dot(nh);
  s.bend_moment -= p.kbend * dt * (qh * (w_rel - w_rel.dot(nh) * nh));
  s.shear_force -= s.shear_force.dot(n) * n;
  s.bend_moment -= s.bend_moment.dot(n) * n;
  const Vec3 force_j =
      (-p.kn * (len - p.rest_length) - p.cn * v_n) * n + s.shear_force - p.ct * v_t;
  const Vec3 bond_moment_j =
      (s.twist_moment - p.ctwist * twist_rate) * n + s.bend_moment - p.cbend * bend_rate;
  const Vec3 lever = (-half).cross(force_j);
  return {force_j, lever - bond_moment_j, lever + bond_moment_j};
}

// Kinds of lanes, chosen independently per lane so blocks mix them.
enum Kind {
  kQuiet,          // small rotation rates: the common path
  kZeroW,          // w_i = w_j = 0 (spin exactly 0)
  kZeroStored,     // zero shear and bend vectors
  kLargeRotation,  // |w| dt ~ 0.05-0.3: exact spin + cos/sin fix-ups
  kSkewStored,     // stored vectors not perpendicular to the axis: magnitude restore
  kCollapsed,      // stored vector along the (unchanged) axis: |r|^2 = 0 -> zero
  kKinds
};

struct Case {
  BondParams p;
  BondKinematics k;
  BondState s;
  Kind kind;
};

class CaseMaker {
 public:
  explicit CaseMaker(unsigned seed) : rng_(seed) {}
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  Vec3 vec(double scale) { return scale * Vec3(uni(-1, 1), uni(-1, 1), uni(-1, 1)); }
  Vec3 unit() {
    Vec3 v;
    do v = vec(1.0);
    while (v.squaredNorm() < 1e-2 || v.squaredNorm() > 1.0);
    return v.normalized();
  }
  Vec3 perp(const Vec3& a, double scale) {
    const Vec3 v = vec(scale);
    return v - v.dot(a) * a;
  }

  Case make(Kind kind, double dt) {
    Case c;
    c.kind = kind;
    const double r = uni(0.5e-3, 2e-3), lb = uni(3e-3, 8e-3);
    c.p = make_bond_params(uni(1e6, 1e9), 0.3, r, lb, uni(0.0, 0.5), uni(1e-6, 1e-4),
                           uni(1e-12, 1e-9));
    Vec3 dir = unit();
    if (kind == kCollapsed) dir = Vec3::UnitX();
    c.k.xi = vec(0.05);
    c.k.xj = c.k.xi + lb * (1.0 + uni(-1e-3, 1e-3)) * dir;
    if (kind == kCollapsed) c.k.xj = c.k.xi + Vec3(lb, 0.0, 0.0);
    c.k.vi = vec(0.5);
    c.k.vj = vec(0.5);
    const double wmax = kind == kLargeRotation ? uni(0.05, 0.3) / dt : uni(0.0, 1e-3) / dt;
    c.k.wi = vec(wmax);
    c.k.wj = c.k.wi + vec(0.05 * wmax);
    if (kind == kZeroW || kind == kCollapsed) c.k.wi = c.k.wj = Vec3::Zero();
    // Old axis: the new one turned by up to ~1e-3 rad (exactly it for kCollapsed).
    c.s.axis = kind == kCollapsed ? dir : (dir + vec(1e-3)).normalized();
    const double f = uni(1e-6, 1e-2), m = uni(1e-8, 1e-5);
    c.s.shear_force = perp(c.s.axis, f);
    c.s.bend_moment = perp(c.s.axis, m);
    c.s.twist_moment = uni(-m, m);
    if (kind == kZeroStored) c.s.shear_force = c.s.bend_moment = Vec3::Zero();
    if (kind == kSkewStored) {
      c.s.shear_force += uni(0.1, 1.0) * f * c.s.axis;
      c.s.bend_moment += uni(0.1, 1.0) * m * c.s.axis;
    }
    if (kind == kCollapsed) {
      c.s.shear_force = Vec3(f, 0.0, 0.0);
      c.s.bend_moment = Vec3(-m, 0.0, 0.0);
    }
    return c;
  }

 private:
  std::mt19937_64 rng_;
};

// Run cases[0..3] through the 4-lane code and each through update_bond();
// expect identical bits.
void expect_block_matches(const std::array<Case, 4>& cases, double dt, int trial) {
  std::array<BondState, 4> s4;
  std::array<BondLoad, 4> out4;
  bond_lanes::BondLaneRefs<4> ref;
  for (std::size_t l = 0; l < 4; ++l) {
    s4[l] = cases[l].s;
    ref.p[l] = &cases[l].p;
    ref.xi[l] = &cases[l].k.xi;
    ref.xj[l] = &cases[l].k.xj;
    ref.vi[l] = &cases[l].k.vi;
    ref.vj[l] = &cases[l].k.vj;
    ref.wi[l] = &cases[l].k.wi;
    ref.wj[l] = &cases[l].k.wj;
    ref.s[l] = &s4[l];
    ref.out[l] = &out4[l];
  }
  bond_lanes::update_bonds_lanes<4>(ref, dt);
  for (std::size_t l = 0; l < 4; ++l) {
    BondState s1 = cases[l].s;
    const BondLoad out1 = update_bond(cases[l].p, cases[l].k, s1, dt);
    EXPECT_TRUE(same_bits(s1, s4[l])) << "trial " << trial << " lane " << l << " kind "
                                      << cases[l].kind;
    EXPECT_TRUE(same_bits(out1, out4[l])) << "trial " << trial << " lane " << l << " kind "
                                          << cases[l].kind;
  }
}

TEST(BondLanes, FourLanesMatchOneLaneBitwiseForMixedBlocks) {
  constexpr double dt = 1e-5;
  CaseMaker mk(20240611u);
  std::array<int, kKinds> lanes_of_kind{};
  int mixed_fixup_blocks = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    std::array<Case, 4> cases;
    int large = 0;
    for (std::size_t l = 0; l < 4; ++l) {
      // One block in four is all-quiet (the common path alone).
      const auto kind = trial % 4 == 0 ? kQuiet : static_cast<Kind>(mk.uni(0.0, static_cast<double>(kKinds) - 1e-9));
      cases[l] = mk.make(kind, dt);
      ++lanes_of_kind[static_cast<std::size_t>(kind)];
      large += kind == kLargeRotation;
    }
    mixed_fixup_blocks += large > 0 && large < 4;
    expect_block_matches(cases, dt, trial);
    if (HasFailure()) return;  // one report is enough
  }
  for (int kind = 0; kind < kKinds; ++kind)
    EXPECT_GT(lanes_of_kind[static_cast<std::size_t>(kind)], 100) << "kind " << kind;
  EXPECT_GT(mixed_fixup_blocks, 500);
}

TEST(BondLanes, SameLaneKindInAllLanesAndRepeatedSteps) {
  // Whole blocks of one kind, stepped repeatedly (the state evolves through
  // the carried vectors), every lane against its own 1-lane history.
  constexpr double dt = 1e-5;
  CaseMaker mk(7u);
  for (int kind = 0; kind < kKinds; ++kind) {
    std::array<Case, 4> cases;
    for (auto& c : cases) c = mk.make(static_cast<Kind>(kind), dt);
    for (int step = 0; step < 50; ++step) {
      expect_block_matches(cases, dt, 1000 * kind + step);
      if (HasFailure()) return;
      for (auto& c : cases) {
        (void)update_bond(c.p, c.k, c.s, dt);
        c.k.xj += 1e-6 * (c.k.vj - c.k.vi);  // move a little
      }
    }
  }
}

TEST(BondLanes, ZeroRateAndSpinHandling) {
  // w = 0 gives no spin: a stored vector perpendicular to an unchanged axis
  // is carried unchanged to round-off, and a vector along the unchanged axis
  // collapses to exactly zero (the !(r2 > 0) branch).
  CaseMaker mk(3u);
  Case c = mk.make(kCollapsed, 1e-5);
  c.k.vi = c.k.vj = Vec3::Zero();
  BondState s = c.s;
  (void)update_bond(c.p, c.k, s, 1e-5);
  EXPECT_EQ(s.shear_force, Vec3::Zero());
  EXPECT_EQ(s.bend_moment, Vec3::Zero());
  EXPECT_EQ(s.axis, Vec3::UnitX());
}

TEST(BondLanes, SamePhysicsAsFormerEigenCodeToRoundOff) {
  constexpr double dt = 1e-5;
  CaseMaker mk(99u);
  for (int trial = 0; trial < 20000; ++trial) {
    const Case c = mk.make(static_cast<Kind>(trial % kKinds), dt);
    BondState s_new = c.s, s_old = c.s;
    const BondLoad a = update_bond(c.p, c.k, s_new, dt);
    const BondLoad b = legacy_update_bond(c.p, c.k, s_old, dt);
    const auto close = [](const Vec3& x, const Vec3& y, double scale) {
      return (x - y).norm() <= 1e-11 * scale;
    };
    const double fs = std::max(a.force_j.norm(), 1e-300);
    const double ms = std::max(std::max(a.moment_i.norm(), a.moment_j.norm()), 1e-300);
    EXPECT_TRUE(close(a.force_j, b.force_j, fs)) << trial << " kind " << c.kind;
    EXPECT_TRUE(close(a.moment_i, b.moment_i, ms)) << trial;
    EXPECT_TRUE(close(a.moment_j, b.moment_j, ms)) << trial;
    EXPECT_TRUE(close(s_new.shear_force, s_old.shear_force, std::max(s_new.shear_force.norm(), 1e-300)));
    EXPECT_TRUE(close(s_new.bend_moment, s_old.bend_moment, std::max(s_new.bend_moment.norm(), 1e-300)));
    // The same formulas in another order: round-off.
    EXPECT_NEAR(s_new.twist_moment, s_old.twist_moment,
                test::kRelRoundOff * std::abs(s_old.twist_moment));
    EXPECT_TRUE(close(s_new.axis, s_old.axis, 1.0));
    if (HasFailure()) return;
  }
}

// Engine: blocks of 4 consecutive bonds (across fiber boundaries) plus a
// remainder; loads gathered per fiber. Must equal update_bond() per bond and
// the same gather, bit for bit, for 1 and 2 threads.
Scene engine_scene(int fibers) {
  Scene sc = test::paper_fiber_scene(5, 1e-5);
  sc.fibers.clear();
  const int counts[] = {2, 3, 5, 6, 7, 11, 4};
  for (int f = 0; f < fibers; ++f) {
    FiberSpec fs;
    fs.nodes = counts[f % 7];
    fs.start = Eigen::Vector3d(0.0, 0.01 * f, 0.0);
    fs.direction = Eigen::Vector3d(1.0, 0.1 * (f % 3), 0.0).normalized();
    sc.fibers.push_back(fs);
  }
  return sc;
}

struct EngineResult {
  std::vector<Vec3> f, m;
  std::vector<BondState> s;
};

EngineResult run_engine(int fibers, int threads, bool reference) {
  Simulation sim(engine_scene(fibers));
  sim.set_threads(threads);
  CaseMaker mk(12345u);
  auto& nd = sim.nodes();
  const double dt = sim.dt();
  for (std::size_t i = 0; i < nd.size(); ++i) {
    nd.x[i] += mk.vec(1e-5);
    nd.v[i] = mk.vec(0.5);
    const int kind = static_cast<int>(i % 5);
    nd.w[i] = kind == 0 ? Vec3::Zero() : kind == 1 ? mk.vec(0.2 / dt) : mk.vec(1e-3 / dt);
  }
  auto& st = sim.bond_states();
  for (std::size_t b = 0; b < st.size(); ++b) {
    const std::uint32_t i = sim.bond_node0(b);
    const Vec3 n = (nd.x[i + 1] - nd.x[i]).normalized();
    st[b].axis = (n + mk.vec(1e-3)).normalized();
    st[b].shear_force = b % 6 == 0 ? Vec3::Zero() : mk.perp(st[b].axis, 1e-3);
    st[b].bend_moment = b % 7 == 0 ? Vec3::Zero() : mk.perp(st[b].axis, 1e-6);
    if (b % 5 == 3) st[b].shear_force += 1e-4 * st[b].axis;  // magnitude restore
    st[b].twist_moment = mk.uni(-1e-6, 1e-6);
  }
  EngineResult r;
  if (!reference) {
    sim.recompute_forces();
    r.f = nd.f;
    r.m = nd.m;
    r.s = st;
    return r;
  }
  r.f.assign(nd.size(), Vec3::Zero());
  r.m.assign(nd.size(), Vec3::Zero());
  r.s = st;
  std::vector<BondLoad> loads(st.size());
  for (std::size_t b = 0; b < st.size(); ++b) {
    const std::uint32_t i = sim.bond_node0(b);
    const BondKinematics k{nd.x[i], nd.x[i + 1], nd.v[i], nd.v[i + 1], nd.w[i], nd.w[i + 1]};
    loads[b] = update_bond(sim.params_of_bond(b), k, r.s[b], dt);
  }
  for (const auto& fr : sim.fibers()) {
    for (std::uint32_t k = 0; k + 1 < fr.nodes; ++k) {
      const auto& l = loads[fr.first_bond + k];
      const std::uint32_t i = fr.first_node + k;
      r.f[i] -= l.force_j;
      r.m[i] += l.moment_i;
      r.f[i + 1] += l.force_j;
      r.m[i + 1] += l.moment_j;
    }
  }
  return r;
}

void expect_same(const EngineResult& a, const EngineResult& b, const char* what) {
  ASSERT_EQ(a.f.size(), b.f.size());
  ASSERT_EQ(a.s.size(), b.s.size());
  for (std::size_t i = 0; i < a.f.size(); ++i) {
    ASSERT_TRUE(same_bits(a.f[i], b.f[i])) << what << " node " << i;
    ASSERT_TRUE(same_bits(a.m[i], b.m[i])) << what << " node " << i;
  }
  for (std::size_t i = 0; i < a.s.size(); ++i)
    ASSERT_TRUE(same_bits(a.s[i], b.s[i])) << what << " bond " << i;
}

TEST(BondLanes, EngineBlocksAndRemainderMatchScalarForOneAndTwoThreads) {
  // 7 fibers: 1+2+4+5+6+10+3 = 31 bonds (7 blocks + remainder 3); 1000
  // fibers: 4430 bonds, above the engine's parallel threshold of 4096
  // (remainder 2). Blocks straddle fiber boundaries.
  for (const int fibers : {7, 1000}) {
    const EngineResult ref = run_engine(fibers, 1, true);
    ASSERT_NE(ref.s.size() % 4, 0u);
    expect_same(run_engine(fibers, 1, false), ref, "1 thread");
    expect_same(run_engine(fibers, 2, false), ref, "2 threads");
  }
}

}  // namespace
}  // namespace fiberdem
