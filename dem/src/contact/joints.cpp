// Joint ownership rule (see joints.hpp for the rule and why it counts once).
#include "fiberdem/contact/joints.hpp"

namespace fiberdem::contact {
namespace {

// Closed-form parameters of a crossing exactly through a joint come out as
// 1 - eps on one element and eps on the next; within this tolerance a
// parameter counts as the end, so both elements agree that the contact is at
// the joint (6e-12 m on a 6 mm element).
constexpr double joint_parameter_tolerance = 1e-9;

bool at_start(double u) { return u <= joint_parameter_tolerance; }
bool at_finish(double u) { return u >= 1.0 - joint_parameter_tolerance; }
bool interior(double u) { return !at_start(u) && !at_finish(u); }

// One side of the rule: u is this element's parameter of the contact,
// prev_claims says whether the previous element reports an interior contact
// with the same partner (evaluated lazily: only needed at u == 0).
template <class PrevClaims>
bool side_keeps(double u, bool has_prev, bool has_next, PrevClaims prev_claims) {
  if (at_finish(u) && has_next) return false;
  if (at_start(u) && has_prev && prev_claims()) return false;
  return true;
}

}  // namespace

bool owns_joint_contact(const ContactGeometry& g, const Segment& a, double ra, JointNeighbors an,
                        const Segment& b, double rb, JointNeighbors bn,
                        const GeometryOptions& options) {
  const bool keep_a = side_keeps(g.s, an.prev != nullptr, an.next != nullptr, [&] {
    const auto gp = element_contact(*an.prev, ra, b, rb, options);
    return gp.has_value() && interior(gp->s);
  });
  if (!keep_a) return false;
  return side_keeps(g.t, bn.prev != nullptr, bn.next != nullptr, [&] {
    const auto gp = element_contact(a, ra, *bn.prev, rb, options);
    return gp.has_value() && interior(gp->t);
  });
}

bool owns_joint_wall_contact(const ContactGeometry& g, bool has_next,
                             bool prev_has_interior_contact) {
  return side_keeps(g.s, prev_has_interior_contact, has_next, [] { return true; });
}

bool owns_joint_wall_contact(const ContactGeometry& g, bool has_next,
                             const std::optional<ContactGeometry>& prev_contact) {
  return owns_joint_wall_contact(g, has_next,
                                 prev_contact.has_value() && interior(prev_contact->s));
}

}  // namespace fiberdem::contact
