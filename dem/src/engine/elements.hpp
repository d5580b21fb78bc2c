#pragma once
// The elements of a scene as the contact stages see them (read-only after
// construction): per element its two nodes, its place in its fiber, radius,
// mass and material; per fiber its first element. Every contact stage reads
// this table; none owns or changes it.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "contact/contact.hpp"
#include "fiberdem/model/bond.hpp"
#include "fiberdem/model/fiber_state.hpp"
#include "fiberdem/model/scene.hpp"
#include "neighbor/verlet_list.hpp"

namespace fiberdem {

struct ContactElement {
  std::uint32_t n0, n1;
  int fiber, index, count;  // index within fiber, elements in fiber
  double radius, mass;
  int material;
  double rest_length;     // bond rest length l_b (the flat-wall contact's L0)
  double line_density;    // rho pi r^2 (kg/m)
  double damping_length;  // Material::damping_length (0: the paper's element mass)
  double bend_flex;       // 1 / K_bend of the element's bond (Eq. 6): rad per N m
  double ei, ga;          // the bond's E_b I and G_b A (Eqs. 4, 6 times l_b)
};

// Transverse compliance (m/N) of element e between its nodes at axis
// parameter s: the deflection under a unit point load of the element as a
// beam clamped at both nodes (their motion is the arc's and the chord's),
// bending l^3 s^3 (1 - s)^3 / (3 E I) plus shear l s (1 - s) / (G A).
// Zero at the nodes, l^3 / (192 E I) + l / (4 G A) at mid-element.
inline double local_compliance(const ContactElement& e, double length, double s) {
  const double q = s * (1.0 - s);
  return length * length * length * q * q * q / (3.0 * e.ei) + length * q / e.ga;
}

// Curved elements (contact.element_shape = "curved", docs/model.md "Curved
// elements"): the bond's bending moment M (Eq. 6, on node n1) is
// -K_bend (theta_1 - theta_0) perpendicular to the axis, so the element's
// centreline is the arc of constant curvature (theta_1 - theta_0) / l. Its
// offset from the chord at axis parameter s is
//   u(s) = -(l / 2) s (1 - s) (dtheta x t),   dtheta = -M / K_bend,
// zero at the nodes, l dtheta / 8 at mid-element. A force F on the arc at s
// goes to the nodes by virtual work: the lever rule of Eqs. 11-14 for the
// chord point plus the couple C = (l / 2) s (1 - s) (t x F) on n0 and -C on
// n1; the point's velocity gains -(l / 2) s (1 - s) ((w1 - w0) x t), the
// dual of the couple (the terms of the axis' own rotation, second order in
// dtheta, are left out).
struct ElementArc {
  Eigen::Vector3d tangent = Eigen::Vector3d::UnitX();  // unit chord direction n0 -> n1
  Eigen::Vector3d bend = Eigen::Vector3d::Zero();  // dtheta: the bond's bending rotation (rad)
  double length = 0.0;      // chord length
  // Offset of the centreline from the chord at s.
  Eigen::Vector3d offset(double s) const {
    return (-0.5 * length * s * (1.0 - s)) * bend.cross(tangent);
  }
  // Largest |offset| over the element (at s = 1/2).
  double max_offset() const { return 0.125 * length * bend.norm(); }
  // The couple on n0 for a force F at s (n1 gets -couple).
  Eigen::Vector3d couple(double s, const Eigen::Vector3d& force) const {
    return (0.5 * length * s * (1.0 - s)) * tangent.cross(force);
  }
  // The offset's velocity for node spins w0, w1.
  Eigen::Vector3d offset_velocity(double s, const Eigen::Vector3d& w0,
                                  const Eigen::Vector3d& w1) const {
    return (-0.5 * length * s * (1.0 - s)) * (w1 - w0).cross(tangent);
  }
};

// The mass m_i of Eqs. 27-28 for a contact of this element (docs/model.md,
// "Damping and the mesh"): the element's mass (paper), or with
// damping_length > 0 the mass of the contact length for the line laws
// (Eqs. 18, 22: their stiffness grows with L_c, so the damping of a fiber
// lying on a wall or along another is the same at any N_n) and of
// damping_length for the point laws.
inline double damping_mass(const ContactElement& e, contact::ContactType type,
                           double contact_length) {
  if (!(e.damping_length > 0.0)) return e.mass;
  const bool line =
      type == contact::ContactType::cylinder_parallel || type == contact::ContactType::wall_parallel;
  // (A vanishing partial line contact keeps a positive mass: 1e-6 of the
  // point length, so m* stays defined while its damping fades with L_c.)
  return e.line_density *
         (line ? std::max(contact_length, 1e-6 * e.damping_length) : e.damping_length);
}

struct ElementTable {
  ElementTable() = default;
  ElementTable(const Scene& scene, const std::vector<FiberRange>& fibers);

