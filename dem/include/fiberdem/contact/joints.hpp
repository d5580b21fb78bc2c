#pragma once
// Joints: consecutive elements of a fiber share a node and its hemisphere.
//
// 1. Elements that share a node never contact each other (shares_node); the
//    engine skips such pairs. Non-adjacent elements of one fiber can contact.
// 2. A contact on a joint must count once. Rule, applied by the engine per
//    candidate pair after element_contact / plane_contact, for each side
//    (a, and b for fiber pairs) whose contact parameter is at an end that is
//    an interior joint of its fiber:
//      - at s == 1 (node1) and the element has a next element: DROP. The next
//        element contains that node, so it touches with delta >= this one and
//        reports the contact itself.
//      - at s == 0 (node0) and the element has a previous element: DROP if the
//        previous element's own contact with the same partner is at an
//        interior point (0 < s_prev < 1): the shared hemisphere lies inside
//        the previous cylinder, so this end contact is a phantom of that one.
//        Otherwise KEEP (it is the joint contact, seen by both elements).
//    "s == 1" and "s == 0" and "interior" use a tolerance of 1e-9 in the
//    parameter (a crossing exactly through a joint gives 1 - eps and eps).
//    A contact is kept when neither side drops it.
//    Walls: the same rule on a's side. For the concave container wall use
//    inner_cylinder_contacts (every penetrating end), so that the next
//    element does report the shared node when this one drops it. At least one element of
//    every touching chain keeps the contact; a fiber pressed exactly onto a
//    joint yields one contact, not two (tests/contact/joints_test.cpp).
#include <optional>

#include "fiberdem/contact/contact_geometry.hpp"

namespace fiberdem::contact {

// Element index within its fiber (elements k and k+1 share node k+1).
struct ElementRef {
  int fiber;
  int element;
};
constexpr bool shares_node(ElementRef a, ElementRef b) {
  return a.fiber == b.fiber && (a.element - b.element <= 1 && b.element - a.element <= 1);
}

// The neighbours of an element within its fiber (nullptr at a fiber end).
struct JointNeighbors {
  const Segment* prev = nullptr;
  const Segment* next = nullptr;
};

// Fiber-fiber: g = element_contact(a, ra, b, rb, options). Recomputes at most
// the two contacts (a.prev, b) and (a, b.prev), only for end contacts at
// joints.
bool owns_joint_contact(const ContactGeometry& g, const Segment& a, double ra, JointNeighbors an,
                        const Segment& b, double rb, JointNeighbors bn,
                        const GeometryOptions& options = {});

// Element-wall: g = a contact of a with a wall (plane_contact, or each of
// inner_cylinder_contacts). prev_has_interior_contact: a's previous element
// has a contact with the same wall at an interior point (wall_parallel);
// false if there is no previous element.
bool owns_joint_wall_contact(const ContactGeometry& g, bool has_next,
                             bool prev_has_interior_contact);
// Same, with the previous element's single contact (nullopt if none or no
// previous element).
bool owns_joint_wall_contact(const ContactGeometry& g, bool has_next,
                             const std::optional<ContactGeometry>& prev_contact);

}  // namespace fiberdem::contact
