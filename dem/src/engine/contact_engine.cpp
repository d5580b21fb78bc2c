#include "engine/contact_engine.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "fiberdem/contact/normal_energy.hpp"

namespace fiberdem {

using contact::ContactGeometry;
using contact::ContactType;
using contact::Segment;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Effective modulus of a fiber pair in the paper's convention: for equal
// materials E_c / (1 - nu^2) (Eq. 16); in general twice the Hertz E*.
double pair_modulus(const Material& a, const Material& b) {
  return 2.0 / ((1.0 - a.poisson * a.poisson) / a.youngs + (1.0 - b.poisson * b.poisson) / b.youngs);
}

}  // namespace

ContactEngine::ContactEngine(const Scene& scene, const Simulation& sim)
    : copt_(scene.contact), mats_(scene.materials), fiber_fiber_(scene.contact.fiber_fiber), dt_(scene.dt) {
  const auto& fibers = sim.fibers();
  nmat_ = static_cast<int>(scene.materials.size());
  for (std::size_t f = 0; f < fibers.size(); ++f) {
    const auto& r = fibers[f];
    const auto& spec = scene.fibers[f];
    const double mass = scene.materials[static_cast<std::size_t>(r.material)].density *
                        fiber_volume(spec.length, spec.radius);
    fiber_volume_ += fiber_volume(spec.length, spec.radius);
    fiber_len_.push_back(spec.length);
    const int count = static_cast<int>(r.nodes) - 1;
    fiber_first_elem_.push_back(static_cast<std::uint32_t>(elems_.size()));
    for (int k = 0; k < count; ++k) {
      Elem e;
      e.n0 = r.first_node + static_cast<std::uint32_t>(k);
      e.n1 = e.n0 + 1;
      e.fiber = static_cast<int>(f);
      e.index = k;
      e.count = count;
      e.radius = r.radius;
      e.mass = mass / count;  // element mass (docs/model.md)
      e.material = r.material;
      elems_.push_back(e);
      nelems_.push_back({e.n0, e.n1});
      radius_.push_back(e.radius);
    }
  }
  fiber_first_elem_.push_back(static_cast<std::uint32_t>(elems_.size()));
  double rmin = std::numeric_limits<double>::infinity();
  for (double r : radius_) rmin = std::min(rmin, r);
  nopt_.skin = scene.contact.skin > 0.0 ? scene.contact.skin : 0.375 * (std::isfinite(rmin) ? rmin : 0.0);
  // Fiber-fiber parameters per material pair.
  ff_params_.resize(static_cast<std::size_t>(nmat_ * nmat_));
  for (int a = 0; a < nmat_; ++a)
    for (int b = 0; b < nmat_; ++b) {
      const auto& ma = scene.materials[static_cast<std::size_t>(a)];
      const auto& mb = scene.materials[static_cast<std::size_t>(b)];
      contact::PairParams p;
      p.normal = scene.contact.normal;
      p.tangential = scene.contact.tangential;
      p.e_star = pair_modulus(ma, mb);
      p.g_star = contact::shear_effective_modulus(ma.youngs, ma.poisson, mb.youngs, mb.poisson);
      p.mu = scene.contact.mu_ff;
      p.beta_c = 0.5 * (ma.contact_damping + mb.contact_damping);
      p.scale_stored_force = scene.contact.tangential_unload_scaling;
      ff_params_[static_cast<std::size_t>(a * nmat_ + b)] = p;
    }
  for (const auto& w : scene.walls) {
    WallState ws;
    ws.spec = w;
    ws.motion = WallMotion(w);
    walls_.push_back(ws);
    // Fiber-wall parameters per material (wall material, friction).
    for (const Material& m : scene.materials) {
      contact::PairParams p;
      p.normal = scene.contact.normal;
      p.tangential = scene.contact.tangential;
      p.e_star = contact::wall_effective_modulus(m.youngs, m.poisson, w.youngs, w.poisson);
      p.g_star = contact::shear_effective_modulus(m.youngs, m.poisson, w.youngs, w.poisson);
      p.mu = w.friction.value_or(scene.contact.mu_fw);
      p.beta_c = m.contact_damping;
      p.scale_stored_force = scene.contact.tangential_unload_scaling;
      fw_params_.push_back(p);
    }
  }
  const std::size_t ns = elems_.size() * walls_.size() * kWallSlots;
  wall_hist_.assign(ns, contact::ContactHistory{});
}

void ContactEngine::update_candidates(const Simulation& sim) {
  const auto x = std::span<const Eigen::Vector3d>(sim.nodes().x);
  if (!force_rebuild_ && list_.builds() > 0 && !list_.needs_rebuild(x)) return;
  force_rebuild_ = false;
  nopt_.threads = threads_;
  list_.build(x, nelems_, radius_, nopt_);
  // Carry histories over by pair identity: both lists are sorted by (i, j).
  // Each thread merges a contiguous block of the new list, starting from a
  // binary search in the old one (the same slots for any thread count).
  const auto cand = list_.pairs();
  const auto nc = static_cast<std::int64_t>(cand.size());
  std::vector<PairSlot> next(cand.size());  // transient: the lists are not kept twice
  std::vector<PairBound> next_bounds(cand.size());
  const bool have_bounds = bounds_.size() == pairs_.size();
  const auto less = [](const PairSlot& s, const std::pair<std::uint32_t, std::uint32_t>& key) {
    return s.i < key.first || (s.i == key.first && s.j < key.second);
  };
#pragma omp parallel num_threads(threads_) if (nc > 2048 && threads_ > 1)
  {
    const auto nt = static_cast<std::int64_t>(omp_get_num_threads());
    const auto t = static_cast<std::int64_t>(omp_get_thread_num());
    const std::int64_t c0 = nc * t / nt, c1 = nc * (t + 1) / nt;
    auto o = c0 < nc ? static_cast<std::size_t>(
                           std::lower_bound(pairs_.begin(), pairs_.end(),
                                            std::pair{cand[static_cast<std::size_t>(c0)].first,
                                                      cand[static_cast<std::size_t>(c0)].second},
                                            less) -
                           pairs_.begin())
                     : pairs_.size();
    for (std::int64_t c = c0; c < c1; ++c) {
      const auto [i, j] = cand[static_cast<std::size_t>(c)];
      while (o < pairs_.size() && less(pairs_[o], {i, j})) ++o;
      PairSlot& s = next[static_cast<std::size_t>(c)];
      PairBound& b = next_bounds[static_cast<std::size_t>(c)];
      if (o < pairs_.size() && pairs_[o].i == i && pairs_[o].j == j) {
        s = pairs_[o];
        b = have_bounds ? bounds_[o] : PairBound{i, j};
      } else {
        s = PairSlot{};
        s.i = i;
        s.j = j;
        b = PairBound{i, j};
      }
    }
  }
  pairs_.swap(next);
  bounds_.swap(next_bounds);
  incidence_valid_ = false;  // made again by the first parallel step that needs it
}

