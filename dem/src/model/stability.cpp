#include "fiberdem/model/stability.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <numbers>

#include "fiberdem/contact/normal_laws.hpp"
#include "fiberdem/model/lumping.hpp"

namespace fiberdem {

double fiber_max_frequency(const BondParams& p, const std::vector<double>& mass,
                           const std::vector<double>& inertia,
                           const std::vector<bool>& fixed_translation,
                           const std::vector<bool>& fixed_rotation) {
  const auto n = static_cast<Eigen::Index>(mass.size());
  const Eigen::Index ndof = 6 * n;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(ndof, ndof);
  // Straight fiber along x. Bond DOFs q = [u_i, th_i, u_j, th_j] (12).
  // Energy terms 1/2 K (B q)^2 with B rows:
  //   axial: (u_j - u_i).x ; shear (y, z): midpoint relative displacement
  //   u_j + th_j x (-l/2 e) - u_i - th_i x (l/2 e) ; twist: (th_j - th_i).x ;
  //   bend (y, z): (th_j - th_i).{y,z}.
  const double h = 0.5 * p.rest_length;
  for (Eigen::Index b = 0; b + 1 < n; ++b) {
    Eigen::Matrix<double, 6, 12> bm = Eigen::Matrix<double, 6, 12>::Zero();
    Eigen::Matrix<double, 6, 1> kk;
    // axial
    bm(0, 0) = -1; bm(0, 6) = 1; kk(0) = p.kn;
    // th x e with e = x: (0, th_z, -th_y); th x (-h e) = -h (0, th_z, -th_y)
    // shear y: u_jy - u_iy - h th_jz - h th_iz
    bm(1, 1) = -1; bm(1, 7) = 1; bm(1, 5) = -h; bm(1, 11) = -h; kk(1) = p.kt;
    // shear z: u_jz - u_iz + h th_jy + h th_iy
    bm(2, 2) = -1; bm(2, 8) = 1; bm(2, 4) = h; bm(2, 10) = h; kk(2) = p.kt;
    bm(3, 3) = -1; bm(3, 9) = 1; kk(3) = p.ktwist;
    bm(4, 4) = -1; bm(4, 10) = 1; kk(4) = p.kbend;
    bm(5, 5) = -1; bm(5, 11) = 1; kk(5) = p.kbend;
    const Eigen::Matrix<double, 12, 12> kb = bm.transpose() * kk.asDiagonal() * bm;
    k.block(6 * b, 6 * b, 12, 12) += kb;
  }
  // Mass-normalize and drop fixed DOFs.
  std::vector<Eigen::Index> keep;
  std::vector<double> scale;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    for (int d = 0; d < 6; ++d) {
      const bool rot = d >= 3;
      if (rot ? fixed_rotation[iu] : fixed_translation[iu]) continue;
      keep.push_back(6 * i + d);
      scale.push_back(1.0 / std::sqrt(rot ? inertia[iu] : mass[iu]));
    }
  }
  const auto m = static_cast<Eigen::Index>(keep.size());
  if (m == 0) return 0.0;
  Eigen::MatrixXd a(m, m);
  for (Eigen::Index r = 0; r < m; ++r)
    for (Eigen::Index c = 0; c < m; ++c)
      a(r, c) = k(keep[static_cast<std::size_t>(r)], keep[static_cast<std::size_t>(c)]) *
                scale[static_cast<std::size_t>(r)] * scale[static_cast<std::size_t>(c)];
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
}

double hertz_impact_overlap(double c, double mass, double speed) {
  if (c <= 0.0 || mass <= 0.0 || speed == 0.0) return 0.0;
  // 1/2 m v^2 = 2/5 c delta^(5/2)
  return std::pow(1.25 * mass * speed * speed / c, 0.4);
}

