#include "fiberdem/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "engine/assembly.hpp"
#include "engine/contact_engine.hpp"
#include "engine/health_guard.hpp"
#include "engine/phase_clock.hpp"
#include "fiberdem/model/stability.hpp"
#include "model/bond_lanes.hpp"

namespace fiberdem {
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

Simulation::Simulation(const Scene& scene) : scene_(scene), dt_(scene.dt) {
  // The one entry of every scene, from a file or built in code (issue 18).
  if (const auto issue = scene.validate()) throw InputError((scene.source.empty() ? "scene" : scene.source) + ": " + issue->text());
  std::size_t total_nodes = 0;
  for (const auto& f : scene.fibers) total_nodes += static_cast<std::size_t>(f.nodes);
  auto& nd = nodes_;
  nd.x.reserve(total_nodes);
  for (std::size_t fi = 0; fi < scene.fibers.size(); ++fi) {
    const auto& f = scene.fibers[fi];
    const auto& mat = scene.materials[static_cast<std::size_t>(f.material)];
    const LumpedFiber lf = lump_fiber(f, mat, scene.node_inertia);
    FiberRange range;
    range.first_node = static_cast<std::uint32_t>(nd.x.size());
    range.nodes = static_cast<std::uint32_t>(f.nodes);
    range.first_bond = static_cast<std::uint32_t>(bond_node0_.size());
    range.material = f.material;
    range.radius = f.radius;
    range.rest_length = lf.rest_length;
    const Vec3 dir = f.direction.normalized();
    for (int i = 0; i < f.nodes; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      const Vec3 x = f.positions.empty()
                         ? Vec3(f.start + dir * (f.radius + lf.rest_length * i))
                         : f.positions[iu];
      nd.x.push_back(x);
      nd.mass.push_back(lf.mass[iu]);
      nd.inertia.push_back(lf.inertia[iu]);
      nd.fiber.push_back(static_cast<std::uint32_t>(fi));
    }
    // One parameter set per fiber (identical bonds within a fiber; end bonds
    // use the same effective mass convention with the interior mass).
    const double m_int = lf.mass[std::min<std::size_t>(1, lf.mass.size() - 1)];
    const double j_int = lf.inertia[std::min<std::size_t>(1, lf.inertia.size() - 1)];
    const auto pidx = static_cast<std::uint32_t>(bond_params_.size());
    BondParams bp = make_bond_params(mat.bond_youngs, mat.poisson, f.radius, lf.rest_length,
                                     mat.bond_damping, 0.5 * m_int, 0.5 * j_int,
                                     mat.shear_coefficient);
    if (scene.contact.curved_elements) {
      // Curved elements (docs/model.md): the bond's shear spring (Eq. 4) in
      // series with the residual bending flexibility l^3 / (12 E I)
      // (MacNeal's correction of the one-point Timoshenko element), which
      // makes the chain of bonds the exact Timoshenko beam for loads at the
      // nodes; the arc and the local compliance add the loads between them.
      // Eq. 8's damping follows the new K_t (same damping ratio).
      const double l = lf.rest_length;
      const double ei = bp.kbend * l;
      const double kt = 1.0 / (1.0 / bp.kt + l * l * l / (12.0 * ei));
      bp.ct *= std::sqrt(kt / bp.kt);
      bp.kt = kt;
    }
    if (mat.damping_length > 0.0) {
      // The paper's bond (Eqs. 7-10) at element length damping_length: an
      // interior node of that fiber (lump_fiber's rule) as m*, J* = half.
      const double l = mat.damping_length;
      const double m_ref = lf.total_mass * l / f.length;
      const double j_ref = scene.node_inertia == NodeInertia::rod
                               ? m_ref * (l * l / 12.0 + f.radius * f.radius / 4.0)
                               : 0.4 * m_ref * f.radius * f.radius;
      bp = with_retardation_of(bp, make_bond_params(mat.bond_youngs, mat.poisson, f.radius, l,
                                                    mat.bond_damping, 0.5 * m_ref, 0.5 * j_ref,
                                                    mat.shear_coefficient));
    }
    bond_params_.push_back(bp);
    for (int i = 0; i + 1 < f.nodes; ++i) {
      const std::uint32_t n0 = range.first_node + static_cast<std::uint32_t>(i);
      bond_node0_.push_back(n0);
      bond_param_index_.push_back(pidx);
      BondState s{};
      s.shear_force.setZero();
      s.twist_moment = 0.0;
      s.bend_moment.setZero();
      s.axis = (nd.x[n0 + 1] - nd.x[n0]).normalized();
      bonds_.push_back(s);
    }
    fibers_.push_back(range);
  }
  const std::size_t n = nd.x.size();
  nd.v.assign(n, Vec3::Zero());
  nd.w.assign(n, Vec3::Zero());
  nd.f.assign(n, Vec3::Zero());
  nd.m.assign(n, Vec3::Zero());
  fixed_trans_.assign(n, 0);
  fixed_rot_.assign(n, 0);
  for (const auto& fx : scene.fixed) {
    const auto i = node_index(fx.fiber, fx.node);
    if (fx.translation) fixed_trans_[i] = 1;
    if (fx.rotation) fixed_rot_[i] = 1;
  }
  nd.inv_mass.resize(n);
  nd.inv_inertia.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    nd.inv_mass[i] = fixed_trans_[i] ? 0.0 : 1.0 / nd.mass[i];
    nd.inv_inertia[i] = fixed_rot_[i] ? 0.0 : 1.0 / nd.inertia[i];
  }
  bond_loads_.resize(bonds_.size());
  // A scene pays nothing for contacts it lacks.
  if (scene_.has_contacts()) contacts_ = std::make_unique<ContactEngine>(scene_, fibers_);
  compute_forces();  // forces at t = 0 (at rest) for the first half kick
  apply_initial_velocities();
  guard_ = std::make_unique<HealthGuard>();
  guard_->start(*this);
}