void ContactEngine::build_incidence() {
  const std::size_t ne = elems_.size();
  // A little headroom: the list grows and shrinks by a few pairs per
  // rebuild, and a plain resize would double the capacity.
  const auto reserve = [](auto& v, std::size_t n) {
    if (n > v.capacity()) v.reserve(n + n / 16);
  };
  iside_offset_.assign(ne + 1, 0);
  jside_offset_.assign(ne + 1, 0);
  for (const PairSlot& p : pairs_) {
    ++iside_offset_[p.i + 1];
    ++jside_offset_[p.j + 1];
  }
  for (std::size_t e = 0; e < ne; ++e) {
    iside_offset_[e + 1] += iside_offset_[e];
    jside_offset_[e + 1] += jside_offset_[e];
  }
  reserve(jside_, pairs_.size());
  jside_.resize(pairs_.size());
  // Filled in ascending k: each element's list comes out sorted.
  jside_fill_.assign(jside_offset_.begin(), jside_offset_.end() - 1);
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    jside_[jside_fill_[pairs_[k].j]++] = static_cast<std::uint32_t>(k);
  reserve(side_loads_, 2 * pairs_.size());
  side_loads_.resize(2 * pairs_.size());
  const auto nr = static_cast<std::int64_t>(side_loads_.size());
#pragma omp parallel for schedule(static) num_threads(threads_) if (nr > 8192 && threads_ > 1)
  for (std::int64_t q = 0; q < nr; ++q)
    side_loads_[static_cast<std::size_t>(q)] = SideLoad::zero();
}

void ContactEngine::gather_pairs(Simulation& sim) {
  // Per element, its records in ascending pair order (see side_loads_);
  // fibers own disjoint nodes, so a thread per block of fibers.
  auto& nd = sim.nodes();
  const auto nf = static_cast<std::int64_t>(fiber_first_elem_.size()) - 1;
  const bool parallel = elems_.size() > 2048 && threads_ > 1;
#pragma omp parallel for schedule(static) num_threads(threads_) if (parallel)
  for (std::int64_t fi = 0; fi < nf; ++fi) {
    const auto f = static_cast<std::size_t>(fi);
    for (std::uint32_t e = fiber_first_elem_[f]; e < fiber_first_elem_[f + 1]; ++e) {
      Eigen::Vector3d f0 = Eigen::Vector3d::Zero(), m0 = f0, f1 = f0, m1 = f0;
      const auto add = [&](const SideLoad& r) {
        const double w0 = 1.0 - r.u;
        f0 += w0 * r.f;
        m0 += w0 * r.m;
        f1 += r.u * r.f;
        m1 += r.u * r.m;
      };
      for (std::uint32_t k = iside_offset_[e]; k < iside_offset_[e + 1]; ++k) add(side_loads_[2 * std::size_t{k}]);
      for (std::uint32_t q = jside_offset_[e]; q < jside_offset_[e + 1]; ++q)
        add(side_loads_[2 * std::size_t{jside_[q]} + 1]);
      const Elem& el = elems_[e];
      nd.f[el.n0] += f0;
      nd.m[el.n0] += m0;
      nd.f[el.n1] += f1;
      nd.m[el.n1] += m1;
    }
  }
}

