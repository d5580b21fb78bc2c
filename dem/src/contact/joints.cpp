// Joint rule and kink blending (see joints.hpp for the rule and why it is
// continuous and counts once).
#include "contact/joints.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;

// Wall rule: closed-form parameters of a crossing exactly through a joint
// come out as 1 - eps on one element and eps on the next; within this
// tolerance a parameter counts as the end (6e-12 m on a 6 mm element).
constexpr double joint_parameter_tolerance = 1e-9;
// Fiber rule. Where the neighbour's contact is worth evaluating: a partner
// touching both elements of a kink at interior points has its closest point
// on X within about reach sin(kink) of J in 2D (a partner across the kink
// plane), more for a partner at a shallow angle theta to X: the band is
// reach * 2 sin(kink) / max(sin(theta), 0.05), at most half the element
// (checked by the kink sweeps of tests/contact/joints_test.cpp, overlaps
// to 0.3 r, angles from 20 degrees). A joint whose axes are parallel to
// sin <= 1e-9 is straight: then only within 1e-6 of the element length of J
// (round-off of the line-line closed form, ~1e-16 relative).
// The cheap test of C's closest point (resolve_side) decides only when the
// cosine of the angle between q - J and C's axis is beyond this.
constexpr double cheap_test_margin = 1e-9;
constexpr double kink_band_factor = 2.0;
constexpr double min_band_sin = 0.05;
constexpr double straight_sin = 1e-9;
constexpr double straight_band = 1e-6;
// Below this the two element normals of a wedge coincide (a straight
// joint): the wedge weight is 1/2 (both contacts are the same then).
constexpr double wedge_degenerate = 1e-12;

bool at_start(double u) { return u <= joint_parameter_tolerance; }
bool at_finish(double u) { return u >= 1.0 - joint_parameter_tolerance; }
bool interior(double u) { return !at_start(u) && !at_finish(u); }

// The other contact of a side and the weight of its geometry in the kept
// one (other: valid when has_other).
struct SideResult {
  bool keep = true;
  bool has_other = false;
  double w = 0.0;            // weight of the other's theta, L_c (both skewed) and normal
  bool merged = false;       // case (iv): one contact of the two
  double w_point = 0.0;      // (iv): weight of the other's point; overlap the larger
  double u_merged = 0.0;     // (iv): X's parameter of the merged point
  bool w_theta_off = false;  // (iv) with two different laws: X's theta and L_c stay
  ContactGeometry other;
};

// The joint J between X (this side's element, axis d_own) and its neighbour
// C (axis d_nb), both axes from node 0 to node 1.
struct Joint {
  Vector3d at;           // J
  Vector3d d_own, d_nb;  // element axes
  bool at_one;           // J is X's end 1 (C is X's next element)
  double sin2 = 0.0;     // squared sine of the kink angle
  bool folded = false;   // a kink of more than 90 degrees
  Joint(const Vector3d& j, const Vector3d& own, const Vector3d& nb, bool one)
      : at(j), d_own(own), d_nb(nb), at_one(one) {
    const double l2 = own.squaredNorm() * nb.squaredNorm();
    sin2 = l2 > 0.0 ? own.cross(nb).squaredNorm() / l2 : 0.0;
    folded = own.dot(nb) <= 0.0;
  }
};

// Whether an element whose contact point is the fraction `frac` of its
// length `len2` (squared) away from J, at acute angle theta to the partner,
// evaluates its neighbour's contact (`into`: the neighbour's axis pointing
// away from J): within the double region a kink can have (joints.hpp), and
// unless the whole partner lies behind the plane through J normal to the
// neighbour's axis; then the neighbour's closest point to every point of the
// partner is J (case ii, or no contact) and the element keeps with w = 0.
// No square root: the band test is squared.
bool looks_across(const Joint& jt, double frac, double len2, double theta, double reach,
                  const Vector3d& into, const Segment& partner) {
  if (!jt.folded && jt.sin2 <= straight_sin * straight_sin) return frac <= straight_band;
  if (frac > 0.5 + straight_band) return false;
  if (!jt.folded) {
    // frac len <= reach 2 sin(kink) / max(sin theta, 0.05); sin theta >=
    // 2 theta / pi on [0, pi/2] (a larger band, never a smaller one).
    const double m = std::max(2.0 / std::numbers::pi * theta, min_band_sin);
    const double lhs = (frac - straight_band) * m;
    if (lhs > 0.0 &&
        lhs * lhs * len2 > kink_band_factor * kink_band_factor * reach * reach * jt.sin2)
      return false;
  }
  return (partner.p0 - jt.at).dot(into) > 0.0 || (partner.p1 - jt.at).dot(into) > 0.0;
}