void Simulation::apply_initial_velocities() {
  // Rigid-body motion of each fiber about its lumped centre of mass, plus the
  // per-node additions (FiberSpec). Fixed DOFs stay at rest (the parser
  // rejects initial motion there). The forces of t = 0 were computed at
  // rest: no bond or contact increment is made for a displacement that has
  // not happened, and the first half kick carries no damping force.
  auto& nd = nodes_;
  for (std::size_t fi = 0; fi < fibers_.size(); ++fi) {
    const FiberSpec& f = scene_.fibers[fi];
    if (!f.has_initial_motion()) continue;
    const FiberRange& r = fibers_[fi];
    Vec3 mx = Vec3::Zero();
    double m = 0.0;
    for (std::uint32_t k = 0; k < r.nodes; ++k) {
      mx += nd.mass[r.first_node + k] * nd.x[r.first_node + k];
      m += nd.mass[r.first_node + k];
    }
    const Vec3 cm = mx / m;
    for (std::uint32_t k = 0; k < r.nodes; ++k) {
      const std::uint32_t i = r.first_node + k;
      Vec3 v = f.velocity + f.angular_velocity.cross(nd.x[i] - cm);
      Vec3 w = f.angular_velocity;
      if (!f.node_velocities.empty()) v += f.node_velocities[k];
      if (!f.node_angular_velocities.empty()) w += f.node_angular_velocities[k];
      nd.v[i] = fixed_trans_[i] ? Vec3::Zero() : v;
      nd.w[i] = fixed_rot_[i] ? Vec3::Zero() : w;
    }
  }
}

void Simulation::reset_health_baseline() { guard_->start(*this); }

std::string Simulation::health_diagnostic() const {
  std::string d = blow_up_diagnostic();
  if (d.empty()) d = guard_->check(*this);
  return d;
}

std::uint32_t Simulation::node_index(int fiber, int node) const {
  const auto& r = fibers_[static_cast<std::size_t>(fiber)];
  const int k = node < 0 ? static_cast<int>(r.nodes) + node : node;
  return r.first_node + static_cast<std::uint32_t>(k);
}

