// Joint rule and kink blending (see joints.hpp for the rule and why it is
// continuous and counts once).
#include "fiberdem/contact/joints.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;

// Wall rule: closed-form parameters of a crossing exactly through a joint
// come out as 1 - eps on one element and eps on the next; within this
// tolerance a parameter counts as the end (6e-12 m on a 6 mm element).
constexpr double joint_parameter_tolerance = 1e-9;
// Fiber rule: a joint whose element axes are parallel to sin <= 1e-9 is
// straight: a partner touching both elements there at interior points is
// within ~ (r_a + r_b) sin / theta of J (theta >= 0.02 rad below the line
// law), i.e. within 1.2e-7 of a 1 mm element; beyond 1e-6 of X's length
// from J the neighbour need not be evaluated.
constexpr double straight_sin = 1e-9;
constexpr double straight_band = 1e-6;
// Below this the two element normals of a wedge coincide (a straight
// joint): the wedge weight is 1/2 (both contacts are the same then).
constexpr double wedge_degenerate = 1e-12;

bool at_start(double u) { return u <= joint_parameter_tolerance; }
bool at_finish(double u) { return u >= 1.0 - joint_parameter_tolerance; }
bool interior(double u) { return !at_start(u) && !at_finish(u); }

// The other contact of a side and the weight of its geometry in the kept one.
struct SideResult {
  bool keep = true;
  double w = 0.0;
  std::optional<ContactGeometry> other;
};

// One side of the rule. own: the contact of X (this side's element) with
// the partner; u: X's parameter of it; joint_at_one: J is X's end 1 (the
// neighbour C is X's next element); d_own, d_nb: axes of X and C (node 0 to
// node 1); to_partner: +1 if own.normal points from this chain to the
// partner, -1 if from the partner into it; neighbour(): C's contact with the
// partner (same argument order as C's own pair); param(): C's parameter.
template <class Neighbour, class Param>
SideResult resolve_side(const ContactGeometry& own, double u, bool joint_at_one,
                        const Vector3d& d_own, const Vector3d& d_nb, double to_partner,
                        Neighbour&& neighbour, Param&& param) {
  SideResult r;
  const double len_own = d_own.norm(), len_nb = d_nb.norm();
  if (!(len_own > 0.0) || !(len_nb > 0.0)) return r;
  const bool own_at_j = joint_at_one ? u == 1.0 : u == 0.0;
  const double dist_own = (joint_at_one ? 1.0 - u : u) * len_own;
  // A straight joint has no double region beyond round-off: there C's
  // contact is J itself (case ii) or none, and X keeps without looking.
  const double sin_kink = d_own.cross(d_nb).norm() / (len_own * len_nb);
  if (!own_at_j && d_own.dot(d_nb) > 0.0 && sin_kink <= straight_sin &&
      dist_own > straight_band * len_own)
    return r;
  r.other = neighbour();
  if (!r.other) return r;
  const double un = param(*r.other);
  const bool nb_at_j = joint_at_one ? un == 0.0 : un == 1.0;
  const bool blendable =
      own.type == ContactType::cylinder_skewed && r.other->type == ContactType::cylinder_skewed;
  if (own_at_j && nb_at_j) {  // (i): the later element keeps
    r.keep = !joint_at_one;
    if (r.keep && blendable) {
      // Wedge of the outer side: the normal turns from normal-to-the-earlier
      // (C) to normal-to-the-later (X) element; w is C's share.
      const Vector3d n = to_partner * own.normal;
      const double a = n.dot(d_nb) / len_nb;     // >= 0 in the wedge
      const double b = -n.dot(d_own) / len_own;  // >= 0 in the wedge
      r.w = (a + b) > wedge_degenerate ? std::clamp(b / (a + b), 0.0, 1.0) : 0.5;
    }
  } else if (!own_at_j && nb_at_j) {  // (ii): C is the phantom of X
    r.keep = true;
  } else if (own_at_j) {  // (iii): X is the phantom of C
    r.keep = false;
  } else {  // (iv): both inside
    if (own.type == ContactType::cylinder_parallel ||
        r.other->type == ContactType::cylinder_parallel)
      return r;
    const double dist_nb = (joint_at_one ? un : 1.0 - un) * len_nb;
    // Both are one contact only if C's point is on C's half at J as well
    // (then C looks at X across J, as X at C): otherwise they are two
    // separate contacts of the two elements (a shallow crossing lying along
    // both) and both stay.
    const bool nb_looks = joint_at_one ? un < 0.5 : un >= 0.5;
    if (!nb_looks) return r;
    r.keep = own.delta > r.other->delta || (own.delta == r.other->delta && joint_at_one);
    if (r.keep && blendable) {
      r.w = (dist_own + dist_nb) > 0.0 ? dist_nb / (dist_own + dist_nb) : 0.5;
    }
  }
  if (!blendable) r.w = 0.0;
  return r;
}

