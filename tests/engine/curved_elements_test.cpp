// Curved elements (contact.element_shape = "curved", issue 17 item 3;
// docs/model.md "Curved elements"): the arc's load mapping is the dual of its
// velocity, the arc is the circle a pure moment bends the fiber into, the
// dense pour stays bitwise independent of the thread count, and a closed
// undamped crossing keeps its energy.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>

#include "engine/contact_engine.hpp"
#include "engine/elements.hpp"
#include "fiberdem/contact_records.hpp"
#include "engine_scenes.hpp"

namespace fiberdem {
namespace {

using test::SceneBuilder;

// Node power of the arc's couple against F . v(point): products of O(1)
// forces and O(10) rad/s spins, 1e-12 relative plus a 1e-3 W floor scale.
constexpr double kPowerRoundOff = 1e-12;
constexpr double kPowerFloor = 1e-3;
// The settled cantilever's arc bows l^2 / (8 R) off the chord (R = E I / M):
// 1 % (the static state after 1.5 s, the arc's own small-angle form), and
// points away from the centre of curvature to within cos = 0.99.
constexpr double kSagittaTolerance = 0.01;
constexpr double kMinBowAlignment = 0.99;
// Two fibers meeting and parting, undamped: the energy may rise by at most
// 0.2 % of E0 at its peak and must return to within 0.2 %.
constexpr double kEnergyExcursion = 2e-3;
// A contact record's point against the middle of the arcs' overlap, m
// (measured 2026-12-22: median 0.026 um, 90th percentile 1.2 um, from the
// arcs' second-order terms; the law's own point: 16 um and 95 um).
constexpr double kRecordMedianAsymmetry = 0.5e-6;
constexpr double kRecordP90Asymmetry = 5e-6;

using Eigen::Vector3d;

// Power of the couple (+C on n0, -C on n1) equals F . (offset velocity): the
// virtual-work pair of ElementArc, for random arcs, forces, spins and s.
TEST(CurvedElements, CoupleIsTheDualOfTheOffsetVelocity) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto rv = [&] { return Vector3d(u(rng), u(rng), u(rng)); };
  for (int k = 0; k < 100; ++k) {
    ElementArc arc;
    arc.tangent = rv().normalized();
    arc.bend = 0.3 * rv();
    arc.length = 5e-3 * (1.5 + u(rng));
    const double s = 0.5 * (1.0 + u(rng));
    const Vector3d f = rv(), w0 = 10 * rv(), w1 = 10 * rv();
    const Vector3d c = arc.couple(s, f);
    const double power_nodes = c.dot(w0) - c.dot(w1);
    const double power_point = f.dot(arc.offset_velocity(s, w0, w1));
    EXPECT_NEAR(power_nodes, power_point, kPowerRoundOff * (std::abs(power_point) + kPowerFloor));
  }
}

// A cantilever bent by a tip moment M is a circle of radius EI / M (Euler-
// Bernoulli, exact for a uniform moment). Each element's arc must bow off
// its chord as the circle does: l^2 / (8 R) at mid-element, on the side away
// from the centre of curvature.
TEST(CurvedElements, ArcOfAPureMomentIsTheCircle) {
  const Material m = test::paper_material();
  const FiberSpec f = test::straight_fiber(Vector3d::Zero(), Vector3d::UnitX(), 7, 0.06, 1.2e-3);
  const double ei = m.bond_youngs * std::numbers::pi * std::pow(f.radius, 4) / 4;
  const double radius = 0.5;  // R = EI / M: bend angle L / R = 0.12 rad
  NodeLoad ld;
  ld.fiber = 0;
  ld.node = -1;
  ld.moment = Vector3d(0, 0, ei / radius);  // bends towards +y
  ld.ramp_time = 0.05;
  SceneBuilder sb;
  sb.material(m).fiber(f).fix(FixedNode{0, 0, true, true}).load(ld).dt_fraction(0.3);
  sb.scene().contact.curved_elements = true;
  sb.scene().global_damping = 400.0;
  const Scene s = sb.build();
  Simulation sim(s);
  const auto steps = static_cast<int>(1.5 / s.dt);
  for (int k = 0; k < steps; ++k) sim.step();
  const auto& nd = sim.nodes();
  const Vector3d centre = nd.x[0] + Vector3d(0, radius, 0);  // the clamped end's tangent is x
  for (std::size_t e = 0; e + 1 < nd.x.size(); ++e) {
    ElementArc arc;
    const Vector3d d = nd.x[e + 1] - nd.x[e];
    arc.length = d.norm();
    arc.tangent = d / arc.length;
    arc.bend = (-1.0 / sim.params_of_bond(e).kbend) * sim.bond_states()[e].bend_moment;
    // The arc bows l^2 / (8 R) off the chord (R = EI / M, the closed form),
    // away from the centre of curvature (towards -y for a moment along +z).
    const double sagitta = arc.length * arc.length / (8 * radius);
    const Vector3d off = arc.offset(0.5);
    EXPECT_NEAR(off.norm(), sagitta, kSagittaTolerance * sagitta) << "element " << e;
    EXPECT_LT(off.dot(centre - 0.5 * (nd.x[e] + nd.x[e + 1])), 0.0) << "element " << e;
    EXPECT_GT(off.normalized().dot(-Vector3d::UnitY()), kMinBowAlignment) << "element " << e;
  }
}

struct Outcome {
  NodeArrays nodes;
  int contacts = 0;
};

Outcome pour(const Scene& scene, int threads, int steps) {
  omp_set_num_threads(threads);
  Simulation sim(scene);
  sim.set_threads(threads);
  for (int k = 0; k < steps; ++k) sim.step();
  Outcome o;
  o.nodes = sim.nodes();
  o.contacts = sim.contacts()->stats().fiber_fiber;
  omp_set_num_threads(1);
  return o;
}

template <class V>
bool same_bytes(const V& a, const V& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), a.size() * sizeof(typename V::value_type)) == 0;
}