void Simulation::apply_bonds() {
  const auto nb = static_cast<std::int64_t>(bonds_.size());
  auto& nd = nodes_;
  // Per-bond loads (Eqs. 3-10) in fixed blocks of 4 consecutive bonds, one
  // bond per SIMD lane (model/bond_lanes.hpp), the last nb % 4 bonds one at a
  // time through the same code with N = 1: every lane runs the same IEEE
  // operations, so the bits are those of update_bond() whatever the block,
  // lane or thread count. Gathered per node in a fixed order below.
  const std::int64_t nblocks = nb / 4;
  const auto lane_refs = [&](auto& ref, std::int64_t b0, std::size_t lanes) {
    for (std::size_t l = 0; l < lanes; ++l) {
      const auto bu = static_cast<std::size_t>(b0) + l;
      const std::uint32_t i = bond_node0_[bu];
      ref.p[l] = &bond_params_[bond_param_index_[bu]];
      ref.xi[l] = &nd.x[i];
      ref.xj[l] = &nd.x[i + 1];
      ref.vi[l] = &nd.v[i];
      ref.vj[l] = &nd.v[i + 1];
      ref.wi[l] = &nd.w[i];
      ref.wj[l] = &nd.w[i + 1];
      ref.s[l] = &bonds_[bu];
      ref.out[l] = &bond_loads_[bu];
    }
  };
  // One parallel region for the loads and their gather (one fork per step).
  const auto nf = static_cast<std::int64_t>(fibers_.size());
#pragma omp parallel num_threads(threads_) if (nb > 4096)
  {
#pragma omp for schedule(static) nowait
  for (std::int64_t blk = 0; blk < nblocks; ++blk) {
    bond_lanes::BondLaneRefs<4> ref;
    lane_refs(ref, 4 * blk, 4);
    bond_lanes::update_bonds_lanes<4>(ref, dt_);
  }
#pragma omp single
  for (std::int64_t b = 4 * nblocks; b < nb; ++b) {
    bond_lanes::BondLaneRefs<1> ref;
    lane_refs(ref, b, 1);
    bond_lanes::update_bonds_lanes<1>(ref, dt_);
  }  // (barrier: every load is made before the gather)
  // Gather per fiber (fibers own disjoint nodes): the same order of
  // additions for any thread count.
#pragma omp for schedule(static)
  for (std::int64_t fi = 0; fi < nf; ++fi) {
    assemble_bonds_of_fiber(nd, fibers_[static_cast<std::size_t>(fi)], bond_loads_);
  }
  }  // omp parallel
}

void Simulation::apply_external() {
  auto& nd = nodes_;
  const bool gravity = scene_.gravity.squaredNorm() > 0.0;
  const double c = scene_.global_damping;
  if (gravity || c > 0.0) {
    const auto n = static_cast<std::int64_t>(nd.size());
#pragma omp parallel for schedule(static) num_threads(threads_) if (n > 4096 && threads_ > 1)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      if (gravity) nd.f[i] += nd.mass[i] * scene_.gravity;
      if (c > 0.0) {  // numerical damping for quasi-static solves (documented)
        nd.f[i] -= c * nd.mass[i] * nd.v[i];
        nd.m[i] -= c * nd.inertia[i] * nd.w[i];
      }
    }
  }
  for (const auto& ld : scene_.loads) {
    const double ramp = ld.ramp_time > 0.0 ? std::min(1.0, time_ / ld.ramp_time) : 1.0;
    const auto i = node_index(ld.fiber, ld.node);
    nd.f[i] += ramp * ld.force;
    nd.m[i] += ramp * ld.moment;
  }
}

void Simulation::compute_forces(bool zeroed) {
  auto& nd = nodes_;
  if (!zeroed) {
    std::fill(nd.f.begin(), nd.f.end(), Vec3::Zero());
    std::fill(nd.m.begin(), nd.m.end(), Vec3::Zero());
  }
  if (contacts_) contacts_->compute(nodes_, dt_, threads_, times_, bonds_);  // books neighbor / contact times itself
  auto t0 = PhaseClock::now();
  apply_bonds();
  times_.bonds += seconds_since(t0);
  t0 = PhaseClock::now();
  apply_external();
  times_.integration += seconds_since(t0);
}