namespace {

__attribute__((format(printf, 1, 2))) std::string format(const char* f, ...) {
  char buf[640];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

// The fiber kinds of a scene: one representative per (material, radius,
// length, nodes).
std::vector<const FiberSpec*> fiber_kinds(const Scene& scene) {
  std::vector<const FiberSpec*> kinds;
  for (const auto& f : scene.fibers) {
    const bool seen = std::any_of(kinds.begin(), kinds.end(), [&](const FiberSpec* k) {
      return k->material == f.material && k->radius == f.radius && k->length == f.length &&
             k->nodes == f.nodes;
    });
    if (!seen) kinds.push_back(&f);
  }
  return kinds;
}

}  // namespace

std::vector<StabilityWarning> stability_warnings(const Scene& scene, double dt_c) {
  std::vector<StabilityWarning> out;
  const double dt = scene.dt;
  // 1. Time step ratio.
  if (std::isfinite(dt_c) && dt_c > 0.0 && dt / dt_c > kWarnTimeStepRatio) {
    out.push_back(
        {"dt_ratio", dt / dt_c, kWarnTimeStepRatio,
         format("simulation.dt = %.4g s is %.3f x the critical estimate %.4g s (> %.2g): "
                "runs may stay bounded up to about 1 x, but an impact on a line contact "
                "(a fiber landing flat) lasts only a few steps and returns more energy "
                "than it took: measured up to +8 %% per bounce at <= 0.5 x, +11..25 %% at "
                "0.6..0.75 x, up to +272 %% at 0.85..1 x (docs/stability.md)",
                dt, dt / dt_c, dt_c, kWarnTimeStepRatio)});
  }
  const auto kinds = fiber_kinds(scene);
  // 2. Moving walls: impact overlap of one element struck at the wall's top
  //    speed (Eq. 23, the softest wall law, so the deepest overlap).
  for (std::size_t w = 0; w < scene.walls.size(); ++w) {
    const Wall& wall = scene.walls[w];
    double v = 0.0;
    for (const auto& m : wall.motion) v = std::max(v, std::abs(m.velocity));
    if (v == 0.0) continue;
    for (const FiberSpec* f : kinds) {
      const Material& mat = scene.materials[static_cast<std::size_t>(f->material)];
      const double m_elem = mat.density * fiber_volume(f->length, f->radius) / (f->nodes - 1);
      const double es =
          contact::wall_effective_modulus(mat.youngs, mat.poisson, wall.youngs, wall.poisson);
      const double c = 4.0 / 3.0 * std::sqrt(f->radius) * es;
      const double d = hertz_impact_overlap(c, m_elem, v);
      const double per_step = v * dt / d;
      if (per_step > kWarnWallStepOverOverlap) {
        out.push_back(
            {"wall_speed", per_step, kWarnWallStepOverOverlap,
             format("walls[%zu] ('%s') moves at %.4g m/s and advances v dt = %.3g m per step, "
                    "%.3g of the overlap %.3g m (%.3g r) an element it strikes reaches "
                    "(Eq. 23, element mass %.3g kg) (> %.2g): the impact lasts only ~%.0f "
                    "steps; lower the speed or dt",
                    w, wall.name.c_str(), v, v * dt, per_step, d, d / f->radius, m_elem,
                    kWarnWallStepOverOverlap, 2.94 / per_step)});
      }
      const double guard = scene.contact.max_overlap_ratio * f->radius;
      if (d / guard > kWarnImpactOverGuard) {
        out.push_back(
            {"impact_overlap", d / guard, kWarnImpactOverGuard,
             format("walls[%zu] ('%s') at %.4g m/s: an element it strikes reaches an overlap "
                    "of %.3g r, %.3g of the guard contact.max_overlap_ratio = %.3g (> %.2g): "
                    "the run may stop as a blow-up",
                    w, wall.name.c_str(), v, d / f->radius, d / guard,
                    scene.contact.max_overlap_ratio, kWarnImpactOverGuard)});
      }
      break;  // one representative fiber per wall is enough for the message
    }
  }
  // 3. Modulus ratios outside the verified range.
  for (std::size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    const double q = m.bond_youngs / m.youngs;
    if (q < kBondContactModulusMin || q > kBondContactModulusMax) {
      out.push_back(
          {"bond_contact_modulus", q, q < 1.0 ? kBondContactModulusMin : kBondContactModulusMax,
           format("materials[%zu] ('%s'): bond_youngs / youngs = %.3g is outside %.0e .. %.0e, "
                  "the range verified by tests/stability (crossed impacts)",
                  i, m.name.c_str(), q, kBondContactModulusMin, kBondContactModulusMax)});
    }
  }
  for (std::size_t w = 0; w < scene.walls.size(); ++w) {
    const Wall& wall = scene.walls[w];
    for (const FiberSpec* f : kinds) {
      const Material& m = scene.materials[static_cast<std::size_t>(f->material)];
      const double q = wall.youngs / m.youngs;
      if (q > kWallFiberModulusMax) {
        out.push_back(
            {"wall_fiber_modulus", q, kWallFiberModulusMax,
             format("walls[%zu] ('%s'): youngs / fiber youngs ('%s') = %.3g exceeds %.0e "
                    "(verified: the paper's 504); the wall contact stiffness saturates near "
                    "the fiber's (Eq. 23), so the ratio costs little time step, but it is "
                    "untested",
                    w, wall.name.c_str(), m.name.c_str(), q, kWallFiberModulusMax)});
        break;
      }
    }
  }
  // 4. Friction that tips a sliding element: the friction force mu F_n acts
  //    at the surface, r from the axis; its moment exceeds the one the normal
  //    force can balance within the element (F_n l_b / 2) when mu r > l_b / 2.
  for (const FiberSpec* f : kinds) {
    const double lb = (f->length - 2.0 * f->radius) / (f->nodes - 1);
    double mu = scene.contact.fiber_fiber ? scene.contact.mu_ff : 0.0;
    std::string which = "contact.mu_ff";
    for (std::size_t w = 0; w < scene.walls.size(); ++w) {
      const double mw = scene.walls[w].friction.value_or(scene.contact.mu_fw);
      if (mw > mu) {
        mu = mw;
        which = "walls[" + std::to_string(w) + "] friction";
      }
    }
    if (mu * f->radius > 0.5 * lb) {
      out.push_back(
          {"friction_tipping", mu * f->radius / (0.5 * lb), 1.0,
           format("%s = %.3g: mu r = %.3g m exceeds half the element length l_b / 2 = %.3g m "
                  "(ratio %.3g): a sliding element tips over its end and hops "
                  "(tests/stability: mu = 10 slides 2.8 x the Coulomb distance)",
                  which.c_str(), mu, mu * f->radius, 0.5 * lb, mu * f->radius / (0.5 * lb))});
      break;
    }
  }
  // 5. Resolution: rigid elements lock when they are long against the span
  //    between contacts (issue 17, docs/resolution.md).
  if (scene.contact.fiber_fiber && scene.fibers.size() + (scene.packing.enabled ? 1u : 0u) > 1) {
    const double phi = densest_solid_fraction(scene);
    double L = scene.packing.length, r = scene.packing.radius;
    int nodes = scene.packing.nodes;
    if (!kinds.empty()) {
      L = kinds.front()->length;
      r = kinds.front()->radius;
      nodes = kinds.front()->nodes;
    }
    const ResolutionEstimate e = resolution_estimate(L, r, nodes, phi);
    if (std::isfinite(e.lb_over_lambda) && e.lb_over_lambda > kWarnElementOverContactSpan) {
      const double q = e.lb_over_lambda;
      const std::string size =
          q <= 0.5
              ? format("bending error ~+%.0f %%, 4 (l_b/lambda)^2 against the continuum reference",
                       100.0 * 4.0 * q * q)
              : std::string("beyond the 4 (l_b/lambda)^2 law (measured to 0.5): the three-rod test "
                            "at l_b/lambda ~ 1 carries ~1.8x the continuum force, and a dense "
                            "bed's F_p at N_n = 11 is 2.1x its N_n = 41 value on one packing, "
                            "which is not yet its limit (150 fibers, docs/resolution.md); "
                            "contact.element_shape = \"curved\" carries 2.5-3x less at N_n = 11");
      out.push_back(
          {"resolution_locking", q, kWarnElementOverContactSpan,
           format("fibers of %d nodes (l_b = %.3g m) in a bed reaching phi ~ %.3g carry ~%.0f "
                  "contacts each, a span between contacts of lambda ~ %.3g m: l_b / lambda = "
                  "%.3g (> %.2g), so the rigid elements lock between contacts and forces come "
                  "out too stiff (%s); nodes >= %d keeps l_b <= lambda / 3 (docs/resolution.md)",
                  nodes, (L - 2.0 * r) / (nodes - 1), phi, e.contacts_per_fiber, e.lambda, q,
                  kWarnElementOverContactSpan, size.c_str(), e.nodes_needed)});
    }
  }
  return out;
}

ResolutionEstimate resolution_estimate(double length, double radius, int nodes, double phi) {
  ResolutionEstimate e;
  e.phi = phi;
  const double d = 2.0 * radius;
  e.contacts_per_fiber = 2.0 * phi * length / d;
  e.lambda = d / phi;
  const double lb = nodes > 1 ? (length - 2.0 * radius) / (nodes - 1) : length - 2.0 * radius;
  e.lb_over_lambda = lb / e.lambda;
  // l_b = (L - 2 r) / (N_n - 1) <= lambda / 3.
  e.nodes_needed = 1 + static_cast<int>(std::ceil(3.0 * (length - 2.0 * radius) / e.lambda - 1e-9));
  return e;
}

double densest_solid_fraction(const Scene& scene) {
  double vol = 0.0, L = 0.0, r = 0.0;
  for (const auto& f : scene.fibers) {
    vol += fiber_volume(f.length, f.radius);
    L = f.length;
    r = f.radius;
  }
  if (scene.packing.enabled && scene.fibers.empty()) {  // not yet placed
    vol += scene.packing.count * fiber_volume(scene.packing.length, scene.packing.radius);
    L = scene.packing.length;
    r = scene.packing.radius;
  }
  if (!(vol > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  // Random dense packing of long rods: phi (L / D) ~ 5.4 (Philipse 1996).
  const double random_packing = std::min(0.6, 5.4 * 2.0 * r / L);
  const Wall* can = nullptr;
  for (const auto& w : scene.walls)
    if (w.kind == Wall::Kind::cylinder) can = &w;
  if (can == nullptr) return random_packing;
  // The lowest target of a downward-facing plane, above an upward-facing one.
  double bottom = std::numeric_limits<double>::quiet_NaN();
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& w : scene.walls) {
    if (w.kind != Wall::Kind::plane) continue;
    const double up = w.normal.dot(Eigen::Vector3d::UnitZ());
    if (up > 0.5) bottom = w.point.z();
    // until_position is along the travel axis (position = point . axis).
    const double az = w.travel_axis.normalized().z();
    if (up < -0.5 && std::abs(az) > 0.99)
      for (const auto& m : w.motion)
        if (m.until_position) lowest = std::min(lowest, *m.until_position * az);
  }
  if (!std::isfinite(bottom) || !std::isfinite(lowest) || !(lowest > bottom)) return random_packing;
  const double phi = vol / (std::numbers::pi * can->radius * can->radius * (lowest - bottom));
  return std::max(random_packing, std::min(phi, 0.9));
}

}  // namespace fiberdem