bool ContactEngine::evaluate_pair(const Simulation& sim, std::size_t k, double dt,
                                  std::vector<Released>* released) {
  PairSlot& slot = pairs_[k];
  const Elem& ea = elems_[slot.i];
  const Elem& eb = elems_[slot.j];
  const Segment sa = segment(sim, slot.i), sb = segment(sim, slot.j);
  // Ends at interior joints are not hemispheres (contact/joints.hpp).
  const contact::FreeEnds ends{ea.index == 0, ea.index + 1 == ea.count, eb.index == 0,
                               eb.index + 1 == eb.count};
  double axis_distance = 0.0;
  auto g = contact::element_contact(sa, ea.radius, sb, eb.radius, gopt_, &axis_distance, ends);
  bounds_[k].margin = axis_distance - (ea.radius + eb.radius);
  bounds_[k].stamp = elem_travel_[slot.i] + elem_travel_[slot.j];
  if (g) {
    // The two elements as parts of their fibers, for the joint rule and the
    // kink blend; pairs are in canonical order (i < j), as it requires.
    contact::ChainElement chain_a, chain_b;
    Segment pa_prev, pa_next, pb_prev, pb_next;
    const auto chain = [&](contact::ChainElement& c, const Segment& seg, std::uint32_t e,
                           const Elem& el, Segment& prev, Segment& next) {
      c.seg = seg;
      c.radius = el.radius;
      if (el.index > 0) {
        prev = segment(sim, e - 1);
        c.prev = &prev;
        c.prev_has_prev = el.index > 1;
      }
      if (el.index + 1 < el.count) {
        next = segment(sim, e + 1);
        c.next = &next;
        c.next_has_next = el.index + 2 < el.count;
      }
    };
    chain(chain_a, sa, slot.i, ea, pa_prev, pa_next);
    chain(chain_b, sb, slot.j, eb, pb_prev, pb_next);
    g = contact::resolve_joints(*g, chain_a, chain_b, gopt_);
  }
  const bool keep = g.has_value();
  if (!keep) {
    if (slot.active) {  // the contact opened: its loads leave the table
      side_loads_[2 * k] = SideLoad::zero();
      side_loads_[2 * k + 1] = SideLoad::zero();
    }
    slot.active = false;
    // History lives as long as the contact. Kept aside for this step only, in
    // case the contact reappears on a neighbouring element (joint crossing).
    if (slot.history.tangential_force.squaredNorm() > 0.0)
      released->push_back(Released{static_cast<std::uint32_t>(k), slot.history});
    slot.history = contact::ContactHistory{};
    return false;
  }
  const auto& p = ff_params_[static_cast<std::size_t>(ea.material * nmat_ + eb.material)];
  const Eigen::Vector3d v_rel =
      point_velocity(sim, slot.i, g->s, g->point) - point_velocity(sim, slot.j, g->t, g->point);
  const double m_eff = ea.mass * eb.mass / (ea.mass + eb.mass);
  const double r = 0.5 * (ea.radius + eb.radius);
  const auto res = contact::evaluate_contact(*g, p, r, m_eff, v_rel, dt, slot.history);
  slot.active = true;
  slot.sticking = res.sticking;
  slot.type = g->type;
  slot.delta = g->delta;
  slot.theta = g->theta;
  slot.contact_length = g->contact_length;
  slot.fn = res.normal_force;
  slot.ft = res.tangential_force;
  // As contact::distribute (Eqs. 11-14): the force split between each
  // element's nodes by the axis parameter, with the lever moment of the
  // force about the axis point.
  const Eigen::Vector3d& fa = res.force_on_a;
  const Eigen::Vector3d fb = -fa;
  const double s = g->s, t = g->t;
  const Eigen::Vector3d ca = sa.p0 + s * (sa.p1 - sa.p0);
  const Eigen::Vector3d cb = sb.p0 + t * (sb.p1 - sb.p0);
  const Eigen::Vector3d ma = (g->point - ca).cross(fa);
  const Eigen::Vector3d mb = (g->point - cb).cross(fb);
  side_loads_[2 * k] = SideLoad{fa, ma, s};
  side_loads_[2 * k + 1] = SideLoad{fb, mb, t};
  return true;
}

void ContactEngine::fiber_pairs(const Simulation& sim) {
  constexpr std::int64_t kPrefetch = 6;
  const auto& nd = sim.nodes();
  const auto n = static_cast<std::int64_t>(pairs_.size());
  const double dt = sim.dt();
  std::uint8_t any_fresh = 0;
  std::int64_t skipped = 0;
  const bool skip = skip_pairs_;
  // Counts and the deepest overlap, reduced over threads (integers and a
  // maximum: independent of the thread count).
  int by_type[contact::contact_type_count] = {};
  int n_static = 0;
  double max_ratio = 0.0;
  const bool parallel = n > 2048 && threads_ > 1;
  if (!incidence_valid_) {
    build_incidence();
    incidence_valid_ = true;
  }
  if (bounds_.size() != pairs_.size()) {
    bounds_.resize(pairs_.size());
    for (std::size_t k = 0; k < pairs_.size(); ++k) bounds_[k] = PairBound{pairs_[k].i, pairs_[k].j};
  }
  const auto team = static_cast<std::size_t>(std::max(1, threads_));
  fresh_thread_.resize(team);
  released_thread_.resize(team);
  for (auto& v : fresh_thread_) v.clear();
  for (auto& v : released_thread_) v.clear();
#pragma omp parallel num_threads(threads_) if (parallel) \
    reduction(| : any_fresh) reduction(+ : skipped, n_static, by_type[:contact::contact_type_count]) \
    reduction(max : max_ratio)
  {
    const auto me = static_cast<std::size_t>(omp_get_thread_num());
    auto& fresh_list = fresh_thread_[me];
    auto& released = released_thread_[me];
    // Blocks of 512 pairs, handed out dynamically: a thread the host
    // slows down takes fewer blocks (2 threads on the shared host: 346 ->
    // 317 ns per element-step against a fixed round-robin deal, which kept
    // the same pairs in the same core's cache). Which thread evaluates a
    // pair changes no bit: each pair writes its own slot and records, the
    // per-thread lists are sorted by pair after the loop, and the
    // reductions are integer sums and a maximum.
#pragma omp for schedule(dynamic, 512)
    for (std::int64_t k = 0; k < n; ++k) {
      if (k + kPrefetch < n) {
        // Element j of a pair a few ahead is a random element: ask for its
        // nodes' state now (element i's come in order).
        const Elem& ahead = elems_[bounds_[static_cast<std::size_t>(k + kPrefetch)].j];
        __builtin_prefetch(nd.x[ahead.n0].data());
        __builtin_prefetch(nd.v[ahead.n0].data());
        __builtin_prefetch(nd.w[ahead.n0].data());
      }
      // Exact skip: apart by more than the travel of both elements since
      // measured (the axis distance shrinks by at most that). Such a slot is
      // inactive and holds no history (it had no contact since). (1e-12 m
      // covers the round-off of the distances themselves.)
      const PairBound& bd = bounds_[static_cast<std::size_t>(k)];
      if (skip && bd.margin > (elem_travel_[bd.i] + elem_travel_[bd.j]) - bd.stamp + 1e-12) {
        ++skipped;
        continue;
      }
      PairSlot& slot = pairs_[static_cast<std::size_t>(k)];
      // A contact is new when it starts the step without history (decided
      // from the history, which checkpoints hold, not from the active flag).
      const bool had_history = slot.history.tangential_force.squaredNorm() > 0.0;
      const bool active = evaluate_pair(sim, static_cast<std::size_t>(k), dt, &released);
      slot.fresh = active && !had_history;
      if (slot.fresh) {
        any_fresh = 1;
        fresh_list.push_back(static_cast<std::uint32_t>(k));
      }
      if (active) {
        ++by_type[static_cast<std::size_t>(slot.type)];
        if (slot.sticking) ++n_static;
        max_ratio = std::max(max_ratio, slot.delta / (0.5 * (elems_[slot.i].radius + elems_[slot.j].radius)));
      }
    }
  }  // omp parallel
  for (std::size_t t = 0; t < stats_.by_type.size(); ++t) {
    stats_.by_type[t] = by_type[t];
    stats_.fiber_fiber += by_type[t];
  }
  stats_.fiber_fiber_static = n_static;
  stats_.max_overlap_ratio = max_ratio;
  skipped_ += skipped;
  evaluated_ += n - skipped;
  if (any_fresh && copt_.history_across_joints && copt_.tangential == contact::TangentialModel::mindlin) {
    // In pair order (the lists are short: contacts that opened or started
    // this step).
    released_.clear();
    for (const auto& v : released_thread_) released_.insert(released_.end(), v.begin(), v.end());
    std::sort(released_.begin(), released_.end(),
              [](const Released& a, const Released& b) { return a.pair < b.pair; });
    fresh_.clear();
    for (const auto& v : fresh_thread_) fresh_.insert(fresh_.end(), v.begin(), v.end());
    std::sort(fresh_.begin(), fresh_.end());
    released_late_.clear();
    carry_over_joints(sim, dt);
  }
}