void Simulation::step() {
  auto& nd = nodes_;
  const double h = 0.5 * dt_;
  const auto n = static_cast<std::int64_t>(nd.size());
  auto t0 = PhaseClock::now();
  // Kick (half step) and drift. Fixed DOFs have inv_mass = 0 and stay at rest.
#pragma omp parallel for schedule(static) num_threads(threads_) if (n > 2048)
  for (std::int64_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    nd.v[i] += (h * nd.inv_mass[i]) * nd.f[i];
    nd.w[i] += (h * nd.inv_inertia[i]) * nd.m[i];
    nd.x[i] += dt_ * nd.v[i];
    nd.f[i].setZero();  // used: cleared for compute_forces (no separate pass)
    nd.m[i].setZero();
  }
  if (contacts_) contacts_->advance_walls(dt_);
  time_ += dt_;
  ++steps_;
  times_.integration += seconds_since(t0);
  compute_forces(/*zeroed=*/true);
  t0 = PhaseClock::now();
  double fmax2 = 0.0;
#pragma omp parallel for schedule(static) num_threads(threads_) if (n > 2048) reduction(max : fmax2)
  for (std::int64_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    nd.v[i] += (h * nd.inv_mass[i]) * nd.f[i];
    nd.w[i] += (h * nd.inv_inertia[i]) * nd.m[i];
    if (nd.inv_mass[i] > 0.0) fmax2 = std::max(fmax2, nd.f[i].squaredNorm());
  }
  max_force_ = std::sqrt(fmax2);
  guard_->after_step(*this);
  times_.integration += seconds_since(t0);
}

Energies Simulation::energies() const {
  Energies e;
  const auto& nd = nodes_;
  for (std::size_t i = 0; i < nd.size(); ++i) {
    e.kinetic_translational += 0.5 * nd.mass[i] * nd.v[i].squaredNorm();
    e.kinetic_rotational += 0.5 * nd.inertia[i] * nd.w[i].squaredNorm();
  }
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    const auto i = bond_node0_[b];
    e.bond_elastic += bond_energy(params_of_bond(b), nd.x[i], nd.x[i + 1], bonds_[b]);
  }
  if (contacts_) e.contact_elastic = contacts_->elastic_energy();
  return e;
}

double Simulation::max_unbalanced_force() const { return max_force_; }

double Simulation::critical_time_step() const {
  double dt_c = std::numeric_limits<double>::infinity();
  for (std::size_t fi = 0; fi < fibers_.size(); ++fi) {
    const auto& fr = fibers_[fi];
    // Fibers with identical parameters and node count share an estimate.
    bool seen = false;
    for (std::size_t g = 0; g < fi && !seen; ++g) {
      const auto& o = fibers_[g];
      seen = o.nodes == fr.nodes && o.material == fr.material && o.radius == fr.radius &&
             o.rest_length == fr.rest_length;
    }
    bool any_fixed = false;
    for (std::uint32_t k = 0; k < fr.nodes; ++k)
      any_fixed = any_fixed || fixed_trans_[fr.first_node + k] || fixed_rot_[fr.first_node + k];
    if (seen && !any_fixed) continue;
    std::vector<double> m(fr.nodes), j(fr.nodes);
    std::vector<bool> ft(fr.nodes), fr_(fr.nodes);
    for (std::uint32_t k = 0; k < fr.nodes; ++k) {
      m[k] = nodes_.mass[fr.first_node + k];
      j[k] = nodes_.inertia[fr.first_node + k];
      ft[k] = fixed_trans_[fr.first_node + k] != 0;
      fr_[k] = fixed_rot_[fr.first_node + k] != 0;
    }
    if (fr.nodes < 2) continue;
    const BondParams& bp = bond_params_[bond_param_index_[fr.first_bond]];
    const double w = fiber_max_frequency(bp, m, j, ft, fr_);
    if (!(w > 0.0)) continue;
    // Kelvin-Voigt bonds (Material::damping_length > 0) damp the highest mode
    // at zeta = tau w / 2, which grows as l_b shrinks; the explicit step is
    // then stable below 2 / w (sqrt(1 + zeta^2) - zeta). The paper's bonds
    // keep the undamped estimate (their zeta is beta_b, the same at any l_b).
    const auto& mat = scene_.materials[static_cast<std::size_t>(fr.material)];
    const double zeta = mat.damping_length > 0.0 ? 0.5 * max_retardation_time(bp) * w : 0.0;
    dt_c = std::min(dt_c, 2.0 / w * (std::sqrt(1.0 + zeta * zeta) - zeta));
  }
  if (contacts_) dt_c = std::min(dt_c, contacts_->critical_time_step());
  return dt_c;
}