// One side of the rule. own: the contact of X with the partner; u: X's
// parameter of it; to_partner: +1 if own.normal points from this chain to
// the partner, -1 if from the partner into it; neighbour(out): C's contact
// with the partner (same argument order as C's own pair), false if none;
// param(): C's parameter.
template <class Probe, class ProbeParam, class Neighbour, class Param>
void resolve_side(const ContactGeometry& own, double u, const Joint& jt, double to_partner,
                  double reach, double parallel_angle, const Segment& partner, Probe&& probe,
                  ProbeParam&& probe_param, Neighbour&& neighbour, Param&& param, SideResult& r) {
  const bool own_at_j = jt.at_one ? u == 1.0 : u == 0.0;
  const double frac_own = jt.at_one ? 1.0 - u : u;
  const double len2_own = jt.d_own.squaredNorm();
  const Vector3d into_c = jt.at_one ? jt.d_nb : Vector3d(-jt.d_nb);
  if (!own_at_j && !looks_across(jt, frac_own, len2_own, own.theta, reach, into_c, partner)) return;
  if (!(len2_own > 0.0) || !(jt.d_nb.squaredNorm() > 0.0)) return;
  // A cheap first look: C's closest points to the partner decide "no
  // contact", (ii) and (iii) without C's contact geometry, unless C can be
  // a line contact (its parameter is then the middle of the overlap, not
  // the closest point): the angle of C to the partner is at least
  // theta_X - kink.
  // (asin x <= pi/2 x on [0, 1]: a bound on the kink angle without asin;
  // larger than the angle, so the probe is used a little less, never wrongly.)
  const double kink =
      jt.folded ? 0.5 * std::numbers::pi : 0.5 * std::numbers::pi * std::sqrt(jt.sin2);
  if (own.theta > parallel_angle + kink + 1e-9) {
    // Cheapest first: C's closest point to the partner is J itself exactly
    // when the partner's closest point q to J lies behind the plane through
    // J normal to C's axis ((q - J) . d_C <= 0: the squared distance is
    // convex in both parameters and does not fall into C from (J, q)). Then
    // C's contact is case (ii) for an interior X (X keeps, w = 0), or, for
    // X at J, case (i) (evaluated below) or none.
    const Vector3d pd = partner.p1 - partner.p0;
    const double pl2 = pd.squaredNorm();
    const double tq = pl2 > 0.0 ? std::clamp((jt.at - partner.p0).dot(pd) / pl2, 0.0, 1.0) : 0.0;
    const Vector3d q = partner.p0 + tq * pd;
    // Decided here only when the sign is clear of round-off (a partner
    // over J exactly gives +-1e-21 with opposite signs in X's and C's
    // views); otherwise by the exact evaluation below.
    const double side = (q - jt.at).dot(into_c);
    const double clear = cheap_test_margin * (q - jt.at).norm() * std::sqrt(jt.d_nb.squaredNorm());
    if (side < -clear) {
      if (!own_at_j) return;                                     // (ii)
      if (!((q - jt.at).squaredNorm() < reach * reach)) return;  // C does not touch
    } else if (side > clear && own_at_j) {  // (iii): C's closest point is inside C
      r.keep = false;
      return;
    }
    const ClosestPoints cp = probe();
    if (!(cp.distance < reach)) return;  // C does not touch the partner
    const double up = probe_param(cp);
    const bool probe_at_j = jt.at_one ? up == 0.0 : up == 1.0;
    if (!own_at_j && probe_at_j) return;  // (ii): X keeps, w = 0
    if (own_at_j && !probe_at_j) {        // (iii): X drops
      r.keep = false;
      return;
    }
  }
  r.has_other = neighbour(r.other);
  if (!r.has_other) return;
  const ContactGeometry& o = r.other;
  const double un = param(o);
  const bool nb_at_j = jt.at_one ? un == 0.0 : un == 1.0;
  const bool blendable =
      own.type == ContactType::cylinder_skewed && o.type == ContactType::cylinder_skewed;
  if (own_at_j && nb_at_j) {  // (i): the later element keeps
    r.keep = !jt.at_one;
    if (r.keep && blendable) {
      // Wedge of the outer side: the normal turns from normal-to-the-earlier
      // (C) to normal-to-the-later (X) element; w is C's share.
      const Vector3d n = to_partner * own.normal;
      const double a = n.dot(jt.d_nb) / jt.d_nb.norm();     // >= 0 in the wedge
      const double b = -n.dot(jt.d_own) / jt.d_own.norm();  // >= 0 in the wedge
      r.w = (a + b) > wedge_degenerate ? std::clamp(b / (a + b), 0.0, 1.0) : 0.5;
    }
  } else if (!own_at_j && nb_at_j) {  // (ii): C is the phantom of X
    r.keep = true;
  } else if (own_at_j) {  // (iii): X is the phantom of C
    r.keep = false;
  } else {  // (iv): both inside
    if (own.type == ContactType::cylinder_parallel || o.type == ContactType::cylinder_parallel)
      return;
    // One contact only if C looks at X across J as X at C (C's point on its
    // half at J and within its band): otherwise they are two separate
    // contacts of the two elements and both stay.
    const double frac_nb = jt.at_one ? un : 1.0 - un;
    const Vector3d into_x = jt.at_one ? Vector3d(-jt.d_own) : jt.d_own;
    const bool nb_looks =
        (jt.at_one ? un < 0.5 : un >= 0.5) &&
        looks_across(jt, frac_nb, jt.d_nb.squaredNorm(), o.theta, reach, into_x, partner);
    if (!nb_looks) return;
    // The merged contact sits at the weighted mean of the two closest
    // points along the fiber, x = d_C - d_X from J (d: distance of each
    // closest point from J): on X when d_X > d_C. So the element holding
    // that point owns the contact, and at the switch of owner both put it
    // on J itself (no jump of the load between the elements; with the
    // deeper as owner, a symmetric kink flipped the load from one side of
    // the node to the other and never came to rest).
    const double dist_own = frac_own * std::sqrt(len2_own);
    const double dist_nb = frac_nb * jt.d_nb.norm();
    r.keep = dist_own > dist_nb || (dist_own == dist_nb && jt.at_one);
    if (r.keep) {
      r.merged = true;
      const double wsum = dist_own + dist_nb;
      r.w_point = wsum > 0.0 ? dist_nb / wsum : 0.5;
      r.w = r.w_point;
      const double back = len2_own > 0.0 ? (dist_own - dist_nb) / std::sqrt(len2_own) : 0.0;
      r.u_merged = jt.at_one ? 1.0 - back : back;
    }
    if (!blendable) {
      // Different laws: keep X's theta and L_c; the normal still turns.
      r.w_theta_off = true;
    }
    return;
  }
  if (!blendable) r.w = 0.0;
}