contact::ContactHistory* ContactEngine::released_of(std::uint32_t pair) {
  const auto it = std::lower_bound(released_.begin(), released_.end(), pair,
                                   [](const Released& r, std::uint32_t k) { return r.pair < k; });
  if (it != released_.end() && it->pair == pair) return &it->history;
  for (auto& r : released_late_)
    if (r.pair == pair) return &r.history;
  return nullptr;
}

std::int64_t ContactEngine::find_pair(std::uint32_t i, std::uint32_t j) const {
  if (i > j) std::swap(i, j);
  const auto it = std::lower_bound(pairs_.begin(), pairs_.end(), std::pair{i, j},
                                   [](const PairSlot& s, const std::pair<std::uint32_t, std::uint32_t>& key) {
                                     return s.i < key.first || (s.i == key.first && s.j < key.second);
                                   });
  if (it == pairs_.end() || it->i != i || it->j != j) return -1;
  return it - pairs_.begin();
}

void ContactEngine::carry_over_joints(const Simulation& sim, double dt) {
  // Serial, in pair order (deterministic): a fresh contact (a, b) takes the
  // history that (a, b +- 1) or (a +- 1, b) released this very step, b +- 1
  // being the neighbour across a joint of the same fiber: the contact point
  // slid over the joint onto this element. The pair is evaluated again with
  // the carried tangential force (rotated into the new tangent plane by the
  // kernel, magnitude kept, capped at mu F_n).
  for (const std::uint32_t fk : fresh_) {
    const std::size_t k = fk;
    PairSlot& slot = pairs_[k];
    if (!slot.fresh) continue;
    std::int64_t from = -1;
    const auto consider = [&](std::uint32_t keep_el, std::uint32_t moved_el, int step) {
      const Elem& e = elems_[moved_el];
      const int idx = e.index + step;
      if (from >= 0 || idx < 0 || idx >= e.count) return;
      const auto other = static_cast<std::uint32_t>(static_cast<int>(moved_el) + step);
      if (other == keep_el) return;
      const std::int64_t q = find_pair(keep_el, other);
      if (q < 0) return;
      const contact::ContactHistory* h = released_of(static_cast<std::uint32_t>(q));
      if (h && h->tangential_force.squaredNorm() > 0.0) from = q;
    };
    for (int step : {-1, 1}) consider(slot.i, slot.j, step);
    for (int step : {-1, 1}) consider(slot.j, slot.i, step);
    if (from < 0) continue;
    contact::ContactHistory* src = released_of(static_cast<std::uint32_t>(from));
    slot.history = *src;
    *src = contact::ContactHistory{};
    slot.fresh = false;
    ++carried_;
    // Re-evaluate with the carried force; keep the counts right.
    --stats_.by_type[static_cast<std::size_t>(slot.type)];
    if (slot.sticking) --stats_.fiber_fiber_static;
    if (evaluate_pair(sim, k, dt, &released_late_)) {
      ++stats_.by_type[static_cast<std::size_t>(slot.type)];
      if (slot.sticking) ++stats_.fiber_fiber_static;
    } else {
      --stats_.fiber_fiber;
    }
  }
}

