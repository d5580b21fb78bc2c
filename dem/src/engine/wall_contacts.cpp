#include "engine/wall_contacts.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "contact/normal_energy.hpp"

namespace fiberdem {

using contact::ContactGeometry;
using contact::ContactType;
using contact::Segment;

namespace {

// Cheap exact rejection before the full geometry: a plane is touched only if
// an end is closer than r; the inside of a cylinder only if an end is farther
// than R - r from the axis (rho^2 is convex along the element, so its
// maximum is at an end). Returns whether the element may touch the wall and
// lowers gap_min to its distance from touching.
bool near_wall(const WallState& ws, const Segment& sa, double radius, double& gap_min) {
  if (ws.spec.kind == Wall::Kind::plane) {
    const double d0 = (sa.p0 - ws.spec.point).dot(ws.spec.normal);
    const double d1 = (sa.p1 - ws.spec.point).dot(ws.spec.normal);
    gap_min = std::min(gap_min, std::min(d0, d1) - radius);
    return std::min(d0, d1) < radius;
  }
  const Eigen::Vector3d& ax = ws.spec.normal;
  const Eigen::Vector3d c0 = sa.p0 - ws.spec.point, c1 = sa.p1 - ws.spec.point;
  const double r0 = (c0 - c0.dot(ax) * ax).squaredNorm();
  const double r1 = (c1 - c1.dot(ax) * ax).squaredNorm();
  const double lim = ws.spec.radius - radius;
  gap_min = std::min(gap_min, lim <= 0.0 ? -1.0 : lim - std::sqrt(std::max(r0, r1)));
  return lim <= 0.0 || std::max(r0, r1) > lim * lim;
}

contact::WallLineParams wall_line_params(const contact::PairParams& p, const ContactElement& el,
                                         const contact::GeometryOptions& gopt) {
  return {el.radius, p.e_star, p.normal.kappa, el.rest_length, gopt.wall_parallel_angle};
}

// Contacts of an element with a wall: one for a plane, up to two (both ends)
// for the concave cylinder. Flat walls: one energy for Eqs. 22-23
// (contact/wall_line.hpp), returned in `line` when asked for; a point
// element (no cylinder part) keeps Eq. 23 of plane_contact.
contact::WallContacts contacts_with(const WallState& ws, const Segment& sg, const ContactElement& el,
                                    const contact::PairParams& p,
                                    const contact::GeometryOptions& gopt,
                                    std::optional<contact::WallLineContact>* line) {
  contact::WallContacts wc;
  const double radius = el.radius;
  if (ws.spec.kind == Wall::Kind::plane && !(el.rest_length > 0.0)) {
    if (auto g = contact::plane_contact(sg, radius, contact::Plane{ws.spec.point, ws.spec.normal},
                                        gopt)) {
      wc.items[0] = *g;
      wc.count = 1;
    }
  } else if (ws.spec.kind == Wall::Kind::plane) {
    auto lc = contact::plane_line_contact(sg, contact::Plane{ws.spec.point, ws.spec.normal},
                                          wall_line_params(p, el, gopt));
    if (lc) {
      wc.items[0] = lc->g;
      wc.count = 1;
    }
    if (line) *line = lc;
  } else {
    wc = contact::inner_cylinder_contacts(
        sg, radius, contact::InnerCylinder{ws.spec.point, ws.spec.normal, ws.spec.radius}, gopt);
  }
  return wc;
}

}  // namespace

FiberWallContacts::FiberWallContacts(const ElementTable& el, const WallSet& walls,
                                     double max_overlap_ratio)
    : max_overlap_ratio_(max_overlap_ratio) {
  hist_.assign(el.size() * walls.size() * kWallSlots, contact::ContactHistory{});
}

void FiberWallContacts::restore_histories(std::vector<contact::ContactHistory> h) {
  hist_ = std::move(h);
  live_stale_ = true;  // look at every slot once more
}

bool FiberWallContacts::out_of_reach(double scene_travel, double wall_travel) const {
  if (!skip_ || !reach_valid_ || live_stale_) return false;
  const double moved = scene_travel - scene_travel_at_run_, walls_moved = wall_travel - wall_travel_at_run_;
  // (1e-12 m as the element test's, for the round-off of the distances; the
  // relative terms for the rounding of the sums.)
  return moved >= 0.0 && walls_moved >= 0.0 &&
         min_gap_ > moved * (1.0 + 1e-9) + walls_moved * (1.0 + 1e-9) + 2e-12;
}

void FiberWallContacts::run(const StepInput& in, const ElementTable& el, WallSet& walls,
                            const TravelBounds& travel, double wall_travel) {
  const auto& nd = in.nodes;
  const int threads = in.threads;
  const std::size_t nw = walls.size();
  const auto ne = static_cast<std::int64_t>(el.size());
  // Hits go to per-thread lists, each in element (slot) order; merged by
  // slot after the loop, they are in slot order for any thread count.
  const bool parallel = ne > 2048 && threads > 1;
  if (live_stale_ || live_.size() != el.size() * nw) {
    live_.assign(el.size() * nw, std::uint8_t{(1u << kWallSlots) - 1u});
    live_stale_ = false;
    gap_.assign(el.size(), WallGap{});  // every element looks at every wall once more
  }
  // wall_travel: the walls' travel since the last call (a motion step, a
  // restored checkpoint: whatever moved them), summed over walls: a bound on
  // how far any one wall moved.
  const auto& elem_travel = travel.element_travel();
  const bool skip = skip_ && elem_travel.size() == el.size();
  hits_thread_.resize(static_cast<std::size_t>(std::max(1, threads)));
  for (auto& v : hits_thread_) v.clear();
  std::int64_t skipped_walls = 0;
  double min_gap = std::numeric_limits<double>::infinity();
#pragma omp parallel num_threads(threads) if (parallel) reduction(+ : skipped_walls) \
    reduction(min : min_gap)
  {
    auto& hits = hits_thread_[static_cast<std::size_t>(omp_get_thread_num())];
    // Chunks of 64 elements dealt round-robin: the wall contacts crowd into
    // some fibers (the first poured lie on the bottom), and one contiguous
    // block per thread would give one thread most of them.
#pragma omp for schedule(static, 64)
    for (std::int64_t ei = 0; ei < ne; ++ei) {
      const auto e = static_cast<std::size_t>(ei);
      // Exact skip, as for fiber pairs: the element was `gap` away from
      // touching any wall when its travel plus the walls' summed to `stamp`;
      // the gap (a distance to a plane or to an axis, 1-Lipschitz in the
      // element's points and the wall's position) shrinks by at most the
      // travel since. Such an element has no wall contact and holds no wall
      // history (its last evaluation cleared them).
      const double budget = skip ? elem_travel[e] + wall_travel : 0.0;
      WallGap& gap = gap_[e];
      if (skip && gap.gap > budget - gap.stamp + 1e-12) {
        ++skipped_walls;
        // (its distance from touching is at least this now)
        min_gap = std::min(min_gap, gap.gap - (budget - gap.stamp));
        continue;
      }
      double gap_min = std::numeric_limits<double>::infinity();
      const ContactElement& elm = el.elems[e];
      const Segment sa = el.segment(nd, e);
      for (std::size_t w = 0; w < nw; ++w) {
        const WallState& ws = walls.walls()[w];
        std::array<bool, kWallSlots> seen{false, false};
        if (near_wall(ws, sa, elm.radius, gap_min)) {
          const contact::PairParams& p = walls.params(w, elm.material);
          // (the previous element is of the same fiber: same radius, rest length)
          std::optional<contact::WallLineContact> line;
          const contact::WallContacts wc = contacts_with(ws, sa, elm, p, gopt_, &line);
          // Only a contact at this element's start node (s = 0, the joint with
          // the previous element) asks whether the previous element claims it
          // (joints.hpp); 1e-6 is a superset of the rule's 1e-9 tolerance.
          bool at_start = false;
          for (int q = 0; q < wc.count; ++q)
            at_start = at_start || wc.items[static_cast<std::size_t>(q)].s <= 1e-6;
          bool prev_interior = false;
          if (at_start && elm.index > 0) {
            const contact::WallContacts pc =
                contacts_with(ws, el.segment(nd, e - 1), elm, p, gopt_, nullptr);
            for (int q = 0; q < pc.count; ++q)
              prev_interior = prev_interior || pc.items[static_cast<std::size_t>(q)].type ==
                                                   ContactType::wall_parallel;
          }
          for (int q = 0; q < wc.count; ++q) {
            const ContactGeometry& g = wc.items[static_cast<std::size_t>(q)];
            // (A flat wall's line contact is an integral over this element's
            // own stations: never a duplicate of the neighbour's, so the joint
            // rule is for its end contacts only; contact/wall_line.hpp.)
            const bool own_line = line && g.type == ContactType::wall_parallel;
            if (!own_line &&
                !contact::owns_joint_wall_contact(g, elm.index + 1 < elm.count, prev_interior))
              continue;
            evaluate(in, el, walls, e, w, sa, g, line ? &*line : nullptr, wc.count, seen, hits);
          }
        }
        clear_ended(e * nw + w, (e * nw + w) * kWallSlots, seen);
      }
      gap = WallGap{gap_min, budget};
      min_gap = std::min(min_gap, gap_min);
    }
  }  // omp parallel
  skipped_ += skipped_walls;
  reach_valid_ = skip && nw > 0;
  min_gap_ = min_gap;
  scene_travel_at_run_ = travel.scene_travel();
  wall_travel_at_run_ = wall_travel;
  // Each thread's hits are in element (slot) order; merged, they are in slot
  // order for any thread count.
  hits_.clear();
  const auto by_slot = [](const WallHit& a, const WallHit& b) { return a.slot < b.slot; };
  for (const auto& v : hits_thread_) {
    const auto mid = static_cast<std::ptrdiff_t>(hits_.size());
    hits_.insert(hits_.end(), v.begin(), v.end());
    std::inplace_merge(hits_.begin(), hits_.begin() + mid, hits_.end(), by_slot);
  }
}

void FiberWallContacts::evaluate(const StepInput& in, const ElementTable& el, const WallSet& walls,
                                 std::size_t e, std::size_t w, const Segment& sa,
                                 const ContactGeometry& g, const contact::WallLineContact* line,
                                 int count, std::array<bool, kWallSlots>& seen,
                                 std::vector<WallHit>& hits) {
  const ContactElement& elm = el.elems[e];
  const WallState& ws = walls.walls()[w];
  const std::size_t base = (e * walls.size() + w) * kWallSlots;
  // History slot: by element end (s < 0.5 -> 0, s > 0.5 -> 1) where the
  // element has two contacts with this wall (a chord in the container
  // touches with both ends). The one contact of an element (always, for a
  // plane) stays in the slot that holds a history, whatever its type and s:
  // the spring remembers the material point its friction acts at
  // (ContactHistory::anchor_s, clamped into the part in contact), so an
  // element that rocks end 0 -> both -> end 1 keeps its stored force. (Until
  // issue 16 only both-ends line contacts kept it; an element tipping onto
  // its other end dropped the spring, slid until it had rebuilt it, and a
  // fiber at mu 1.4 on a slope at 0.9 of the friction angle walked off.)
  std::size_t k = g.s < 0.5 ? 0 : 1;
  // (decided from the histories, which a checkpoint holds, not from the
  // active flags, which it does not)
  const bool h0 = hist_[base].tangential_force.squaredNorm() > 0.0;
  const bool h1 = hist_[base + 1].tangential_force.squaredNorm() > 0.0;
  if ((g.spans_element || count == 1) && h0 != h1) k = h1 ? 1 : 0;
  const std::size_t slot = base + k;
  seen[k] = true;
  const contact::PairParams& p = walls.params(w, elm.material);
  // Normal force at g.s, friction at its material point st
  // (contact::wall_friction_point); v_rel takes each part's velocity from its
  // own point, so both forces do the power of their node loads (distribute /
  // point_velocity duality).
  const auto& nd = in.nodes;
  contact::ContactHistory& hist = hist_[slot];
  const Eigen::Vector3d d = sa.p1 - sa.p0;
  const double st = contact::wall_friction_point(g, d.norm(), hist);
  const Eigen::Vector3d pt = g.point + (st - g.s) * d;
  Eigen::Vector3d v_rel = el.point_velocity(nd, e, g.s, g.point) - ws.motion.velocity();
  if (st != g.s) {
    const Eigen::Vector3d vt = el.point_velocity(nd, e, st, pt) - ws.motion.velocity();
    v_rel = v_rel.dot(g.normal) * g.normal + (vt - vt.dot(g.normal) * g.normal);
  }
  const double m_damp = damping_mass(elm, g.type, g.contact_length);
  // (flat wall: the elastic normal force of U(p0, p1), its node loads applied as they are)
  const auto res = line ? contact::evaluate_contact(g, line->nf, p, elm.radius, m_damp, v_rel,
                                                    in.dt, hist)
                        : contact::evaluate_contact(g, p, elm.radius, m_damp, v_rel, in.dt, hist);
  hist.anchor_s = res.sticking ? st : g.s;  // a sliding contact's friction follows g.s
  WallHit hit{static_cast<std::uint32_t>(e), static_cast<std::uint32_t>(slot), g.type,
              g.s, res.normal_force, res.tangential_force, g.delta, res.force_on_a,
              g.point, g.theta, g.contact_length, st, res.tangential,
              line ? 0.0 : contact::wall_profile_energy(g, res.elastic_normal_force)};
  hit.sticking = res.sticking;
  if (line) {
    hit.line_f0 = line->elastic.f0;
    hit.line_f1 = line->elastic.f1;
    hit.line_p0 = line->p0;
    hit.line_p1 = line->p1;
    hit.line = true;
  }
  hits.push_back(hit);
}

void FiberWallContacts::clear_ended(std::size_t pair, std::size_t base,
                                    const std::array<bool, kWallSlots>& seen) {
  // A slot without a contact this step holds no history, whatever the flags
  // say (they are not part of a checkpoint: after a resume they may be
  // stale, and the history must not outlive the contact).
  std::uint8_t& live = live_[pair];
  std::uint8_t now = 0;
  for (std::size_t k = 0; k < kWallSlots; ++k) {
    if (seen[k])
      now = static_cast<std::uint8_t>(now | (1u << k));
    else if (live & (1u << k))
      hist_[base + k] = contact::ContactHistory{};
  }
  if (live != now) live = now;
}

double FiberWallContacts::add_elastic_energy(double e, const ElementTable& el,
                                             const WallSet& walls) const {
  const std::size_t nw = walls.size();
  for (const WallHit& h : hits_) {
    const ContactElement& elm = el.elems[h.element];
    const contact::PairParams& p = walls.params(wall_of(h, nw), elm.material);
    if (h.line)
      e += contact::wall_line_energy(h.line_p0, h.line_p1, wall_line_params(p, elm, gopt_));
    else
      e += contact::normal_energy<double>(h.type, p.normal, elm.radius, p.e_star, h.delta,
                                          h.theta, h.contact_length) +
           h.profile_energy;
    if (p.tangential == contact::TangentialModel::mindlin) e += spring_energy(hist_[h.slot]);
  }
  return e;
}

std::string FiberWallContacts::check_health(const ElementTable& el, const WallSet& walls,
                                            std::int64_t step) const {
  const double limit = max_overlap_ratio_;
  for (const WallHit& h : hits_) {
    const std::size_t e = h.element;
    const WallState& ws = walls.walls()[wall_of(h, walls.size())];
    if (h.delta > limit * el.elems[e].radius) {
      std::ostringstream os;
      os << "wall '" << ws.spec.name << "' overlap " << h.delta / el.elems[e].radius
         << " r exceeds contact.max_overlap_ratio = " << limit << " at step " << step
         << ": element " << e << " (fiber " << el.elems[e].fiber
         << "); likely cause: wall too fast or time step too large";
      return os.str();
    }
  }
  return {};
}

}  // namespace fiberdem
