#include "engine/fiber_contacts.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "contact/fiber_line.hpp"
#include "contact/normal_energy.hpp"

namespace fiberdem {

using contact::ContactType;
using contact::Segment;

namespace {

// Effective modulus of a fiber pair in the paper's convention: for equal
// materials E_c / (1 - nu^2) (Eq. 16); in general twice the Hertz E*.
double pair_modulus(const Material& a, const Material& b) {
  return 2.0 /
         ((1.0 - a.poisson * a.poisson) / a.youngs + (1.0 - b.poisson * b.poisson) / b.youngs);
}

}  // namespace

FiberPairContacts::FiberPairContacts(const Scene& scene)
    : nmat_(static_cast<int>(scene.materials.size())),
      max_overlap_ratio_(scene.contact.max_overlap_ratio),
      carry_history_(scene.contact.history_across_joints &&
                     scene.contact.tangential == contact::TangentialModel::mindlin),
      curved_(scene.contact.curved_elements),
      compliant_(scene.contact.local_compliance),
      line_energy_(scene.contact.parallel_line_energy) {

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
}

void FiberPairContacts::lay_out(const ElementTable& el, const PairTable& table, int threads) {
  const auto& pairs = table.slots();
  const std::size_t ne = el.size();
  // A little headroom: the list grows and shrinks by a few pairs per
  // rebuild, and a plain resize would double the capacity.
  const auto reserve = [](auto& v, std::size_t n) {
    if (n > v.capacity()) v.reserve(n + n / 16);
  };
  inc_.iside_offset.assign(ne + 1, 0);
  inc_.jside_offset.assign(ne + 1, 0);
  for (const PairSlot& p : pairs) {
    ++inc_.iside_offset[p.i + 1];
    ++inc_.jside_offset[p.j + 1];
  }
  for (std::size_t e = 0; e < ne; ++e) {
    inc_.iside_offset[e + 1] += inc_.iside_offset[e];
    inc_.jside_offset[e + 1] += inc_.jside_offset[e];
  }
  reserve(inc_.jside, pairs.size());
  inc_.jside.resize(pairs.size());
  // Filled in ascending k: each element's list comes out sorted.
  jside_fill_.assign(inc_.jside_offset.begin(), inc_.jside_offset.end() - 1);
  for (std::size_t k = 0; k < pairs.size(); ++k)
    inc_.jside[jside_fill_[pairs[k].j]++] = static_cast<std::uint32_t>(k);
  reserve(side_loads_, 2 * pairs.size());
  side_loads_.resize(2 * pairs.size());
  const auto nr = static_cast<std::int64_t>(side_loads_.size());
#pragma omp parallel for schedule(static) num_threads(threads) if (nr > 8192 && threads > 1)
  for (std::int64_t q = 0; q < nr; ++q)
    side_loads_[static_cast<std::size_t>(q)] = contact::LeverLoad::zero();
  if (curved_) couples_.assign(side_loads_.size(), Eigen::Vector3d::Zero());
}

ElementArc FiberPairContacts::element_arc(const StepInput& in, const ElementTable& el,
                                          std::uint32_t e, const Segment& seg) const {
  ElementArc arc;
  const Eigen::Vector3d d = seg.p1 - seg.p0;
  arc.length = d.norm();
  arc.tangent = d / arc.length;
  // dtheta = -M / K_bend (the bond's moment on n1 restores theta_1 - theta_0).
  // The bonds are updated after the contacts (Simulation::compute_forces), so
  // M is last step's: the drift's rotation dt (w1 - w0) (the increment the
  // bond update is about to make, Eq. 6) brings it to now. A lagged bend
  // feeds the contact stiffness back one step late, which pumps energy.
  const ContactElement& ce = el.elems[e];
  const Eigen::Vector3d dw = in.nodes.w[ce.n1] - in.nodes.w[ce.n0];
  arc.bend = (-ce.bend_flex) * (*in.bonds)[e].bend_moment +
             in.dt * (dw - dw.dot(arc.tangent) * arc.tangent);
  return arc;
}

void FiberPairContacts::update_arcs(const StepInput& in, const ElementTable& el) {
  const std::size_t ne = el.size();
  arcs_.resize(ne);
  reach_.resize(ne);
  const auto n = static_cast<std::int64_t>(ne);
#pragma omp parallel for schedule(static) num_threads(in.threads) if (n > 2048 && in.threads > 1)
  for (std::int64_t q = 0; q < n; ++q) {
    const auto e = static_cast<std::size_t>(q);
    arcs_[e] = element_arc(in, el, static_cast<std::uint32_t>(e), el.segment(in.nodes, e));
    reach_[e] = arcs_[e].max_offset();
  }
}

// Pair k's contact as its law sees it: the closest-point geometry (on the
// arcs for curved elements), the joint rule, the near-parallel line contact,
// and the arcs' offsets at the contact point.
struct FiberPairContacts::PairGeometry {
  std::optional<contact::ContactGeometry> g;
  std::optional<contact::FiberLineContact> line;
  ElementArc arc_a, arc_b;
  double reach_a = 0.0, reach_b = 0.0;
  Eigen::Vector3d u_a = Eigen::Vector3d::Zero(), u_b = Eigen::Vector3d::Zero();
};

bool FiberPairContacts::evaluate_pair(const StepInput& in, const ElementTable& el, PairTable& table,
                                      const TravelBounds& travel, std::size_t k,
                                      std::vector<Released>* released) {
  PairSlot& slot = table.slots()[k];
  PairGeometry pg;
  pair_geometry(in, el, slot, table.bounds()[k], travel, pg);
  if (!pg.g) {
    open_pair(k, slot, released);
    return false;
  }
  const contact::ContactResult res = pair_law(in, el, slot, pg);
  write_pair_loads(k, el.segment(in.nodes, slot.i), el.segment(in.nodes, slot.j), pg, res);
  return true;
}

void FiberPairContacts::pair_geometry(const StepInput& in, const ElementTable& el,
                                      const PairSlot& slot, PairBound& bound,
                                      const TravelBounds& travel, PairGeometry& pg) const {
  const auto& nd = in.nodes;
  const ContactElement& ea = el.elems[slot.i];
  const ContactElement& eb = el.elems[slot.j];
  const Segment sa = el.segment(nd, slot.i), sb = el.segment(nd, slot.j);
  // Ends at interior joints are not hemispheres (contact/joints.hpp).
  const contact::FreeEnds ends{ea.index == 0, ea.index + 1 == ea.count, eb.index == 0,
                               eb.index + 1 == eb.count};
  double axis_distance = 0.0;
  // Curved elements: the search reaches past each chord by its arc's largest
  // offset; the overlap is corrected by the offsets at the contact below.
  auto& g = pg.g;
  if (curved_) {  // (this step's, update_arcs)
    pg.arc_a = arcs_[slot.i];
    pg.arc_b = arcs_[slot.j];
    pg.reach_a = reach_[slot.i];
    pg.reach_b = reach_[slot.j];
  }
  g = contact::element_contact(sa, ea.radius + pg.reach_a, sb, eb.radius + pg.reach_b, gopt_,
                               &axis_distance, ends);
  if (curved_ && g && g->type == ContactType::cylinder_parallel) {
    // A line contact lies along both elements: the chords' law (Eq. 18).
    pg.reach_a = pg.reach_b = 0.0;
    g = contact::element_contact(sa, ea.radius, sb, eb.radius, gopt_, &axis_distance, ends);
  }
  // (Curved: the margin is the chords'; the skip test in run() takes off
  // both elements' largest offsets of that step.)
  const auto& elem_travel = travel.element_travel();
  bound.margin = axis_distance - (ea.radius + eb.radius);
  bound.stamp = elem_travel[slot.i] + elem_travel[slot.j];
  if (!g) return;
  const auto& p = params(ea.material, eb.material);
  // Nearly parallel pairs: one energy for the line and the point laws
  // (contact/fiber_line.hpp); lambda = 0 is the point contact as before.
  const bool line_model =
      line_energy_ && p.normal.model == contact::NormalModel::geometry_dependent;
  contact::FiberLineParams lp;
  double lambda = 0.0;
  if (line_model) {
    lp = contact::FiberLineParams{ea.radius, eb.radius, p.e_star, p.normal, ea.rest_length,
                                  gopt_.parallel_angle, ends};
    lambda = contact::fiber_line_share(sa, sb, lp);
  }
  // The two elements as parts of their fibers, for the joint rule and the
  // kink blend; pairs are in canonical order (i < j), as it requires.
  ChainSegments chain_a, chain_b;
  chain_element(chain_a, el, nd, slot.i, pg.reach_a);
  chain_element(chain_b, el, nd, slot.j, pg.reach_b);
  if (lambda > 0.0) {
    const Eigen::Vector3d db = (sb.p1 - sb.p0).normalized();
    if (chain_b.c.prev) lp.b_cut0 = (chain_b.prev.p1 - chain_b.prev.p0).normalized() + db;
    if (chain_b.c.next) lp.b_cut1 = db + (chain_b.next.p1 - chain_b.next.p0).normalized();
    // The point part is this pair's only where the joint rule keeps it.
    bool keep_point = false;
    if (lambda < 1.0) {
      contact::GeometryOptions point_opt = gopt_;
      point_opt.parallel_angle = -1.0;
      if (const auto gp = contact::fiber_point_contact(sa, sb, lp))
        keep_point = contact::resolve_joints(*gp, chain_a.c, chain_b.c, point_opt).has_value();
    }
    pg.line = contact::fiber_line_contact(sa, sb, lp, keep_point);
    g = pg.line ? std::optional<contact::ContactGeometry>(pg.line->g) : std::nullopt;
  } else {
    g = contact::resolve_joints(*g, chain_a.c, chain_b.c, gopt_);
  }
  if (curved_ && g && !pg.line && (pg.reach_a > 0.0 || pg.reach_b > 0.0)) {
    // (Line contacts, contact/fiber_line.hpp, keep the chords.) The arcs' offsets at the contact: the overlap along the normal (b -> a)
    // loses n . (u_a - u_b); the closest points move at second order only.
    pg.u_a = pg.arc_a.offset(g->s);
    pg.u_b = pg.arc_b.offset(g->t);
    g->delta -= pg.reach_a + pg.reach_b + g->normal.dot(pg.u_a - pg.u_b);
    g->point += 0.5 * (pg.u_a + pg.u_b);
    if (!(g->delta > 0.0)) g.reset();
  }
}

void FiberPairContacts::open_pair(std::size_t k, PairSlot& slot, std::vector<Released>* released) {
  if (slot.active) {  // the contact opened: its loads leave the table
    side_loads_[2 * k] = contact::LeverLoad::zero();
    side_loads_[2 * k + 1] = contact::LeverLoad::zero();
    if (curved_) couples_[2 * k] = couples_[2 * k + 1] = Eigen::Vector3d::Zero();
  }
  slot.active = false;
  // History lives as long as the contact. Kept aside for this step only, in
  // case the contact reappears on a neighbouring element (joint crossing).
  if (slot.history.tangential_force.squaredNorm() > 0.0)
    released->push_back(Released{static_cast<std::uint32_t>(k), slot.history});
  slot.history = contact::ContactHistory{};
}

contact::ContactResult FiberPairContacts::pair_law(const StepInput& in, const ElementTable& el,
                                                   PairSlot& slot, PairGeometry& pg) const {
  const auto& nd = in.nodes;
  const ContactElement& ea = el.elems[slot.i];
  const ContactElement& eb = el.elems[slot.j];
  const auto& p = params(ea.material, eb.material);
  auto& g = pg.g;
  const auto& line = pg.line;
  Eigen::Vector3d v_rel =
      el.point_velocity(nd, slot.i, g->s, g->point) - el.point_velocity(nd, slot.j, g->t, g->point);
  if (curved_) {
    const ContactElement& a = ea;
    const ContactElement& b = eb;
    v_rel += pg.arc_a.offset_velocity(g->s, nd.w[a.n0], nd.w[a.n1]) -
             pg.arc_b.offset_velocity(g->t, nd.w[b.n0], nd.w[b.n1]);
  }
  const double mda = damping_mass(ea, g->type, g->contact_length);
  const double mdb = damping_mass(eb, g->type, g->contact_length);
  const double m_eff = mda * mdb / (mda + mdb);
  const double r = 0.5 * (ea.radius + eb.radius);
  double compliance = 0.0;  // curved: the elements' own bending at the contact
  if (curved_ && compliant_ && !line && g->type != ContactType::cylinder_parallel) {
    const auto perp2 = [&](const ElementArc& arc) {
      const double c = g->normal.dot(arc.tangent);
      return std::max(0.0, 1.0 - c * c);
    };
    compliance = local_compliance(ea, pg.arc_a.length, g->s) * perp2(pg.arc_a) +
                 local_compliance(eb, pg.arc_b.length, g->t) * perp2(pg.arc_b);
  }
  contact::ContactResult res;
  slot.series_energy = 0.0;
  if (compliance > 0.0) {
    // The law in series with the elements' compliance C: the overlap the law
    // sees, d, solves d + C f(d) = delta (Newton from delta; f convex and
    // increasing, so the iterates fall monotonically to the root).
    const auto law = [&](double d) {
      return contact::normal_force<double>(g->type, p.normal, r, p.e_star, d, g->theta,
                                           g->contact_length);
    };
    const double delta = g->delta;
    double d = delta;
    for (int it = 0; it < 30; ++it) {
      const auto nf = law(d);
      const double step = (d + compliance * nf.force - delta) / (1.0 + compliance * nf.stiffness);
      d -= step;
      if (!(d > 0.0)) d = 0.5 * (d + step);  // (stay positive: halve back)
      if (std::abs(step) <= 1e-12 * delta) break;
    }
    auto nf = law(d);
    slot.series_energy = 0.5 * (delta - d) * nf.force;  // 0.5 C f^2
    g->delta = d;
    nf.stiffness /= 1.0 + compliance * nf.stiffness;  // series stiffness (Eq. 27's K_n)
    res = contact::evaluate_contact(*g, nf, p, r, m_eff, v_rel, in.dt, slot.history);
  } else if (line) {
    res = contact::evaluate_contact(*g, line->nf, p, r, m_eff, v_rel, in.dt, slot.history);
  } else {
    res = contact::evaluate_contact(*g, p, r, m_eff, v_rel, in.dt, slot.history);
  }
  slot.active = true;
  slot.line_energy = line ? line->energy : -1.0;
  // (Curved: element_contact placed g->point in the middle of the overlap
  // of the two cylinders widened by the arcs' reaches; the offsets move it
  // onto the arcs but leave it (reach_a - reach_b) / 2 off the middle of
  // the arcs' own overlap along the normal. The record takes that back; the
  // law's loads keep g->point.)
  slot.point = g->point;
  if (curved_ && !line) slot.point += (0.5 * (pg.reach_a - pg.reach_b)) * g->normal;
  slot.normal = g->normal;
  slot.sticking = res.sticking;
  slot.type = g->type;
  slot.delta = g->delta;
  slot.theta = g->theta;
  slot.contact_length = g->contact_length;
  slot.fn = res.normal_force;
  slot.ft = res.tangential_force;
  return res;
}

void FiberPairContacts::write_pair_loads(std::size_t k, const Segment& sa, const Segment& sb,
                                         const PairGeometry& pg,
                                         const contact::ContactResult& res) {
  const auto& g = pg.g;
  const auto& line = pg.line;
  // One record per side (Eqs. 11-14 before the split; assembly splits them).
  if (line) {
    // The elastic part as -grad U at the nodes; damping and friction at g.
    const Eigen::Vector3d rest = res.force_on_a - (line->f[0] + line->f[1]);
    contact::LeverLoad la = contact::lever_load(sa, g->s, g->point, rest);
    contact::LeverLoad lb = contact::lever_load(sb, g->t, g->point, -rest);
    contact::add_node_forces(la, line->f[0], line->f[1]);
    contact::add_node_forces(lb, line->f[2], line->f[3]);
    side_loads_[2 * k] = la;
    side_loads_[2 * k + 1] = lb;
    if (curved_) couples_[2 * k] = couples_[2 * k + 1] = Eigen::Vector3d::Zero();
  } else {
    // (Curved: the point on the chords, g->point less the offsets, for the
    // lever rule; the arcs' part goes to the nodes as bending couples.)
    const Eigen::Vector3d chord_point = g->point - 0.5 * (pg.u_a + pg.u_b);
    side_loads_[2 * k] = contact::lever_load(sa, g->s, chord_point, res.force_on_a);
    side_loads_[2 * k + 1] = contact::lever_load(sb, g->t, chord_point, -res.force_on_a);
    if (curved_) {
      couples_[2 * k] = pg.arc_a.couple(g->s, res.force_on_a);
      couples_[2 * k + 1] = pg.arc_b.couple(g->t, -res.force_on_a);
    }
  }
}

void FiberPairContacts::run(const StepInput& in, const ElementTable& el, PairTable& table,
                            const TravelBounds& travel, ContactStats& stats) {
  constexpr std::int64_t kPrefetch = 6;
  const auto& nd = in.nodes;
  const int threads = in.threads;
  auto& pairs = table.slots();
  const auto& bounds = table.bounds();
  if (curved_ && !pairs.empty()) update_arcs(in, el);
  const auto& elem_travel = travel.element_travel();
  const auto n = static_cast<std::int64_t>(pairs.size());
  std::uint8_t any_fresh = 0;
  std::int64_t skipped = 0;
  const bool skip = skip_pairs_;
  // Counts and the deepest overlap, reduced over threads (integers and a
  // maximum: independent of the thread count).
  int by_type[contact::contact_type_count] = {};
  int n_static = 0;
  double max_ratio = 0.0;
  const bool parallel = n > 2048 && threads > 1;
  if (layout_ != table.layout()) {
    lay_out(el, table, threads);
    layout_ = table.layout();
  }
  const auto team = static_cast<std::size_t>(std::max(1, threads));
  fresh_thread_.resize(team);
  released_thread_.resize(team);
  for (auto& v : fresh_thread_) v.clear();
  for (auto& v : released_thread_) v.clear();
#pragma omp parallel num_threads(threads) if (parallel) \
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
        const ContactElement& ahead = el.elems[bounds[static_cast<std::size_t>(k + kPrefetch)].j];
        __builtin_prefetch(nd.x[ahead.n0].data());
        __builtin_prefetch(nd.v[ahead.n0].data());
        __builtin_prefetch(nd.w[ahead.n0].data());
      }
      // Exact skip: apart by more than the travel of both elements since
      // measured (the axis distance shrinks by at most that). Such a slot is
      // inactive and holds no history (it had no contact since). (1e-12 m
      // covers the round-off of the distances themselves.) Curved: the
      // margin is the chords'; each arc lies within its largest offset of
      // its chord, and element_contact finds nothing while the chords are
      // apart by more than the radii plus both offsets: the margin less this
      // step's offsets (exact for any bend, and as tight as the arcs now).
      const PairBound& bd = bounds[static_cast<std::size_t>(k)];
      double reach = 0.0;
      if (curved_) reach = reach_[bd.i] + reach_[bd.j];
      if (skip && bd.margin - reach > (elem_travel[bd.i] + elem_travel[bd.j]) - bd.stamp + 1e-12) {
        ++skipped;
        continue;
      }
      PairSlot& slot = pairs[static_cast<std::size_t>(k)];
      // A contact is new when it starts the step without history (decided
      // from the history, which checkpoints hold, not from the active flag).
      const bool had_history = slot.history.tangential_force.squaredNorm() > 0.0;
      const bool active =
          evaluate_pair(in, el, table, travel, static_cast<std::size_t>(k), &released);
      slot.fresh = active && !had_history;
      if (slot.fresh) {
        any_fresh = 1;
        fresh_list.push_back(static_cast<std::uint32_t>(k));
      }
      if (active) {
        ++by_type[static_cast<std::size_t>(slot.type)];
        if (slot.sticking) ++n_static;
        max_ratio = std::max(
            max_ratio, slot.delta / (0.5 * (el.elems[slot.i].radius + el.elems[slot.j].radius)));
      }
    }
  }  // omp parallel
  for (std::size_t t = 0; t < stats.by_type.size(); ++t) {
    stats.by_type[t] = by_type[t];
    stats.fiber_fiber += by_type[t];
  }
  stats.fiber_fiber_static = n_static;
  stats.max_overlap_ratio = max_ratio;
  skipped_ += skipped;
  evaluated_ += n - skipped;
  if (any_fresh && carry_history_) {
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
    carry_over_joints(in, el, table, travel, stats);
  }
}