// theta, L_c and the normal of g moved towards those of o by the weight w.
void blend(ContactGeometry& g, const ContactGeometry& o, double w, double ra) {
  if (!(w > 0.0)) return;
  g.theta = (1.0 - w) * g.theta + w * o.theta;
  g.contact_length = (1.0 - w) * g.contact_length + w * o.contact_length;
  const Vector3d n = (1.0 - w) * g.normal + w * o.normal;
  const double nn = n.norm();
  if (nn > 0.5) {  // the two normals are never far apart at a joint
    const Vector3d pa = g.point + (ra - 0.5 * g.delta) * g.normal;
    g.normal = n / nn;
    g.point = pa - (ra - 0.5 * g.delta) * g.normal;
  }
}

}  // namespace

std::optional<ContactGeometry> chain_contact(const ChainElement& a, const ChainElement& b,
                                             const GeometryOptions& options,
                                             double* axis_distance) {
  const FreeEnds ends = free_ends(a, b);
  auto g = element_contact(a.seg, a.radius, b.seg, b.radius, options, axis_distance, ends);
  if (!g) return g;
  const Vector3d da = a.seg.p1 - a.seg.p0, db = b.seg.p1 - b.seg.p0;
  SideResult ra_side, rb_side;
  // a's side: C = a's neighbour across the joint nearest to s.
  const bool a_up = g->s >= 0.5;
  const Segment* c = a_up ? a.next : a.prev;
  if (c != nullptr) {
    FreeEnds ce = ends;
    ce.a0 = a_up ? false : !a.prev_has_prev;
    ce.a1 = a_up ? !a.next_has_next : false;
    ra_side = resolve_side(
        *g, g->s, a_up, da, c->p1 - c->p0, -1.0,
        [&] { return element_contact(*c, a.radius, b.seg, b.radius, options, nullptr, ce); },
        [](const ContactGeometry& x) { return x.s; });
    if (!ra_side.keep) return std::nullopt;
  }
  // b's side: D = b's neighbour across the joint nearest to t.
  const bool b_up = g->t >= 0.5;
  const Segment* d = b_up ? b.next : b.prev;
  if (d != nullptr) {
    FreeEnds de = ends;
    de.b0 = b_up ? false : !b.prev_has_prev;
    de.b1 = b_up ? !b.next_has_next : false;
    rb_side = resolve_side(
        *g, g->t, b_up, db, d->p1 - d->p0, 1.0,
        [&] { return element_contact(a.seg, a.radius, *d, b.radius, options, nullptr, de); },
        [](const ContactGeometry& x) { return x.t; });
    if (!rb_side.keep) return std::nullopt;
  }
  const ContactGeometry own = *g;
  if (ra_side.other) blend(*g, *ra_side.other, ra_side.w, a.radius);
  if (rb_side.other) {
    // b's blend relative to the unblended contact, added to a's.
    ContactGeometry gb = own;
    blend(gb, *rb_side.other, rb_side.w, a.radius);
    if (rb_side.w > 0.0) {
      g->theta += gb.theta - own.theta;
      g->contact_length += gb.contact_length - own.contact_length;
      if (!(ra_side.w > 0.0)) {
        g->normal = gb.normal;
        g->point = gb.point;
      }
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