TEST(CurvedElements, DensePourIsBitwiseIdenticalOnOneAndTwoThreads) {
  Scene scene = test::pour_scene(250);
  scene.contact.skin = 1e-3;
  scene.contact.curved_elements = true;
  const Outcome one = pour(scene, 1, 2500);
  const Outcome two = pour(scene, 2, 2500);
  ASSERT_GT(one.contacts, 100);
  for (const auto& x : one.nodes.x) ASSERT_TRUE(x.allFinite()) << "the pour blew up";
  EXPECT_EQ(one.contacts, two.contacts);
  EXPECT_TRUE(same_bytes(one.nodes.x, two.nodes.x));
  EXPECT_TRUE(same_bytes(one.nodes.v, two.nodes.v));
  EXPECT_TRUE(same_bytes(one.nodes.w, two.nodes.w));
}

TEST(CurvedElements, PairSkippingIsExactForBendsBeyondTheSearchAllowance) {
  // The pair skip test bounds each arc by its own largest offset of the
  // step (FiberPairContacts::update_arcs), not by the l_b / 16 (a 0.5 rad
  // bend) the candidate search allows each element:
  // bonds 100x softer bend elements far past it (with the old global bound,
  // l_b / 16 per element, this run ended with 130 contacts against 154
  // evaluating every pair; 10x softer, to 1.4 rad, it happened to agree), and skipping must still change no bit of the
  // run (against the same run evaluating every candidate), and must skip.
  Scene scene = test::pour_scene(60);
  scene.materials[0].bond_youngs *= 0.01;
  scene.contact.curved_elements = true;
  Simulation a(scene), b(scene);
  b.contacts()->set_pair_skipping(false);
  const ElementTable& el = a.contacts()->elements();
  double max_bend = 0.0;  // rad, |M| / K_bend over every element and step
  for (int k = 0; k < 2500; ++k) {
    a.step();
    b.step();
    for (std::size_t e = 0; e < el.size(); ++e)
      max_bend = std::max(max_bend, el.elems[e].bend_flex * a.bond_states()[e].bend_moment.norm());
  }
  RecordProperty("max_bend_rad", std::to_string(max_bend));
  EXPECT_GT(max_bend, 0.5) << "the bends stay within the search's allowance: the test shows nothing";
  EXPECT_EQ(b.contacts()->skipped_pairs(), 0);
  EXPECT_GT(a.contacts()->skipped_pairs(), a.contacts()->evaluated_pairs() / 10);
  EXPECT_EQ(a.contacts()->stats().fiber_fiber, b.contacts()->stats().fiber_fiber);
  EXPECT_TRUE(same_bytes(a.nodes().x, b.nodes().x));
  EXPECT_TRUE(same_bytes(a.nodes().v, b.nodes().v));
  EXPECT_TRUE(same_bytes(a.nodes().w, b.nodes().w));
}