// The kept contact g moved towards the other's geometry by the side's
// weights: theta and L_c (both skewed), the normal, and in case (iv) the
// point, the parameter (s on a's side, t on b's) and the larger overlap.
void blend(ContactGeometry& g, const SideResult& r, double ra, bool a_side) {
  const ContactGeometry& o = r.other;
  const double w = r.w;
  if (w > 0.0 && !r.w_theta_off) {
    g.theta = (1.0 - w) * g.theta + w * o.theta;
    g.contact_length = (1.0 - w) * g.contact_length + w * o.contact_length;
  }
  const Vector3d n = (1.0 - w) * g.normal + w * o.normal;
  const double nn = n.norm();
  const bool turn = w > 0.0 && nn > 0.5;  // the two normals are never far apart at a joint
  if (r.merged) {
    g.point = (1.0 - r.w_point) * g.point + r.w_point * o.point;
    g.delta = std::max(g.delta, o.delta);
    (a_side ? g.s : g.t) = r.u_merged;
    if (turn) g.normal = n / nn;
  } else if (turn) {
    const Vector3d pa = g.point + (ra - 0.5 * g.delta) * g.normal;
    g.normal = n / nn;
    g.point = pa - (ra - 0.5 * g.delta) * g.normal;
  }
}

}  // namespace