contact::ContactHistory* FiberPairContacts::released_of(std::uint32_t pair) {
  const auto it = std::lower_bound(released_.begin(), released_.end(), pair,
                                   [](const Released& r, std::uint32_t k) { return r.pair < k; });
  if (it != released_.end() && it->pair == pair) return &it->history;
  for (auto& r : released_late_)
    if (r.pair == pair) return &r.history;
  return nullptr;
}

void FiberPairContacts::carry_over_joints(const StepInput& in, const ElementTable& el,
                                          PairTable& table, const TravelBounds& travel,
                                          ContactStats& stats) {
  // Serial, in pair order (deterministic): a fresh contact (a, b) takes the
  // history that (a, b +- 1) or (a +- 1, b) released this very step, b +- 1
  // being the neighbour across a joint of the same fiber: the contact point
  // slid over the joint onto this element. The pair is evaluated again with
  // the carried tangential force (rotated into the new tangent plane by the
  // kernel, magnitude kept, capped at mu F_n).
  for (const std::uint32_t fk : fresh_) {
    const std::size_t k = fk;
    PairSlot& slot = table.slots()[k];
    if (!slot.fresh) continue;
    std::int64_t from = -1;
    const auto consider = [&](std::uint32_t keep_el, std::uint32_t moved_el, int step) {
      const ContactElement& e = el.elems[moved_el];
      const int idx = e.index + step;
      if (from >= 0 || idx < 0 || idx >= e.count) return;
      const auto other = static_cast<std::uint32_t>(static_cast<int>(moved_el) + step);
      if (other == keep_el) return;
      const std::int64_t q = table.find(keep_el, other);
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
    --stats.by_type[static_cast<std::size_t>(slot.type)];
    if (slot.sticking) --stats.fiber_fiber_static;
    if (evaluate_pair(in, el, table, travel, k, &released_late_)) {
      ++stats.by_type[static_cast<std::size_t>(slot.type)];
      if (slot.sticking) ++stats.fiber_fiber_static;
    } else {
      --stats.fiber_fiber;
    }
  }
}

double FiberPairContacts::elastic_energy(const ElementTable& el, const PairTable& table) const {
  double e = 0.0;
  for (const PairSlot& s : table.slots()) {
    if (!s.active) continue;
    const ContactElement& ea = el.elems[s.i];
    const ContactElement& eb = el.elems[s.j];
    const auto& p = params(ea.material, eb.material);
    const double r = 0.5 * (ea.radius + eb.radius);
    if (s.line_energy >= 0.0)
      e += s.line_energy;
    else
      e += contact::normal_energy<double>(s.type, p.normal, r, p.e_star, s.delta, s.theta,
                                        s.contact_length);
    if (curved_) e += s.series_energy;
    if (p.tangential == contact::TangentialModel::mindlin) e += spring_energy(s.history);
  }
  return e;
}

double FiberPairContacts::reference_stiffness(const ContactElement& e, double len) const {
  const double r = e.radius;
  const double d = 0.05 * r;
  const auto& p = params(e.material, e.material);
  double k = 0.0;
  for (auto t : {ContactType::hemisphere_hemisphere, ContactType::hemisphere_cylinder,
                 ContactType::cylinder_parallel, ContactType::cylinder_skewed})
    k = std::max(k, contact::normal_force<double>(t, p.normal, r, p.e_star, d, 0.0, len).stiffness);
  return k;
}

std::string FiberPairContacts::check_health(const ElementTable& el, const PairTable& table,
                                            const ContactStats& stats, std::int64_t step,
                                            double t) const {
  const double limit = max_overlap_ratio_;
  if (!(stats.max_overlap_ratio > limit)) return {};
  const auto& pairs = table.slots();
  // The deepest pair (first in pair order on ties).
  std::size_t worst = 0;
  double deepest = -1.0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto& p = pairs[k];
    if (!p.active) continue;
    const double ratio = p.delta / (0.5 * (el.elems[p.i].radius + el.elems[p.j].radius));
    if (ratio > deepest) {
      deepest = ratio;
      worst = k;
    }
  }
  const auto& s = pairs[worst];
  std::ostringstream os;
  os << "fiber-fiber overlap " << stats.max_overlap_ratio
     << " r exceeds contact.max_overlap_ratio = " << limit << " at step " << step << " (t = " << t
     << " s): elements " << s.i << " (fiber " << el.elems[s.i].fiber << ") and " << s.j
     << " (fiber " << el.elems[s.j].fiber << "), type " << contact::to_string(s.type)
     << "; likely cause: time step too large for the contact stiffness or a too fast wall";
  return os.str();
}

}  // namespace fiberdem