  std::vector<ContactElement> elems;
  std::vector<neighbor::Element> nelems;  // the same, for the candidate list
  std::vector<double> radius;
  std::vector<std::uint32_t> fiber_first;  // per fiber, its first element (+ one past the last)
  std::vector<double> fiber_length;        // per fiber, L
  double fiber_volume = 0.0;               // sum over fibers

  std::size_t size() const { return elems.size(); }
  bool empty() const { return elems.empty(); }
  contact::Segment segment(const NodeArrays& nd, std::size_t e) const {
    return contact::Segment{nd.x[elems[e].n0], nd.x[elems[e].n1]};
  }
  // Velocity of element e's material point at p (axis parameter s).
  Eigen::Vector3d point_velocity(const NodeArrays& nd, std::size_t e, double s,
                                 const Eigen::Vector3d& p) const {
    const ContactElement& el = elems[e];
    const Eigen::Vector3d axis_pt = (1.0 - s) * nd.x[el.n0] + s * nd.x[el.n1];
    const Eigen::Vector3d v = (1.0 - s) * nd.v[el.n0] + s * nd.v[el.n1];
    const Eigen::Vector3d w = (1.0 - s) * nd.w[el.n0] + s * nd.w[el.n1];
    return v + w.cross(p - axis_pt);
  }
};

// Element e as a part of its fiber (contact::ChainElement), as the pair
// stage hands it to the joint rule: its neighbours' segments when the fiber
// has them (c.prev / c.next point to prev / next), its radius grown by
// `reach` (curved elements: the arc's largest offset).
struct ChainSegments {
  contact::ChainElement c;
  contact::Segment prev, next;
  ChainSegments() = default;
  ChainSegments(const ChainSegments&) = delete;  // c points into this object
  ChainSegments& operator=(const ChainSegments&) = delete;
};
[[gnu::always_inline]] inline void chain_element(ChainSegments& out, const ElementTable& el,
                                                  const NodeArrays& nd,
                                                  std::uint32_t e, double reach = 0.0) {
  const ContactElement& ce = el.elems[e];
  out.c.seg = el.segment(nd, e);
  out.c.radius = ce.radius + reach;
  out.c.prev = out.c.next = nullptr;
  out.c.prev_has_prev = out.c.next_has_next = false;
  if (ce.index > 0) {
    out.prev = el.segment(nd, e - 1);
    out.c.prev = &out.prev;
    out.c.prev_has_prev = ce.index > 1;
  }
  if (ce.index + 1 < ce.count) {
    out.next = el.segment(nd, e + 1);
    out.c.next = &out.next;
    out.c.next_has_next = ce.index + 2 < ce.count;
  }
}

// The Mindlin spring's energy F_t^2 / (2 K_t) with the K_t it was last
// updated with (contact/kernel.hpp), for the contact stages' energies.
inline double spring_energy(const contact::ContactHistory& h) {
  return h.stiffness > 0.0 ? 0.5 * h.tangential_force.squaredNorm() / h.stiffness : 0.0;
}

// The state a contact stage receives each step: node state, dt and the
// thread count, explicitly (no stage reads them from elsewhere).
struct StepInput {
  const NodeArrays& nodes;
  double dt;
  int threads;
  const std::vector<BondState>* bonds = nullptr;  // element e's bond is bonds[e]
};

}  // namespace fiberdem
