#include "engine/assembly.hpp"

#include <cstdint>

namespace fiberdem {

void assemble_pairs(NodeArrays& nd, const ElementTable& el, const FiberPairContacts& pairs,
                    int threads) {
  const auto& rec = pairs.side_loads();
  const auto& couples = pairs.couples();
  const bool curved = pairs.curved();
  const PairIncidence& inc = pairs.incidence();
  const auto nf = static_cast<std::int64_t>(el.fiber_first.size()) - 1;
  const bool parallel = el.size() > 2048 && threads > 1;
#pragma omp parallel for schedule(static) num_threads(threads) if (parallel)
  for (std::int64_t fi = 0; fi < nf; ++fi) {
    const auto f = static_cast<std::size_t>(fi);
    const std::uint32_t e0 = el.fiber_first[f], e1 = el.fiber_first[f + 1];
    // A fiber without a pair side load this step has nothing to add (a
    // scene with nothing in reach pays for one test per fiber).
    if (inc.iside_offset[e0] == inc.iside_offset[e1] && inc.jside_offset[e0] == inc.jside_offset[e1])
      continue;
    for (std::uint32_t e = e0; e < e1; ++e) {
      Eigen::Vector3d f0 = Eigen::Vector3d::Zero(), m0 = f0, f1 = f0, m1 = f0;
      const auto add = [&](const contact::LeverLoad& r) {
        const contact::NodeLoads l = contact::split(r);
        f0 += l.f0;
        m0 += l.m0;
        f1 += l.f1;
        m1 += l.m1;
      };
      if (curved) {
        // Bending couples of curved elements (+ on n0, - on n1), summed in
        // the records' loop (one walk of the incidence lists; the two sums
        // are apart, each in the same order as before).
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (std::uint32_t k = inc.iside_offset[e]; k < inc.iside_offset[e + 1]; ++k) {
          add(rec[2 * std::size_t{k}]);
          c += couples[2 * std::size_t{k}];
        }
        for (std::uint32_t q = inc.jside_offset[e]; q < inc.jside_offset[e + 1]; ++q) {
          const std::size_t r = 2 * std::size_t{inc.jside[q]} + 1;
          add(rec[r]);
          c += couples[r];
        }
        m0 += c;
        m1 -= c;
      } else {
        for (std::uint32_t k = inc.iside_offset[e]; k < inc.iside_offset[e + 1]; ++k)
          add(rec[2 * std::size_t{k}]);
        for (std::uint32_t q = inc.jside_offset[e]; q < inc.jside_offset[e + 1]; ++q)
          add(rec[2 * std::size_t{inc.jside[q]} + 1]);
      }
      const ContactElement& ce = el.elems[e];
      nd.f[ce.n0] += f0;
      nd.m[ce.n0] += m0;
      nd.f[ce.n1] += f1;
      nd.m[ce.n1] += m1;
    }
  }
}

void assemble_walls(NodeArrays& nd, const ElementTable& el, const FiberWallContacts& contacts,
                    WallSet& walls, ContactStats& stats) {
  walls.clear_force_sums();
  const std::size_t nw = walls.size();
  for (const WallHit& h : contacts.hits()) {
    const ContactElement& ce = el.elems[h.element];
    const contact::Segment sg = el.segment(nd, h.element);
    // A flat wall's elastic normal force goes to the nodes as -grad U
    // (contact::plane_line_contact); the rest (damping, friction) as before.
    Eigen::Vector3d f_rest = h.force_on_elem;
    if (h.line) {
      nd.f[ce.n0] += h.line_f0;
      nd.f[ce.n1] += h.line_f1;
      f_rest -= h.line_f0 + h.line_f1;
    }
    if (h.friction_s == h.s) {
      const auto l = contact::distribute(sg, h.s, h.point, f_rest);
      nd.f[ce.n0] += l.f0;
      nd.f[ce.n1] += l.f1;
      nd.m[ce.n0] += l.m0;
      nd.m[ce.n1] += l.m1;
    } else {  // friction at its own material point (FiberWallContacts::run)
      const auto l = contact::distribute(sg, h.s, h.point, f_rest - h.friction);
      const Eigen::Vector3d pt = h.point + (h.friction_s - h.s) * (sg.p1 - sg.p0);
      const auto lt = contact::distribute(sg, h.friction_s, pt, h.friction);
      nd.f[ce.n0] += l.f0 + lt.f0;
      nd.f[ce.n1] += l.f1 + lt.f1;
      nd.m[ce.n0] += l.m0 + lt.m0;
      nd.m[ce.n1] += l.m1 + lt.m1;
    }
    walls.add_contact_force(contacts.wall_of(h, nw), -h.force_on_elem, h.point);
    ++stats.fiber_wall;
  }
}

}  // namespace fiberdem
