#include "engine/contact_engine.hpp"

#include <cmath>
#include <limits>

#include "engine/assembly.hpp"
#include "engine/phase_clock.hpp"

namespace fiberdem {

ContactEngine::ContactEngine(const Scene& scene, const std::vector<FiberRange>& fibers)
    : fiber_fiber_(scene.contact.fiber_fiber),
      mats_(scene.materials),
      el_(scene, fibers),
      pairs_(el_, scene.contact.skin),
      pair_contacts_(scene),
      walls_(scene),
      wall_contacts_(el_, walls_, scene.contact.max_overlap_ratio) {}

void ContactEngine::compute(NodeArrays& nd, double dt, int threads, PhaseTimes& times,
                            const std::vector<BondState>& bonds) {
  const StepInput in{nd, dt, threads, &bonds};
  stats_ = ContactStats{};
  const bool pairs = fiber_fiber_ && !el_.empty();
  auto t0 = PhaseClock::now();
  // The skip bounds of fiber pairs and of wall tests. The element sums are
  // read only by the pair loop (when the list has pairs) and by the wall
  // tests (unless every element is out of every wall's reach): a scene with
  // nothing in reach pays for the node pass alone (travel_bounds.hpp). The
  // element pass runs with the node pass when the last step needed it, and
  // on its own when this step turns out to need it after all.
  const bool walls = !walls_.empty() && !el_.empty();
  const bool tracked = (fiber_fiber_ || walls) && !el_.empty();
  bool walls_far = false;
  if (tracked) {
    travel_.update(in, el_,
                   !skipping_ || (pairs && !pairs_.slots().empty()) || (walls && !walls_far_));
    if (pairs)
      pairs_.update(in, el_,
                    skipping_ ? travel_.scene_travel() : std::numeric_limits<double>::quiet_NaN());
    wall_travel_ = walls ? walls_.update_travel() : 0.0;
    walls_far = walls && wall_contacts_.out_of_reach(travel_.scene_travel(), wall_travel_);
    if ((pairs && !pairs_.slots().empty()) || (walls && !walls_far)) travel_.flush(el_, threads);
  }
  walls_far_ = walls_far;
  times.neighbor += seconds_since(t0);
  t0 = PhaseClock::now();
  if (pairs) {
    pair_contacts_.run(in, el_, pairs_, travel_, stats_);  // also the counts of stats_
    assemble_pairs(nd, el_, pair_contacts_, threads);
  }
  times.fiber_contacts += seconds_since(t0);
  t0 = PhaseClock::now();
  if (!walls_.empty()) {
    if (walls_far)
      wall_contacts_.skip_all(el_.size());
    else
      wall_contacts_.run(in, el_, walls_, travel_, wall_travel_);
    assemble_walls(nd, el_, wall_contacts_, walls_, stats_);
  }
  times.wall_contacts += seconds_since(t0);
}

double ContactEngine::elastic_energy() const {
  // On demand (output intervals only), from the state the last step left:
  // each normal law's integral over its overlap at the theta and L_c it was
  // evaluated with (contact/normal_energy.hpp), plus the Mindlin springs.
  // One sum, pairs first, then walls.
  const double e = pair_contacts_.elastic_energy(el_, pairs_);
  return wall_contacts_.add_elastic_energy(e, el_, walls_);
}

double ContactEngine::critical_time_step() const {
  // Contact stiffness K = dF/d delta of the stiffest law at the reference
  // overlap delta = 0.05 r, against the element's effective mass:
  // dt_c = 2 / sqrt(K / m*) (docs/model.md). Elements of a scene share their
  // parameters in practice: the first is representative.
  double dt_c = std::numeric_limits<double>::infinity();
  if (el_.empty()) return dt_c;
  const ContactElement& e = el_.elems.front();
  const double len =
      (el_.fiber_length[static_cast<std::size_t>(e.fiber)] - 2.0 * e.radius) / e.count;
  if (fiber_fiber_)
    dt_c = std::min(dt_c,
                    2.0 / std::sqrt(pair_contacts_.reference_stiffness(e, len) / (0.5 * e.mass)));
  if (!walls_.empty()) {
    const Material& m = mats_[static_cast<std::size_t>(e.material)];
    dt_c = std::min(dt_c, 2.0 / std::sqrt(walls_.reference_stiffness(e, m, len) / e.mass));
  }
  return dt_c;
}

std::string ContactEngine::check_health(std::int64_t step, double t) const {
  std::string d = pair_contacts_.check_health(el_, pairs_, stats_, step, t);
  if (d.empty()) d = wall_contacts_.check_health(el_, walls_, step);
  return d;
}

ContactState ContactEngine::export_state() const {
  ContactState s;
  for (const auto& p : pairs_.slots())
    if (p.active) s.pairs.push_back(p);
  for (const auto& w : walls_.walls())
    s.walls.push_back({w.spec.point, w.motion.segment(), w.motion.segment_time(), w.normal_force,
                       w.motion.start_position()});
  s.wall_histories = wall_contacts_.histories();
  return s;
}

void ContactEngine::restore_state(ContactState s, bool resume) {
  pairs_.restore(std::move(s.pairs));  // merged by identity at the forced rebuild
  if (!resume) return;
  auto& walls = walls_.walls();
  for (std::size_t i = 0; i < s.walls.size() && i < walls.size(); ++i) {
    const auto& r = s.walls[i];
    walls[i].spec.point = r.point;
    walls[i].motion.restore(r.segment, r.segment_time);
    walls[i].normal_force = r.normal_force;
    if (std::isfinite(r.start_position)) walls[i].motion.resolve_start(r.start_position);
  }
  wall_contacts_.restore_histories(std::move(s.wall_histories));
}

}  // namespace fiberdem