// Two free fibers crossing at 60 degrees collide mid-element at 0.3 m/s,
// undamped and frictionless: kinetic + bond + contact energy (the law's
// integral plus the local compliance's 0.5 C f^2) must come back to its
// start after the bounce, and never rise above it by more than the Verlet
// error during contact.
TEST(CurvedElements, UndampedCrossingKeepsItsEnergy) {
  for (const bool curved : {false, true}) {
    const double c60 = 0.5, s60 = std::sqrt(3.0) / 2, r = 1.2e-3;
    FiberSpec b = test::straight_fiber(Vector3d(-0.03 * c60, -0.03 * s60, 2 * r + 0.2e-3),
                                       Vector3d(c60, s60, 0), 6, 0.06, r);
    b.velocity = Vector3d(0, 0, -0.3);
    SceneBuilder sb;
    sb.fiber_contacts()
        .straight_fiber(Vector3d(-0.03, 0, 0), Vector3d::UnitX(), 6, 0.06, r)
        .fiber(b)
        .dt_fraction(0.2);
    sb.scene().contact.mu_ff = 0.0;
    sb.scene().contact.curved_elements = curved;
    const Scene s = sb.build();
    Simulation sim(s);
    const auto energy = [&] {
      const auto e = sim.energies();
      return e.kinetic() + e.bond_elastic + e.contact_elastic;
    };
    const double e0 = energy();
    double peak = e0;
    bool touched = false;
    const auto steps = static_cast<int>(0.01 / s.dt);
    for (int k = 0; k < steps; ++k) {
      sim.step();
      const double e = energy();
      peak = std::max(peak, e);
      touched = touched || sim.contacts()->stats().fiber_fiber > 0;
    }
    ASSERT_TRUE(touched) << "the fibers never met";
    EXPECT_EQ(sim.contacts()->stats().fiber_fiber, 0) << "still in contact at the end";
    RecordProperty(curved ? "curved_gain" : "straight_gain", std::to_string((peak - e0) / e0));
    EXPECT_LT((peak - e0) / e0, kEnergyExcursion) << (curved ? "curved" : "straight");
    EXPECT_NEAR(energy(), e0, kEnergyExcursion * e0) << (curved ? "curved" : "straight");
  }
}


// The contact records (fiberdem/contact_records.hpp: contact_forces.csv, the
// contacts VTK series, Python) of curved elements: each fiber pair's point is
// in the middle of the two arcs' overlap along the normal, as for straight
// elements (contact_geometry.hpp): as far inside a's surface as inside b's.
// The distance to each arc is its closest approach over the whole element,
// found by sampling the arcs of the step (ElementArc, the circle of
// ArcOfAPureMomentIsTheCircle). The records used to recompute the chords'
// geometry: the point then sat on the chords, and a pair whose chords did
// not touch was NaN (228 of 840 records in a quick curved pour); the point
// the law uses is off the middle by half the difference of the two arcs'
// largest offsets (measured: median asymmetry 16 um, 90th percentile 95 um).
TEST(CurvedElements, ContactRecordsLieInTheMiddleOfTheArcsOverlap) {
  Scene scene = test::pour_scene(60);
  scene.contact.curved_elements = true;
  Simulation sim(scene);
  for (int k = 0; k < 2500; ++k) sim.step();
  const ElementTable& el = sim.contacts()->elements();
  const auto& arcs = sim.contacts()->element_arcs();
  const auto& nd = sim.nodes();
  const auto arc_distance = [&](std::size_t e, const Vector3d& p) {
    const ContactElement& ec = el.elems[e];
    const Vector3d d = nd.x[ec.n1] - nd.x[ec.n0];
    double best = std::numeric_limits<double>::infinity();
    constexpr int kSamples = 20000;  // 0.3 um apart on a 6 mm element
    for (int q = 0; q <= kSamples; ++q) {
      const double s = static_cast<double>(q) / kSamples;
      best = std::min(best, (p - (nd.x[ec.n0] + s * d + arcs[e].offset(s))).norm());
    }
    return best;
  };
  std::vector<double> asymmetry;  // |(depth inside a) - (depth inside b)|, m
  int uneven = 0;  // pairs whose arcs' largest offsets differ by > 10 um
  for (const ContactRecord& c : contact_records(sim)) {
    if (c.b < 0) continue;
    ASSERT_TRUE(c.point.allFinite() && c.normal.allFinite()) << "pair " << c.a << "-" << c.b;
    const auto a = static_cast<std::size_t>(c.a), b = static_cast<std::size_t>(c.b);
    const double depth_a = el.elems[a].radius - arc_distance(a, c.point);
    const double depth_b = el.elems[b].radius - arc_distance(b, c.point);
    asymmetry.push_back(std::abs(depth_a - depth_b));
    if (std::abs(arcs[a].max_offset() - arcs[b].max_offset()) > 10e-6) ++uneven;
  }
  ASSERT_GT(asymmetry.size(), 50u) << "too few contacts: the test shows nothing";
  EXPECT_GT(uneven, 20) << "the arcs hardly bow: the test shows nothing";
  std::sort(asymmetry.begin(), asymmetry.end());
  const double median = asymmetry[asymmetry.size() / 2];
  const double p90 = asymmetry[asymmetry.size() * 9 / 10];
  RecordProperty("median_asymmetry_m", std::to_string(median));
  RecordProperty("p90_asymmetry_m", std::to_string(p90));
  EXPECT_LT(median, kRecordMedianAsymmetry);
  EXPECT_LT(p90, kRecordP90Asymmetry);
}

}  // namespace
}  // namespace fiberdem