bool Simulation::stop_criterion_met(Termination& which) const {
  const auto& st = scene_.stop;
  if (time_ < st.min_time) return false;
  if (st.kinetic_energy_below > 0.0 && energies().kinetic() < st.kinetic_energy_below) {
    which = Termination::kinetic_energy;
    return true;
  }
  if (st.max_force_below > 0.0 && max_force_ < st.max_force_below) {
    which = Termination::max_force;
    return true;
  }
  return false;
}

std::string Simulation::blow_up_diagnostic() const {
  const auto& nd = nodes_;
  for (std::size_t i = 0; i < nd.size(); ++i) {
    if (!nd.x[i].allFinite() || !nd.v[i].allFinite() || !nd.w[i].allFinite()) {
      std::ostringstream os;
      os << "non-finite state at step " << steps_ << " (t = " << time_ << " s), fiber "
         << nd.fiber[i] << " node " << (i - fibers_[nd.fiber[i]].first_node)
         << "; likely cause: time step " << dt_ << " s too large for the stiffness (critical "
         << "estimate " << critical_time_step() << " s)";
      return os.str();
    }
  }
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    const auto i = bond_node0_[b];
    const double len = (nd.x[i + 1] - nd.x[i]).norm();
    const double l0 = params_of_bond(b).rest_length;
    if (len > 2.0 * l0 || len < 0.2 * l0) {
      std::ostringstream os;
      os << "bond " << b << " (fiber " << nd.fiber[i] << ") stretched to " << len / l0
         << " x its rest length at step " << steps_ << " (t = " << time_
         << " s); likely cause: time step " << dt_ << " s too large (critical estimate "
         << critical_time_step() << " s) or an excessive load";
      return os.str();
    }
  }
  if (contacts_) return contacts_->check_health(steps_, time_);
  return {};
}

RunSummary Simulation::run(const StepHook& hook, const std::atomic<bool>* stop_flag) {
  RunSummary s;
  bool ended = false;
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t start_steps = steps_;
  const auto total = static_cast<std::int64_t>(std::llround(scene_.duration / dt_));
  const int check = std::max(1, scene_.stop.check_interval);
  guard_->start(*this);  // energy and speed scales of this run from its first state
  while (steps_ < total) {
    step();
    const bool check_now = (steps_ % check) == 0 || steps_ == total;
    if (check_now) {
      // State checks, then the energy and speed guards (docs/stability.md).
      const std::string diag = health_diagnostic();
      if (!diag.empty()) {
        s.status = RunStatus::failure;
        s.termination = Termination::blow_up;
        s.message = diag;
        ended = true;
        break;
      }
      Termination which = Termination::duration;
      if (contacts_ && contacts_->motion_finished()) {
        s.termination = Termination::motion_done;
        s.message = "every wall motion program has completed";
        ended = true;
        break;
      }
      if (stop_criterion_met(which)) {
        s.termination = which;
        s.message = "stop criterion " + to_string(which) + " met";
        ended = true;
        break;
      }
    }
    if (hook && !hook(*this)) {
      s.status = RunStatus::interrupted;
      s.termination = Termination::hook;
      s.message = "stopped by observer";
      ended = true;
      break;
    }
    if (stop_flag && stop_flag->load(std::memory_order_relaxed)) {
      s.status = RunStatus::interrupted;
      s.termination = Termination::signal;
      s.message = "interrupted by signal";
      ended = true;
      break;
    }
  }
  if (!ended) {
    s.termination = Termination::duration;
    s.message = "reached the scene duration";
  }
  s.steps = steps_;
  s.simulated_time = time_;
  s.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto done = steps_ - start_steps;
  if (done > 0 && !nodes_.x.empty())
    s.ns_per_node_step = s.wall_time * 1e9 / (static_cast<double>(done) * static_cast<double>(nodes_.size()));
  return s;
}

}  // namespace fiberdem