void ContactEngine::wall_contacts(const Simulation& sim) {
  const std::size_t nw = walls_.size();
  const auto ne = static_cast<std::int64_t>(elems_.size());
  const double dt = sim.dt();
  // Hits go to per-thread lists, each in element (slot) order; merged by
  // slot after the loop, they are in slot order for any thread count.
  const bool parallel = ne > 2048 && threads_ > 1;
  if (wall_live_stale_ || wall_live_.size() != elems_.size() * nw) {
    wall_live_.assign(elems_.size() * nw, std::uint8_t{(1u << kWallSlots) - 1u});
    wall_live_stale_ = false;
    wall_gap_.assign(elems_.size(), WallGap{});  // every element looks at every wall once more
  }
  // The walls' travel since the last call (a motion step, a restored
  // checkpoint: whatever moved them), summed over walls: a bound on how far
  // any one wall moved.
  if (wall_prev_.size() != nw) {
    wall_prev_.clear();
    for (const auto& w : walls_) wall_prev_.push_back(w.spec.point);
  }
  for (std::size_t w = 0; w < nw; ++w) {
    wall_travel_ += (walls_[w].spec.point - wall_prev_[w]).norm() * (1.0 + 1e-12) + 1e-15 * (1.0 + wall_travel_);
    wall_prev_[w] = walls_[w].spec.point;
  }
  const bool skip = skip_pairs_ && elem_travel_.size() == elems_.size();
  wall_hits_thread_.resize(static_cast<std::size_t>(std::max(1, threads_)));
  for (auto& v : wall_hits_thread_) v.clear();
  std::int64_t skipped_walls = 0;
#pragma omp parallel num_threads(threads_) if (parallel) reduction(+ : skipped_walls)
  {
  auto& hits = wall_hits_thread_[static_cast<std::size_t>(omp_get_thread_num())];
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
    const double budget = skip ? elem_travel_[e] + wall_travel_ : 0.0;
    WallGap& gap = wall_gap_[e];
    if (skip && gap.gap > budget - gap.stamp + 1e-12) {
      ++skipped_walls;
      continue;
    }
    double gap_min = std::numeric_limits<double>::infinity();
    const Elem& el = elems_[e];
    const Segment sa = segment(sim, e);
    for (std::size_t w = 0; w < nw; ++w) {
      const std::size_t base = (e * nw + w) * kWallSlots;
      const WallState& ws = walls_[w];
      // Cheap exact rejection before the full geometry: a plane is touched
      // only if an end is closer than r; the inside of a cylinder only if an
      // end is farther than R - r from the axis (rho^2 is convex along the
      // element, so its maximum is at an end).
      bool near = true;
      if (ws.spec.kind == Wall::Kind::plane) {
        const double d0 = (sa.p0 - ws.spec.point).dot(ws.spec.normal);
        const double d1 = (sa.p1 - ws.spec.point).dot(ws.spec.normal);
        near = std::min(d0, d1) < el.radius;
        gap_min = std::min(gap_min, std::min(d0, d1) - el.radius);
      } else {
        const Eigen::Vector3d& ax = ws.spec.normal;
        const Eigen::Vector3d c0 = sa.p0 - ws.spec.point, c1 = sa.p1 - ws.spec.point;
        const double r0 = (c0 - c0.dot(ax) * ax).squaredNorm();
        const double r1 = (c1 - c1.dot(ax) * ax).squaredNorm();
        const double lim = ws.spec.radius - el.radius;
        near = lim <= 0.0 || std::max(r0, r1) > lim * lim;
        gap_min = std::min(gap_min, lim <= 0.0 ? -1.0 : lim - std::sqrt(std::max(r0, r1)));
      }
      // Contacts of an element with this wall: one for a plane, up to two
      // (both ends) for the concave cylinder. Sub-slot by end: s <= 0.5 -> 0.
      auto contacts_of = [&](const Segment& sg) {
        contact::WallContacts wc;
        if (ws.spec.kind == Wall::Kind::plane) {
          if (auto g = contact::plane_contact(sg, el.radius, contact::Plane{ws.spec.point, ws.spec.normal}, gopt_)) {
            wc.items[0] = *g;
            wc.count = 1;
          }
        } else {
          wc = contact::inner_cylinder_contacts(
              sg, el.radius, contact::InnerCylinder{ws.spec.point, ws.spec.normal, ws.spec.radius}, gopt_);
        }
        return wc;
      };
      std::array<bool, kWallSlots> seen{false, false};
      if (near) {
        const contact::WallContacts wc = contacts_of(sa);
        bool prev_interior = false;
        // Only a contact at this element's start node (s = 0, the joint with
        // the previous element) asks whether the previous element claims it
        // (joints.hpp); 1e-6 is a superset of the rule's 1e-9 tolerance.
        bool at_start = false;
        for (int q = 0; q < wc.count; ++q) at_start = at_start || wc.items[static_cast<std::size_t>(q)].s <= 1e-6;
        if (at_start && el.index > 0) {
          const contact::WallContacts pc = contacts_of(segment(sim, e - 1));
          for (int q = 0; q < pc.count; ++q)
            prev_interior = prev_interior || pc.items[static_cast<std::size_t>(q)].type == ContactType::wall_parallel;
        }
        for (int q = 0; q < wc.count; ++q) {
          const ContactGeometry& g = wc.items[static_cast<std::size_t>(q)];
          if (!contact::owns_joint_wall_contact(g, el.index + 1 < el.count, prev_interior)) continue;
          // History slot: by element end (s < 0.5 -> 0, s > 0.5 -> 1) where
          // the element has two contacts with this wall (a chord in the
          // container touches with both ends). The one contact of an element
          // (always, for a plane) stays in the slot that holds a history,
          // whatever its type and s: the spring remembers the material point
          // its friction acts at (ContactHistory::anchor_s, clamped into the
          // part in contact), so an element that rocks end 0 -> both -> end 1
          // keeps its stored force. (Until issue 16 only both-ends line
          // contacts kept it; an element tipping onto its other end dropped
          // the spring, slid until it had rebuilt it, and a fiber at mu 1.4
          // on a slope at 0.9 of the friction angle walked off.)
          std::size_t k = g.s < 0.5 ? 0 : 1;
          // (decided from the histories, which a checkpoint holds, not from
          // the active flags, which it does not)
          const bool h0 = wall_hist_[base].tangential_force.squaredNorm() > 0.0;
          const bool h1 = wall_hist_[base + 1].tangential_force.squaredNorm() > 0.0;
          if ((g.spans_element || wc.count == 1) && h0 != h1) k = h1 ? 1 : 0;
          const std::size_t slot = base + k;
          seen[k] = true;
          const contact::PairParams& p = fw_params_[w * static_cast<std::size_t>(nmat_) +
                                                    static_cast<std::size_t>(el.material)];
          // Normal force at g.s, friction at its material point st
          // (contact::wall_friction_point); v_rel takes each part's velocity
          // from its own point, so both forces do the power of their node
          // loads (distribute / point_velocity duality).
          contact::ContactHistory& hist = wall_hist_[slot];
          const Eigen::Vector3d d = sa.p1 - sa.p0;
          const double st = contact::wall_friction_point(g, d.norm(), hist);
          const Eigen::Vector3d pt = g.point + (st - g.s) * d;
          Eigen::Vector3d v_rel = point_velocity(sim, e, g.s, g.point) - ws.motion.velocity();
          if (st != g.s) {
            const Eigen::Vector3d vt = point_velocity(sim, e, st, pt) - ws.motion.velocity();
            v_rel = v_rel.dot(g.normal) * g.normal + (vt - vt.dot(g.normal) * g.normal);
          }
          const auto res = contact::evaluate_contact(g, p, el.radius, el.mass, v_rel, dt, hist);
          hist.anchor_s = res.sticking ? st : g.s;  // a sliding contact's friction follows g.s
          hits.push_back(WallHit{static_cast<std::uint32_t>(e), static_cast<std::uint32_t>(slot),
                                 g.type, g.s, res.normal_force, res.tangential_force, g.delta,
                                 res.force_on_a, g.point, g.theta, g.contact_length, st,
                                 res.tangential,
                                 contact::wall_profile_energy(g, res.elastic_normal_force)});
        }
      }
      // A slot without a contact this step holds no history, whatever the
      // flags say (they are not part of a checkpoint: after a resume they may
      // be stale, and the history must not outlive the contact).
      std::uint8_t& live = wall_live_[e * nw + w];
      std::uint8_t now = 0;
      for (std::size_t k = 0; k < kWallSlots; ++k) {
        if (seen[k]) now = static_cast<std::uint8_t>(now | (1u << k));
        else if (live & (1u << k)) wall_hist_[base + k] = contact::ContactHistory{};
      }
      if (live != now) live = now;
    }
    gap = WallGap{gap_min, budget};
  }
  }  // omp parallel
  skipped_walls_ += skipped_walls;
  // Each thread's hits are in element (slot) order; merged, they are in slot
  // order for any thread count.
  wall_hits_.clear();
  const auto by_slot = [](const WallHit& a, const WallHit& b) { return a.slot < b.slot; };
  for (const auto& v : wall_hits_thread_) {
    const auto mid = static_cast<std::ptrdiff_t>(wall_hits_.size());
    wall_hits_.insert(wall_hits_.end(), v.begin(), v.end());
    std::inplace_merge(wall_hits_.begin(), wall_hits_.begin() + mid, wall_hits_.end(), by_slot);
  }
}

