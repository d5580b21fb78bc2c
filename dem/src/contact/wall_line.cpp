// Conservative element-flat-wall contact (Eqs. 22-23 from one energy);
// the model is stated in contact/wall_line.hpp.
#include "contact/wall_line.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "contact/angle.hpp"
#include "contact/normal_energy.hpp"
#include "contact/trapezoid.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;

constexpr int kStations = wall_line_stations;
using Rule = Trapezoid<kStations>;
double station(int i) { return Rule::station(i); }
double weight(int i) { return Rule::weight(i); }

// w and its gradient dw/dp_k. d = |p0 - p1| (= u L0, u the sine of the tilt),
// t = (d - a) / b with a = L0 sin(phi_w) and the band's width
// b = L0 (sin(2 phi_w) - sin(phi_w)) + c_w max(p0, p1), w = 3 t^2 - 2 t^3 on
// [0, 1] (C1). The width grows with the overlap so that the blend's couple
// (U_end - U_line) dw/dp, U ~ k p^2, adds a stiffness of order k / c_w^2 only
// (docs/stability.md, "Flat-wall contact stiffness").
struct Blend {
  double w, dw0, dw1;
};
Blend blend(double p0, double p1, const WallLineParams& p) {
  const double a = p.rest_length * std::sin(p.parallel_angle);
  const bool deep0 = p0 >= p1;
  const double p_deep = std::max(deep0 ? p0 : p1, 0.0);
  const double b = p.rest_length * (std::sin(2.0 * p.parallel_angle) - a / p.rest_length) +
                   wall_line_band_overlap_factor * p_deep;
  const double d = std::abs(p0 - p1);
  const double t = (d - a) / b;
  if (!(t > 0.0)) return {0.0, 0.0, 0.0};
  if (!(t < 1.0)) return {1.0, 0.0, 0.0};
  const double dw_dt = 6.0 * t * (1.0 - t);
  // dt/dp_k = (dd/dp_k - t db/dp_k) / b; dd/dp_deep = 1, dd/dp_shallow = -1,
  // db/dp_deep = c_w (p_deep > 0 inside the band: d > a > 0 and p_deep >= d / 2).
  const double dt_deep = (1.0 - t * wall_line_band_overlap_factor) / b, dt_shallow = -1.0 / b;
  const double w = t * t * (3.0 - 2.0 * t);
  return deep0 ? Blend{w, dw_dt * dt_deep, dw_dt * dt_shallow}
               : Blend{w, dw_dt * dt_shallow, dw_dt * dt_deep};
}

double line_energy(double p0, double p1, const WallLineParams& p) {
  double e = 0.0;
  for (int i = 0; i < kStations; ++i) {
    const double s = station(i);
    const double pi = (1.0 - s) * p0 + s * p1;
    if (pi > 0.0) e += weight(i) * wall_parallel_energy(p.r, p.e_star, pi, p.rest_length, p.kappa);
  }
  return e;
}

double end_energy(double p_deep, const WallLineParams& p) {
  if (!(p_deep > 0.0)) return 0.0;
  return 0.4 * wall_end(p.r, p.e_star, p_deep).force * p_deep;  // Eq. 23 integrated
}

}  // namespace

double wall_line_energy(double p0, double p1, const WallLineParams& p) {
  const Blend b = blend(p0, p1, p);
  double e = 0.0;
  if (b.w < 1.0) e += (1.0 - b.w) * line_energy(p0, p1, p);
  if (b.w > 0.0) e += b.w * end_energy(std::max(p0, p1), p);
  return e;
}

std::optional<WallLineContact> plane_line_contact(const Segment& a, const Plane& w,
                                                  const WallLineParams& p) {
  assert(std::abs(w.normal.squaredNorm() - 1.0) < 1e-12 && "Plane::normal must be unit length");
  assert(p.rest_length > 0.0 && p.r > 0.0);
  const Vector3d d = a.p1 - a.p0;
  const double p0 = p.r - (a.p0 - w.point).dot(w.normal);  // node overlaps
  const double p1 = p.r - (a.p1 - w.point).dot(w.normal);
  if (!(p0 > 0.0) && !(p1 > 0.0)) return std::nullopt;
  const Blend b = blend(p0, p1, p);
  const bool deep0 = p0 >= p1;
  const double p_deep = deep0 ? p0 : p1;

  // Line part: dU_line/dp0 = sum w_i (1 - s_i) F_22(p_i), dU_line/dp1 = sum w_i s_i F_22(p_i).
  double g0 = 0.0, g1 = 0.0, k_line = 0.0, u_line = 0.0;
  if (b.w < 1.0) {
    for (int i = 0; i < kStations; ++i) {
      const double s = station(i);
      const double pi = (1.0 - s) * p0 + s * p1;
      if (!(pi > 0.0)) continue;
      const NormalForce<double> f = wall_parallel(p.r, p.e_star, pi, p.rest_length, p.kappa);
      g0 += weight(i) * (1.0 - s) * f.force;
      g1 += weight(i) * s * f.force;
      k_line += weight(i) * f.stiffness;
    }
    if (b.w > 0.0) u_line = line_energy(p0, p1, p);
  }
  // End part (Eq. 23 at the deeper end).
  NormalForce<double> fe{0.0, 0.0, 0.9128709291752769};
  double u_end = 0.0;
  if (b.w > 0.0) {
    fe = wall_end(p.r, p.e_star, p_deep);
    u_end = end_energy(p_deep, p);
  }
  // dU/dp_k = (1 - w) dU_line/dp_k + w dU_end/dp_k + (U_end - U_line) dw/dp_k.
  const double du = u_end - u_line;
  const double d0 = (1.0 - b.w) * g0 + b.w * (deep0 ? fe.force : 0.0) + du * b.dw0;
  const double d1 = (1.0 - b.w) * g1 + b.w * (deep0 ? 0.0 : fe.force) + du * b.dw1;

  WallLineContact out{};
  out.p0 = p0;
  out.p1 = p1;
  out.blend = b.w;
  out.elastic = NodeLoads{d0 * w.normal, d1 * w.normal, Vector3d::Zero(), Vector3d::Zero()};
  const double force = d0 + d1;  // > 0: both parts push
  out.nf = NormalForce<double>{force, (1.0 - b.w) * k_line + b.w * fe.stiffness,
                               b.w < 0.5 ? 1.0 : fe.damping_c};

  // Geometry for friction, damping, the joint rule and output.
  const bool both_in = p0 > 0.0 && p1 > 0.0;
  const double p_in = deep0 ? p0 : p1, p_out = deep0 ? p1 : p0;
  const double frac = both_in ? 1.0 : p_in / (p_in - p_out);  // penetrating fraction
  const double delta_line = both_in ? 0.5 * (p0 + p1) : 0.5 * p_in;
  ContactGeometry& g = out.g;
  g.type = b.w < 1.0 ? ContactType::wall_parallel : ContactType::wall_end;
  g.delta = (1.0 - b.w) * delta_line + b.w * p_deep;
  g.normal = w.normal;
  g.s = b.w < 1.0 ? std::clamp(d1 / force, 0.0, 1.0) : (deep0 ? 0.0 : 1.0);
  g.point = a.p0 + g.s * d - (p.r - 0.5 * g.delta) * w.normal;  // middle of the overlap zone
  g.t = 0.0;
  const double hn = d.dot(w.normal);
  g.theta = acute_angle(std::abs(hn), (d - hn * w.normal).norm());
  g.contact_length = b.w < 1.0 ? frac * d.norm() : 0.0;
  g.spans_element = both_in && b.w < 1.0;
  return out;
}

}  // namespace fiberdem::contact
