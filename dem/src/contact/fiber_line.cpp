// Fiber-fiber contact of nearly parallel elements from one energy; the model
// is stated in contact/fiber_line.hpp.
#include "contact/fiber_line.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "contact/angle.hpp"
#include "contact/normal_energy.hpp"
#include "contact/trapezoid.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;

constexpr int kStations = fiber_line_stations;
using Rule = Trapezoid<kStations>;
double station(int i) { return Rule::station(i); }
double weight(int i) { return Rule::weight(i); }

double smoothstep(double t) {
  if (!(t > 0.0)) return 0.0;
  if (!(t < 1.0)) return 1.0;
  return t * t * (3.0 - 2.0 * t);
}

double law_radius(const FiberLineParams& p) { return 0.5 * (p.ra + p.rb); }

// lambda from the closest-point overlap, the sine of the angle and the axial
// overlap of b's projection on a.
double share(const Segment& a, const Segment& b, const FiberLineParams& p) {
  const Vector3d da = a.p1 - a.p0, db = b.p1 - b.p0;
  const double la2 = da.squaredNorm(), lb2 = db.squaredNorm();
  if (!(la2 > 0.0) || !(lb2 > 0.0)) return 0.0;
  const double la = std::sqrt(la2);
  const double reach = p.ra + p.rb;
  // Axial overlap o of the two cylinder parts, ended only by free fiber ends
  // (negative: disjoint, e.g. two fibers end to end). An end at an interior
  // joint continues into the neighbour, so it bounds nothing (with it, a
  // station that crossed a joint of b into the next pair lost the share of
  // that pair's short overlap: a force jump without a type change).
  const double inf = std::numeric_limits<double>::infinity();
  const double u0 = (b.p0 - a.p0).dot(da) / la2, u1 = (b.p1 - a.p0).dot(da) / la2;
  const bool b0_low = u0 <= u1;
  const double b_lo = (b0_low ? p.ends.b0 : p.ends.b1) ? std::min(u0, u1) : -inf;
  const double b_hi = (b0_low ? p.ends.b1 : p.ends.b0) ? std::max(u0, u1) : inf;
  const double lo = std::max(p.ends.a0 ? 0.0 : -inf, b_lo);
  const double hi = std::min(p.ends.a1 ? 1.0 : inf, b_hi);
  const double w_o = smoothstep((hi - lo) * la / reach);
  if (!(w_o > 0.0)) return 0.0;
  const double sin_t = da.cross(db).norm() / (la * std::sqrt(lb2));
  const double l0 = p.rest_length;
  const double s1 = std::sin(p.parallel_angle), s2 = std::sin(2.0 * p.parallel_angle);
  if (!(sin_t > s1)) return w_o;
  const double overlap = std::max(reach - closest_points(a, b).distance, 0.0);
  const double w_t =
      smoothstep((l0 * sin_t - l0 * s1) / (l0 * (s2 - s1) + fiber_line_band_overlap_factor * overlap));
  return (1.0 - w_t) * w_o;
}

struct PointPart {
  double energy = 0.0;
  NormalForce<double> nf{0.0, 0.0, 1.0};
  ContactGeometry g{};
  bool present = false;
};

PointPart point_part(const Segment& a, const Segment& b, const FiberLineParams& p) {
  PointPart out;
  const auto g = fiber_point_contact(a, b, p);
  if (!g) return out;
  const double r = law_radius(p);
  out.g = *g;
  out.present = true;
  out.energy = normal_energy<double>(g->type, p.law, r, p.e_star, g->delta, g->theta,
                                     g->contact_length);
  out.nf = normal_force<double>(g->type, p.law, r, p.e_star, g->delta, g->theta, g->contact_length);
  return out;
}

struct LinePart {
  double energy = 0.0, stiffness = 0.0, delta_sum = 0.0, weight_sum = 0.0;
  std::array<Vector3d, 4> f{Vector3d::Zero(), Vector3d::Zero(), Vector3d::Zero(),
                            Vector3d::Zero()};
};