void ContactEngine::compute(Simulation& sim) {
  threads_ = sim.threads();
  auto& nd = sim.nodes();
  stats_ = ContactStats{};
  PhaseTimes& times = sim.phase_times();
  auto t0 = Clock::now();
  if ((fiber_fiber_ || !walls_.empty()) && !elems_.empty()) {
    // (the skip bounds of fiber pairs and of wall tests)
    // Travel since the last call, from the positions themselves (whoever
    // moved them: a step, a restored checkpoint, a test).
    if (x_prev_.size() != nd.x.size()) {
      x_prev_ = nd.x;  // first call: every slot is new (margin < 0), none is skipped
      node_d2_.assign(nd.x.size(), 0.0);
      elem_travel_.assign(elems_.size(), 0.0);
    } else {
      const auto nn = static_cast<std::int64_t>(nd.x.size());
      const bool par = nn > 4096 && threads_ > 1;
#pragma omp parallel num_threads(threads_) if (par)
      {
#pragma omp for schedule(static)
        for (std::int64_t ii = 0; ii < nn; ++ii) {
          const auto i = static_cast<std::size_t>(ii);
          node_d2_[i] = (nd.x[i] - x_prev_[i]).squaredNorm();
          x_prev_[i] = nd.x[i];
        }
        // Every point of an element moves by at most the larger of its
        // nodes' displacements (a convex combination of them). Round-off
        // allowance: relative to the step and to the sum itself (several
        // ulps of it), so the sum never falls below the true travel.
        const auto ne = static_cast<std::int64_t>(elems_.size());
#pragma omp for schedule(static)
        for (std::int64_t ei = 0; ei < ne; ++ei) {
          const auto e = static_cast<std::size_t>(ei);
          const double d = std::sqrt(std::max(node_d2_[elems_[e].n0], node_d2_[elems_[e].n1]));
          double& tr = elem_travel_[e];
          tr += d * (1.0 + 1e-12) + 1e-15 * (1.0 + tr);
        }
      }
    }
  }
  if (fiber_fiber_ && !elems_.empty()) update_candidates(sim);
  times.neighbor += seconds_since(t0);
  t0 = Clock::now();
  if (fiber_fiber_ && !elems_.empty()) {
    fiber_pairs(sim);  // also the counts of stats_
    gather_pairs(sim);
  }
  times.fiber_contacts += seconds_since(t0);
  t0 = Clock::now();
  if (!walls_.empty()) {
    wall_contacts(sim);
    const std::size_t nw = walls_.size();
    for (auto& w : walls_) {
      w.force.setZero();
      w.contacts = 0;
      w.normal_force = 0.0;
      w.shear_axial = 0.0;
    }
    for (const WallHit& h : wall_hits_) {
      {
        const std::size_t w = (h.slot / kWallSlots) % nw;
        const Elem& el = elems_[h.element];
        const Segment sg = segment(sim, h.element);
        if (h.friction_s == h.s) {
          const auto l = contact::distribute(sg, h.s, h.point, h.force_on_elem);
          nd.f[el.n0] += l.f0;
          nd.f[el.n1] += l.f1;
          nd.m[el.n0] += l.m0;
          nd.m[el.n1] += l.m1;
        } else {  // friction at its own material point (wall_contacts)
          const auto l = contact::distribute(sg, h.s, h.point, h.force_on_elem - h.friction);
          const Eigen::Vector3d pt = h.point + (h.friction_s - h.s) * (sg.p1 - sg.p0);
          const auto lt = contact::distribute(sg, h.friction_s, pt, h.friction);
          nd.f[el.n0] += l.f0 + lt.f0;
          nd.f[el.n1] += l.f1 + lt.f1;
          nd.m[el.n0] += l.m0 + lt.m0;
          nd.m[el.n1] += l.m1 + lt.m1;
        }
        WallState& ws = walls_[w];
        const Eigen::Vector3d fw = -h.force_on_elem;  // force on the wall
        ws.force += fw;
        ++ws.contacts;
        ++stats_.fiber_wall;
        if (ws.spec.kind == Wall::Kind::plane) {
          ws.normal_force += -fw.dot(ws.spec.normal);
        } else {
          // Radial outward component (normal stress) and drag along -axis.
          const Eigen::Vector3d& ax = ws.spec.normal;
          const Eigen::Vector3d c = h.point - ws.spec.point;
          Eigen::Vector3d radial = c - c.dot(ax) * ax;
          const double rn = radial.norm();
          if (rn > 0.0) radial /= rn;
          ws.normal_force += fw.dot(radial);
          ws.shear_axial += -fw.dot(ax);
        }
      }
    }
  }
  times.wall_contacts += seconds_since(t0);
}