std::optional<ContactGeometry> chain_contact(const ChainElement& a, const ChainElement& b,
                                             const GeometryOptions& options,
                                             double* axis_distance) {
  auto g =
      element_contact(a.seg, a.radius, b.seg, b.radius, options, axis_distance, free_ends(a, b));
  if (!g) return g;
  return resolve_joints(*g, a, b, options);
}

namespace {
// The neighbour of x across the joint nearest to its contact parameter u,
// the joint, and whether the neighbour's ends are free (its end at the
// joint never is).
struct Across {
  const Segment* seg;
  bool up;  // the joint is x's end 1 (the neighbour is x's next)
  bool end0_free, end1_free;
};
Across across(const ChainElement& x, double u) {
  const bool up = u >= 0.5;
  return {up ? x.next : x.prev, up, up ? false : !x.prev_has_prev, up ? !x.next_has_next : false};
}
Joint joint_of(const ChainElement& x, const Across& n) {
  return Joint(n.up ? x.seg.p1 : x.seg.p0, x.seg.p1 - x.seg.p0, n.seg->p1 - n.seg->p0, n.up);
}
}  // namespace

std::optional<ContactGeometry> resolve_joints(const ContactGeometry& g0, const ChainElement& a,
                                              const ChainElement& b,
                                              const GeometryOptions& options) {
  const FreeEnds ends = free_ends(a, b);
  const double reach = a.radius + b.radius;
  SideResult ra_side, rb_side;
  // a's side: C = a's neighbour across the joint nearest to s.
  const Across ac = across(a, g0.s);
  if (const Segment* c = ac.seg) {
    FreeEnds ce = ends;
    ce.a0 = ac.end0_free;
    ce.a1 = ac.end1_free;
    resolve_side(
        g0, g0.s, joint_of(a, ac), -1.0, reach, options.parallel_angle, b.seg,
        [&] { return closest_points(*c, b.seg); }, [](const ClosestPoints& x) { return x.s; },
        [&](ContactGeometry& out) {
          const auto x = element_contact(*c, a.radius, b.seg, b.radius, options, nullptr, ce);
          if (x) out = *x;
          return x.has_value();
        },
        [](const ContactGeometry& x) { return x.s; }, ra_side);
    if (!ra_side.keep) return std::nullopt;
  }
  // b's side: D = b's neighbour across the joint nearest to t.
  const Across bd = across(b, g0.t);
  if (const Segment* d = bd.seg) {
    FreeEnds de = ends;
    de.b0 = bd.end0_free;
    de.b1 = bd.end1_free;
    resolve_side(
        g0, g0.t, joint_of(b, bd), 1.0, reach, options.parallel_angle, a.seg,
        [&] { return closest_points(a.seg, *d); }, [](const ClosestPoints& x) { return x.t; },
        [&](ContactGeometry& out) {
          const auto x = element_contact(a.seg, a.radius, *d, b.radius, options, nullptr, de);
          if (x) out = *x;
          return x.has_value();
        },
        [](const ContactGeometry& x) { return x.t; }, rb_side);
    if (!rb_side.keep) return std::nullopt;
  }
  std::optional<ContactGeometry> g = g0;
  if (ra_side.has_other) blend(*g, ra_side, a.radius, true);
  if (rb_side.has_other) {
    // b's blend relative to the unblended contact, added to a's.
    ContactGeometry gb = g0;
    blend(gb, rb_side, a.radius, false);
    g->theta += gb.theta - g0.theta;
    g->contact_length += gb.contact_length - g0.contact_length;
    g->t = gb.t;
    g->delta = std::max(g->delta, gb.delta);
    if (!(ra_side.w > 0.0) && !ra_side.merged) {
      g->normal = gb.normal;
      g->point = gb.point;
    } else if (rb_side.merged) {
      g->point += gb.point - g0.point;
    }
  }
  return g;
}
bool owns_joint_wall_contact(const ContactGeometry& g, bool has_next,
                             bool prev_has_interior_contact) {
  if (at_finish(g.s) && has_next) return false;
  if (at_start(g.s) && prev_has_interior_contact) return false;
  return true;
}

bool owns_joint_wall_contact(const ContactGeometry& g, bool has_next,
                             const std::optional<ContactGeometry>& prev_contact) {
  return owns_joint_wall_contact(g, has_next,
                                 prev_contact.has_value() && interior(prev_contact->s));
}

}  // namespace fiberdem::contact