// The stations (see the header): energy, -grad, stiffness, penetration.
template <bool kForces>
LinePart line_part(const Segment& a, const Segment& b, const FiberLineParams& p) {
  LinePart out;
  const Vector3d da = a.p1 - a.p0, db = b.p1 - b.p0;
  const double lb2 = db.squaredNorm();
  const double reach = p.ra + p.rb, r = law_radius(p);
  const double kappa = p.law.kappa;
  for (int i = 0; i < kStations; ++i) {
    const double s = station(i);
    const Vector3d x = a.p0 + s * da;
    double t = lb2 > 0.0 ? (x - b.p0).dot(db) / lb2 : 0.0;
    // Beyond a joint's bisector plane the station is the neighbour's.
    if (!p.ends.b0 && (p.b_cut0.squaredNorm() > 0.0 ? (x - b.p0).dot(p.b_cut0) < 0.0 : t < 0.0))
      continue;
    if (!p.ends.b1 && (p.b_cut1.squaredNorm() > 0.0 ? !((x - b.p1).dot(p.b_cut1) < 0.0) : t >= 1.0))
      continue;
    t = std::clamp(t, 0.0, 1.0);
    const Vector3d dv = x - (b.p0 + t * db);
    const double d = dv.norm();
    const double pen = reach - d;
    if (!(pen > 0.0) || !(d > 0.0)) continue;
    const double w = weight(i);
    out.energy +=
        w * parallel_cylinders_energy<double>(r, p.e_star, pen, p.rest_length, kappa, p.law.alpha);
    out.delta_sum += w * pen;
    out.weight_sum += w;
    if constexpr (kForces) {
      const NormalForce<double> nf =
          parallel_cylinders<double>(r, p.e_star, pen, p.rest_length, kappa, p.law.alpha);
      const Vector3d fn = (w * nf.force / d) * dv;  // on a's material point x
      out.f[0] += (1.0 - s) * fn;
      out.f[1] += s * fn;
      out.f[2] -= (1.0 - t) * fn;
      out.f[3] -= t * fn;
      out.stiffness += w * nf.stiffness;
    }
  }
  return out;
}

Segment moved(const Segment& s, int node, int dim, double h) {
  Segment out = s;
  (node == 0 ? out.p0 : out.p1)[dim] += h;
  return out;
}

}  // namespace

std::optional<ContactGeometry> fiber_point_contact(const Segment& a, const Segment& b,
                                                   const FiberLineParams& p) {
  GeometryOptions opt;
  opt.parallel_angle = -1.0;  // never the parallel rule: the closest points' law
  return element_contact(a, p.ra, b, p.rb, opt, nullptr, p.ends);
}

double fiber_line_share(const Segment& a, const Segment& b, const FiberLineParams& p) {
  return share(a, b, p);
}

double fiber_line_energy(const Segment& a, const Segment& b, const FiberLineParams& p,
                         bool keep_point) {
  const double lam = share(a, b, p);
  double e = 0.0;
  if (lam > 0.0) e += lam * line_part<false>(a, b, p).energy;
  if (lam < 1.0 && keep_point) e += (1.0 - lam) * point_part(a, b, p).energy;
  return e;
}