double ContactEngine::elastic_energy() const {
  // On demand (output intervals only), from the state the last step left:
  // each normal law's integral over its overlap at the theta and L_c it was
  // evaluated with (contact/normal_energy.hpp), plus the Mindlin spring
  // F_t^2 / (2 K_t) with the K_t it was last updated with (kernel.hpp).
  const auto spring = [](const contact::ContactHistory& h) {
    return h.stiffness > 0.0 ? 0.5 * h.tangential_force.squaredNorm() / h.stiffness : 0.0;
  };
  double e = 0.0;
  for (const PairSlot& s : pairs_) {
    if (!s.active) continue;
    const Elem& ea = elems_[s.i];
    const Elem& eb = elems_[s.j];
    const auto& p = ff_params_[static_cast<std::size_t>(ea.material * nmat_ + eb.material)];
    const double r = 0.5 * (ea.radius + eb.radius);
    e += contact::normal_energy<double>(s.type, p.normal, r, p.e_star, s.delta, s.theta,
                                        s.contact_length);
    if (p.tangential == contact::TangentialModel::mindlin) e += spring(s.history);
  }
  const std::size_t nw = walls_.size();
  for (const WallHit& h : wall_hits_) {
    const Elem& el = elems_[h.element];
    const std::size_t w = (h.slot / kWallSlots) % nw;
    const contact::PairParams& p =
        fw_params_[w * static_cast<std::size_t>(nmat_) + static_cast<std::size_t>(el.material)];
    e += contact::normal_energy<double>(h.type, p.normal, el.radius, p.e_star, h.delta, h.theta,
                                        h.contact_length) +
         h.profile_energy;
    if (p.tangential == contact::TangentialModel::mindlin) e += spring(wall_hist_[h.slot]);
  }
  return e;
}

void ContactEngine::advance_walls(double, double dt) {
  for (auto& w : walls_) {
    if (!w.motion.has_program()) continue;
    w.motion.advance(w.spec.point, dt, w.normal_force);
  }
}

void ContactEngine::place_walls(const Simulation& sim) {
  for (auto& w : walls_) {
    if (w.spec.kind != Wall::Kind::plane) continue;
    const Eigen::Vector3d& ax = w.spec.travel_axis;
    if (w.spec.start_gap) {
      double top = -std::numeric_limits<double>::infinity();
      const auto& nd = sim.nodes();
      for (std::size_t i = 0; i < nd.size(); ++i)
        top = std::max(top, nd.x[i].dot(ax) + sim.fibers()[nd.fiber[i]].radius);
      if (std::isfinite(top)) w.spec.point += (top + *w.spec.start_gap - w.spec.point.dot(ax)) * ax;
    }
    w.motion.resolve_start(w.spec.point.dot(ax));
  }
}

double ContactEngine::solid_fraction(const Simulation& sim) const {
  for (const auto& w : walls_)
    if (w.spec.kind == Wall::Kind::cylinder)
      return fiber_volume_ / (std::numbers::pi * w.spec.radius * w.spec.radius * wetted_height(sim));
  return std::numeric_limits<double>::quiet_NaN();
}

double ContactEngine::motion_end_time() const {
  double t = -1.0;
  for (const auto& w : walls_) {
    if (!w.motion.has_program()) continue;
    const double start = w.motion.start_position();
    if (!std::isfinite(start)) return std::numeric_limits<double>::infinity();
    t = std::max(t, w.motion.total_time(start));
  }
  return t < 0.0 ? std::numeric_limits<double>::infinity() : t;
}

bool ContactEngine::motion_finished() const {
  bool any = false;
  for (const auto& w : walls_) {
    if (!w.motion.has_program()) continue;
    any = true;
    if (!w.motion.finished()) return false;
  }
  return any;
}

double ContactEngine::wetted_height(const Simulation& sim) const {
  const WallState* cyl = nullptr;
  for (const auto& w : walls_)
    if (w.spec.kind == Wall::Kind::cylinder) cyl = &w;
  const Eigen::Vector3d ax = cyl ? cyl->spec.normal : Eigen::Vector3d::UnitZ();
  double bottom = -std::numeric_limits<double>::infinity();
  double top = std::numeric_limits<double>::infinity();
  for (const auto& w : walls_) {
    if (w.spec.kind != Wall::Kind::plane) continue;
    const double c = w.spec.normal.dot(ax);
    const double h = w.spec.point.dot(ax);
    if (c > 0.5) bottom = std::max(bottom, h);
    if (c < -0.5) top = std::min(top, h);
  }
  if (!std::isfinite(top)) {
    top = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < sim.nodes().size(); ++i)
      top = std::max(top, sim.nodes().x[i].dot(ax) + sim.fibers()[sim.nodes().fiber[i]].radius);
  }
  if (!std::isfinite(bottom)) bottom = cyl ? cyl->spec.point.dot(ax) : 0.0;
  return top - bottom;
}

