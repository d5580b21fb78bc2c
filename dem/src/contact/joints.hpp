#pragma once
// Joints: consecutive elements of a fiber share a node and its hemisphere.
//
// 1. Elements that share a node never contact each other (shares_node); the
//    engine skips such pairs. Non-adjacent elements of one fiber can contact.
// 2. A fiber is one body: a contact near a joint J (the node shared by an
//    element X and its neighbour C) is one contact, with the force of one
//    body, continuous as the contact point moves through J (issue 16).
//    chain_contact applies, for each side (a's fiber, then b's), with the
//    partner P fixed, the rule below to X and to the neighbour C across the
//    joint nearest to X's contact parameter:
//      (i)   both X's and C's closest points are J itself (a joint crossed
//            exactly, or the outer side of a kink): the element whose
//            parameter 0 is J keeps it (the later one); exactly one of the two.
//      (ii)  X's point is inside X, C's is J: C's contact is the phantom of
//            the shared hemisphere (it lies inside X): X keeps, C drops.
//      (iii) the reverse of (ii): X drops.
//      (iv)  both inside (the inner side of a kink, where P touches both
//            cylinders): one contact with the larger overlap at the weighted
//            mean of the two closest points along the fiber, owned by the
//            element holding that point (ties: the earlier), so that at a
//            switch of owner the load sits on J for both; unless either is a
//            line contact (cylinder_parallel): then both are halves of one
//            line and both stay.
//    All tests are exact (a parameter is at J when the clamped closest point
//    is J): no tolerance decides between two laws.
//    The law: ends at interior joints are not hemispheres (FreeEnds in
//    element_contact), so a straight fiber's joint is the cylinder it is.
//    At a kink the kept contact blends theta, L_c and the normal of the two
//    elements' contacts with a weight w of the other that is continuous:
//    (ii) 0, (iii) 1, (iv) u_C / (u_X + u_C) with u the distance of each
//    closest point from J, (i) the position of the normal within the wedge
//    of the two element normals. So the force is continuous through a joint
//    at any kink angle. X looks at the joint nearest to its contact point
//    (s >= 1/2: its next), so every contact near a kinked joint evaluates
//    its neighbour's contact once; at a straight joint (sin <= 1e-9) only a
//    point within 1e-6 of the element length of J does. In case (iv) both
//    points must be on their elements' halves at J; two contacts farther
//    apart (a shallow crossing lying along both elements) stay two.
// 3. Call chain_contact with the elements in the engine's canonical order
//    (lower global index as a): the neighbour contacts are then evaluated in
//    the order their own pairs are, so every pair sees the same numbers and
//    exactly one keeps a contact (bitwise).
//    Walls: owns_joint_wall_contact (the tolerance rule below, on a's side).
//    For the concave container wall use inner_cylinder_contacts (every
//    penetrating end), so that the next element does report the shared node
//    when this one drops it (tests/contact/joints_test.cpp).
#include <optional>

#include "contact/contact_geometry.hpp"

namespace fiberdem::contact {

// Element index within its fiber (elements k and k+1 share node k+1).
struct ElementRef {
  int fiber;
  int element;
};
constexpr bool shares_node(ElementRef a, ElementRef b) {
  return a.fiber == b.fiber && (a.element - b.element <= 1 && b.element - a.element <= 1);
}

// An element as a part of its fiber: its axis and radius, its neighbours
// (nullptr at a fiber end), and whether those neighbours continue further
// (their far end is a joint, not the fiber's end).
struct ChainElement {
  Segment seg;
  double radius = 0.0;
  const Segment* prev = nullptr;
  const Segment* next = nullptr;
  bool prev_has_prev = false;
  bool next_has_next = false;
};
inline FreeEnds free_ends(const ChainElement& a, const ChainElement& b) {
  return {a.prev == nullptr, a.next == nullptr, b.prev == nullptr, b.next == nullptr};
}

// Fiber-fiber contact of element a with element b as parts of their fibers
// (rules 2 and 3 above): nullopt when they do not touch or when another
// element pair owns the contact. axis_distance as in element_contact.
std::optional<ContactGeometry> chain_contact(const ChainElement& a, const ChainElement& b,
                                             const GeometryOptions& options = {},
                                             double* axis_distance = nullptr);
// The same in two steps, for a caller that builds the neighbours only when
// the elements touch: g = element_contact(a.seg, a.radius, b.seg, b.radius,
// options, ..., free_ends(a, b)), then this (rules 2 and 3).
std::optional<ContactGeometry> resolve_joints(const ContactGeometry& g, const ChainElement& a,
                                              const ChainElement& b,
                                              const GeometryOptions& options = {});

// Element-wall: g = a contact of a with a wall (plane_contact, or each of
// inner_cylinder_contacts). prev_has_interior_contact: a's previous element
// has a contact with the same wall at an interior point (wall_parallel);
// false if there is no previous element. Rule: at s == 1 with a next
// element drop; at s == 0 drop if the previous element's contact is
// interior (a parameter within 1e-9 of an end counts as the end).
bool owns_joint_wall_contact(const ContactGeometry& g, bool has_next,
                             bool prev_has_interior_contact);
// Same, with the previous element's single contact (nullopt if none or no
// previous element).
bool owns_joint_wall_contact(const ContactGeometry& g, bool has_next,
                             const std::optional<ContactGeometry>& prev_contact);

}  // namespace fiberdem::contact