std::optional<FiberLineContact> fiber_line_contact(const Segment& a, const Segment& b,
                                                   const FiberLineParams& p, bool keep_point) {
  assert(p.rest_length > 0.0 && p.law.model == NormalModel::geometry_dependent);
  const double lam = share(a, b, p);
  if (!(lam > 0.0)) return std::nullopt;
  const LinePart line = line_part<true>(a, b, p);
  FiberLineContact out{};
  out.share = lam;
  out.f = line.f;
  out.energy = line.energy;
  double stiffness = line.stiffness, damping_c = 1.0;
  double delta = line.weight_sum > 0.0 ? line.delta_sum / line.weight_sum : 0.0;
  const double la = (a.p1 - a.p0).norm();
  double length = line.weight_sum * la;
  if (lam < 1.0) {
    // The blend band: U = lam U_line + (1 - lam) U_point, its gradient with
    // d lam and d U_point by central differences in the 12 coordinates.
    const PointPart pt = keep_point ? point_part(a, b, p) : PointPart{};
    const double reach = p.ra + p.rb;
    const double cp_overlap = std::max(reach - closest_points(a, b).distance, 0.0);
    const double h = std::max(1e-4 * cp_overlap, 1e-11);
    const double du = line.energy - pt.energy;
    for (int node = 0; node < 4; ++node) {
      for (int dim = 0; dim < 3; ++dim) {
        const Segment ap = node < 2 ? moved(a, node, dim, h) : a;
        const Segment am = node < 2 ? moved(a, node, dim, -h) : a;
        const Segment bp = node < 2 ? b : moved(b, node - 2, dim, h);
        const Segment bm = node < 2 ? b : moved(b, node - 2, dim, -h);
        const double dlam = (share(ap, bp, p) - share(am, bm, p)) / (2.0 * h);
        double dpt = 0.0;
        if (keep_point && pt.present) {
          // U_point jumps where the point law changes type (an end of the
          // closest points reaches a free end: Eq. 21 -> Eq. 17, 36 x less
          // energy at delta = 0.05 r, theta = 0.06) or the point contact
          // opens. A central difference across it is the jump / 2h: 5000 N on
          // a 5 N contact at h = 1e-4 p (the demo's quick compression went
          // non-finite at t = 1.365 s with contact.parallel_line_energy).
          // Then the one-sided difference on the side of the same law; 0 if
          // both sides change (no gradient at an isolated point).
          const PointPart pp = point_part(ap, bp, p), pm = point_part(am, bm, p);
          const bool same_p = pp.present && pp.g.type == pt.g.type;
          const bool same_m = pm.present && pm.g.type == pt.g.type;
          if (same_p && same_m)
            dpt = (pp.energy - pm.energy) / (2.0 * h);
          else if (same_p)
            dpt = (pp.energy - pt.energy) / h;
          else if (same_m)
            dpt = (pt.energy - pm.energy) / h;
        }
        // -dU/dx = lam f_line - (1 - lam) dU_point/dx - (U_line - U_point) dlam/dx
        out.f[static_cast<std::size_t>(node)][dim] =
            lam * line.f[static_cast<std::size_t>(node)][dim] - (1.0 - lam) * dpt - du * dlam;
      }
    }
    out.energy = lam * line.energy + (1.0 - lam) * pt.energy;
    stiffness = lam * line.stiffness + (1.0 - lam) * pt.nf.stiffness;
    damping_c = lam >= 0.5 ? 1.0 : pt.nf.damping_c;
    const double d_pt = pt.present ? pt.g.delta : cp_overlap;
    delta = line.weight_sum > 0.0 ? lam * delta + (1.0 - lam) * d_pt : d_pt;
    length = lam * length + (1.0 - lam) * (pt.present ? pt.g.contact_length : 0.0);
  }
  const Vector3d fa = out.f[0] + out.f[1];
  const double fn = fa.norm();
  if (!(fn > 0.0) || !(out.energy > 0.0)) return std::nullopt;
  ContactGeometry& g = out.g;
  g.type = ContactType::cylinder_parallel;
  g.normal = fa / fn;
  g.s = std::clamp(out.f[1].dot(g.normal) / fn, 0.0, 1.0);
  const Vector3d da = a.p1 - a.p0, db = b.p1 - b.p0;
  const Vector3d pa = a.p0 + g.s * da;
  g.t = closest_parameter(b, pa);
  g.delta = delta;
  g.point = pa - (p.ra - 0.5 * delta) * g.normal;
  g.theta = acute_angle(da.cross(db).norm(), std::abs(da.dot(db)));
  g.contact_length = length;
  // Eq. 27's stiffness: the secant F^2 / (2 U) (k for a linear spring, 5/6 of
  // dF/d(delta) for delta^1.5), continuous as stations enter and leave (the sum
  // of the stations' dF/dp jumps by w_i k_i(0+) when one enters: the damping
  // force jumped with it).
  (void)stiffness;
  out.nf = NormalForce<double>{fn, fn * fn / (2.0 * out.energy), damping_c};
  return out;
}

}  // namespace fiberdem::contact