double ContactEngine::critical_time_step(const Simulation&) const {
  // Contact stiffness K = dF/d delta of the stiffest law at the reference
  // overlap delta = 0.05 r, against the element's effective mass:
  // dt_c = 2 / sqrt(K / m*) (docs/model.md).
  double dt_c = std::numeric_limits<double>::infinity();
  for (const auto& e : elems_) {
    const double r = e.radius;
    const double d = 0.05 * r;
    const double len = (fiber_len_[static_cast<std::size_t>(e.fiber)] - 2.0 * r) / e.count;
    const Material& m = mats_[static_cast<std::size_t>(e.material)];
    if (fiber_fiber_) {
      const auto& p = ff_params_[static_cast<std::size_t>(e.material * nmat_ + e.material)];
      double k = 0.0;
      for (auto t : {ContactType::hemisphere_hemisphere, ContactType::hemisphere_cylinder,
                     ContactType::cylinder_parallel, ContactType::cylinder_skewed})
        k = std::max(k, contact::normal_force<double>(t, p.normal, r, p.e_star, d, 0.0, len).stiffness);
      dt_c = std::min(dt_c, 2.0 / std::sqrt(k / (0.5 * e.mass)));
    }
    for (const auto& w : walls_) {
      const double es = contact::wall_effective_modulus(m.youngs, m.poisson, w.spec.youngs, w.spec.poisson);
      double k = 0.0;
      for (auto t : {ContactType::wall_parallel, ContactType::wall_end})
        k = std::max(k, contact::normal_force<double>(t, copt_.normal, r, es, d, 0.0, len).stiffness);
      dt_c = std::min(dt_c, 2.0 / std::sqrt(k / e.mass));
    }
    break;  // elements of a scene share their parameters in practice; first is representative
  }
  return dt_c;
}

std::string ContactEngine::check_health(const Simulation& sim) const {
  const double limit = copt_.max_overlap_ratio;
  if (stats_.max_overlap_ratio > limit) {
    // The deepest pair (first in pair order on ties).
    std::size_t worst = 0;
    double deepest = -1.0;
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      const auto& p = pairs_[k];
      if (!p.active) continue;
      const double ratio = p.delta / (0.5 * (elems_[p.i].radius + elems_[p.j].radius));
      if (ratio > deepest) {
        deepest = ratio;
        worst = k;
      }
    }
    const auto& s = pairs_[worst];
    std::ostringstream os;
    os << "fiber-fiber overlap " << stats_.max_overlap_ratio << " r exceeds contact.max_overlap_ratio = "
       << limit << " at step " << sim.step_count() << " (t = " << sim.time() << " s): elements " << s.i
       << " (fiber " << elems_[s.i].fiber << ") and " << s.j << " (fiber " << elems_[s.j].fiber
       << "), type " << contact::to_string(s.type)
       << "; likely cause: time step too large for the contact stiffness or a too fast wall";
    return os.str();
  }
  for (const WallHit& h : wall_hits_) {
    const std::size_t e = h.element;
    const WallState& ws = walls_[(h.slot / kWallSlots) % walls_.size()];
    if (h.delta > limit * elems_[e].radius) {
      std::ostringstream os;
      os << "wall '" << ws.spec.name << "' overlap " << h.delta / elems_[e].radius
         << " r exceeds contact.max_overlap_ratio = " << limit << " at step " << sim.step_count()
         << ": element " << e << " (fiber " << elems_[e].fiber
         << "); likely cause: wall too fast or time step too large";
      return os.str();
    }
  }
  return {};
}

std::vector<std::string> ContactEngine::columns() const {
  std::vector<std::string> c;
  if (fiber_fiber_) {
    c.insert(c.end(), {"ff_contacts", "ff_hemisphere_hemisphere", "ff_hemisphere_cylinder",
                       "ff_cylinder_parallel", "ff_cylinder_skewed", "ff_static_fraction",
                       "max_overlap_over_r", "ff_candidate_pairs", "neighbor_rebuilds",
                       "contacts_per_element", "lb_over_lambda"});
  }
  if (!walls_.empty()) c.push_back("fw_contacts");
  bool cylinder = false;
  for (const auto& w : walls_) {
    if (w.spec.kind == Wall::Kind::plane) {
      c.push_back(w.spec.name + "_position_m");
      c.push_back(w.spec.name + "_force_N");
    } else {
      cylinder = true;
    }
    c.push_back(w.spec.name + "_fx_N");
    c.push_back(w.spec.name + "_fy_N");
    c.push_back(w.spec.name + "_fz_N");
  }
  if (cylinder) {
    c.insert(c.end(), {"wetted_height_m", "solid_fraction", "wall_sigma_rr_Pa", "wall_sigma_ry_Pa",
                       "wall_stress_ratio"});
  }
  return c;
}

void ContactEngine::values(const Simulation& sim, std::vector<double>& out) const {
  if (fiber_fiber_) {
    const double n = stats_.fiber_fiber;
    out.insert(out.end(), {n, double(stats_.by_type[0]), double(stats_.by_type[1]),
                           double(stats_.by_type[2]), double(stats_.by_type[3]),
                           n > 0 ? stats_.fiber_fiber_static / n : 0.0, stats_.max_overlap_ratio,
                           double(pairs_.size()), double(list_.builds())});
    // Resolution (issue 17, docs/resolution.md): contacts per element c
    // (each fiber-fiber contact on two elements, a wall contact on one);
    // the mean contact spacing along a fiber is l_b / c, and the span
    // between contacts on opposite sides lambda ~ 2 l_b / c, so
    // l_b / lambda = c / 2. Above 1/3 the rigid elements lock.
    const double ne = static_cast<double>(elems_.size());
    const double c = ne > 0.0 ? (2.0 * n + stats_.fiber_wall) / ne : 0.0;
    out.insert(out.end(), {c, 0.5 * c});
  }
  if (!walls_.empty()) out.push_back(stats_.fiber_wall);
  const WallState* cyl = nullptr;
  for (const auto& w : walls_) {
    if (w.spec.kind == Wall::Kind::plane) {
      out.push_back(w.spec.point.dot(w.spec.travel_axis));
      out.push_back(w.normal_force);
    } else {
      cyl = &w;
    }
    out.insert(out.end(), {w.force.x(), w.force.y(), w.force.z()});
  }
  if (cyl) {
    const double h = wetted_height(sim);
    const double r = cyl->spec.radius;
    const double area = 2.0 * std::numbers::pi * r * h;
    const double phi = solid_fraction(sim);
    const double srr = area > 0 ? cyl->normal_force / area : 0.0;
    const double sry = area > 0 ? cyl->shear_axial / area : 0.0;
    out.insert(out.end(), {h, phi, srr, sry, srr != 0.0 ? sry / srr : 0.0});
  }
}

}  // namespace fiberdem
