#pragma once
// The bond update (paper Section 2, Eqs. 3-10) for N bonds at once, one bond
// per SIMD lane. ONE implementation of the bond math, used with N = 1 by the
// public update_bond() and with N = 4 by Simulation::apply_bonds(), so the
// scalar API and the engine agree bitwise by construction: every lane runs the
// same sequence of IEEE operations (elementwise +, -, *, /, sqrt; no fused
// multiply-add, -ffp-contract=off; no reassociation), whatever N and whatever
// lane a bond sits in.
//
// Lanes<1> is plain double; Lanes<4> is a GCC vector-extension type (4
// doubles, one AVX2 register on x86-64-v3, two SSE2 registers otherwise): the
// code is portable C++ for GCC/Clang, no intrinsics. Branches of the scalar
// model are blends (both sides computed, then select), except the rare
// transcendental ones (the exact spin for phi^2 >= 1e-4, cos/sin for
// |spin| >= 1e-2, the magnitude restore of carry()), which are scalar fix-ups
// of only the lanes that need them: the common path has no libm call.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fiberdem/model/bond.hpp"

// Without AVX (-march below x86-64-v3) GCC notes that 32-byte vector
// arguments/returns change the ABI; these helpers are inline-only, never an
// interface, and GCC reports at the end of the translation unit, so the
// warning stays off for the including file (no push/pop).
#pragma GCC diagnostic ignored "-Wpsabi"

namespace fiberdem::bond_lanes {

template <int N>
struct Lanes;

template <>
struct Lanes<1> {
  using V = double;
  using M = bool;
  static V splat(double c) { return c; }
  static double get(V v, int) { return v; }
  static void set(V& v, int, double x) { v = x; }
  static bool on(M m, int) { return m; }
  static M mand(M a, M b) { return a && b; }
  static M mnot(M a) { return !a; }
  static bool any(M m) { return m; }
  static V sel(M m, V a, V b) { return m ? a : b; }
  static V sqrt(V x) { return std::sqrt(x); }
};

template <>
struct Lanes<4> {
  typedef double V __attribute__((vector_size(4 * sizeof(double))));
  typedef std::int64_t M __attribute__((vector_size(4 * sizeof(std::int64_t))));
  [[gnu::always_inline]] static V splat(double c) { return V{c, c, c, c}; }
  [[gnu::always_inline]] static double get(V v, int l) { return v[l]; }
  [[gnu::always_inline]] static void set(V& v, int l, double x) { v[l] = x; }
  [[gnu::always_inline]] static bool on(M m, int l) { return m[l] != 0; }
  [[gnu::always_inline]] static M mand(M a, M b) { return a & b; }
  [[gnu::always_inline]] static M mnot(M a) { return ~a; }
  [[gnu::always_inline]] static bool any(M m) { return ((m[0] | m[1]) | (m[2] | m[3])) != 0; }
  [[gnu::always_inline]] static V sel(M m, V a, V b) { return m ? a : b; }
  [[gnu::always_inline]] static V sqrt(V x) {
    V r;
    for (int l = 0; l < 4; ++l) r[l] = std::sqrt(x[l]);
    return r;
  }
};

// A 3-vector of lanes. Every dot/cross is written out in a fixed order,
// dot = (x x' + y y') + z z', cross = (y z' - z y', z x' - x z', x y' - y x').
template <int N>
struct L3 {
  using V = typename Lanes<N>::V;
  V x, y, z;
};

template <int N>
[[gnu::always_inline]] inline L3<N> operator+(const L3<N>& a, const L3<N>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <int N>
[[gnu::always_inline]] inline L3<N> operator-(const L3<N>& a, const L3<N>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <int N>
[[gnu::always_inline]] inline L3<N> operator-(const L3<N>& a) {
  return {-a.x, -a.y, -a.z};
}
template <int N>
[[gnu::always_inline]] inline L3<N> operator*(typename Lanes<N>::V s, const L3<N>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <int N>
[[gnu::always_inline]] inline typename Lanes<N>::V dot(const L3<N>& a, const L3<N>& b) {
  return (a.x * b.x + a.y * b.y) + a.z * b.z;
}
template <int N>
[[gnu::always_inline]] inline L3<N> cross(const L3<N>& a, const L3<N>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <int N>
[[gnu::always_inline]] inline L3<N> sel(typename Lanes<N>::M m, const L3<N>& a, const L3<N>& b) {
  using Ln = Lanes<N>;
  return {Ln::sel(m, a.x, b.x), Ln::sel(m, a.y, b.y), Ln::sel(m, a.z, b.z)};
}

// Lane l of a Vec3 field.
template <int N>
[[gnu::always_inline]] inline void put(L3<N>& a, int l, const Vec3& v) {
  Lanes<N>::set(a.x, l, v.x());
  Lanes<N>::set(a.y, l, v.y());
  Lanes<N>::set(a.z, l, v.z());
}
template <int N>
[[gnu::always_inline]] inline Vec3 take(const L3<N>& a, int l) {
  return {Lanes<N>::get(a.x, l), Lanes<N>::get(a.y, l), Lanes<N>::get(a.z, l)};
}

// The rare branches, one lane at a time (the same functions for any N).
// Exact spin of a rigid rotation by phi = |w| dt: 2 atan(tan(phi/2) c).
inline double spin_exact(double phi2, double wn_dt) {
  const double phi = std::sqrt(phi2);
  return 2.0 * std::atan(std::tan(0.5 * phi) * (wn_dt / phi));
}
// tan(phi/2) / (phi/2) for phi^2 >= 1e-4 (phi = |w| dt of the node spin).
inline double cayley_factor(double phi2) {
  const double h = 0.5 * std::sqrt(phi2);
  return std::tan(h) / h;
}
// Magnitude restore of a carried vector: factor sqrt(|u|^2 / |r|^2).
inline double restore_factor(double mag2, double r2) { return std::sqrt(mag2 / r2); }

// The frame rotation of one step, shared by the two stored vectors: the
// minimal rotation n_old -> n (Rodrigues without normalising the axis,
// k = n_old x n, |k| = sin phi, u' = u + k x u + k x (k x u) / (1 + cos phi);
// a bond never flips within one step), then the spin about n by (cs, sn),
// then removal of the round-off component along n.
template <int N>
struct FrameLanes {
  using V = typename Lanes<N>::V;
  L3<N> k;
  V inv_1pc;
  L3<N> n;
  V cs, sn;
  [[gnu::always_inline]] L3<N> apply(const L3<N>& u) const {
    const L3<N> ku = cross(k, u);
    L3<N> r = (u + ku) + inv_1pc * cross(k, ku);
    r = cs * r + sn * cross(n, r);
    return r - dot(r, n) * n;
  }
};

// u + k x u + k x (k x u) / (1 + cos): the rotation of a FrameLanes
// without its spin and projection (the half-step rotation of the increments).
template <int N>
[[gnu::always_inline]] inline L3<N> rodrigues_of(const FrameLanes<N>& rot, const L3<N>& u) {
  const L3<N> ku = cross(rot.k, u);
  return (u + ku) + rot.inv_1pc * cross(rot.k, ku);
}

// Carry a stored perpendicular vector into the new frame (model-notes:
// rotate, do not just project). A zero vector stays as it is; a rotation that
// collapses it (|r|^2 not > 0) gives zero; the magnitude is restored exactly
// only when the relative change of |r|^2 is at least 1e-12, which a rotation
// never produces: no square root in practice.
template <int N>
[[gnu::always_inline]] inline L3<N> carry(const L3<N>& u, const FrameLanes<N>& rot) {
  using Ln = Lanes<N>;
  using V = typename Ln::V;
  const V zero = Ln::splat(0.0);
  const V mag2 = dot(u, u);
  const L3<N> r = rot.apply(u);
  const V r2 = dot(r, r);
  const V rel = r2 / mag2 - 1.0;
  const auto is_zero = mag2 == zero;
  const auto r_pos = r2 > zero;
  L3<N> out = sel<N>(is_zero, u, sel<N>(r_pos, r, L3<N>{zero, zero, zero}));
  const auto small = Ln::mand(rel < Ln::splat(1e-12), rel > Ln::splat(-1e-12));
  const auto fix = Ln::mand(Ln::mand(Ln::mnot(is_zero), r_pos), Ln::mnot(small));
  if (Ln::any(fix)) {
    for (int l = 0; l < N; ++l) {
      if (!Ln::on(fix, l)) continue;
      const double f = restore_factor(Ln::get(mag2, l), Ln::get(r2, l));
      Ln::set(out.x, l, Ln::get(r.x, l) * f);
      Ln::set(out.y, l, Ln::get(r.y, l) * f);
      Ln::set(out.z, l, Ln::get(r.z, l) * f);
    }
  }
  return out;
}

// The half-step frame (issue 16: a free tumbling fiber gained energy
// e-fold every ~0.1 s). The step's frame rotation R = T(n, spin) S(axis
// -> n) has the quaternion q = (cos(spin/2) sqrt((1+c)/2), cos(spin/2) k /
// sqrt(2(1+c)) + sin(spin/2) (sqrt((1+c)/2) n + n x k / sqrt(2(1+c)))),
// c = axis.n, k = axis x n (n.k = 0); its square root R^(1/2) has the
// quaternion (1 + q_w, q_v) / sqrt(2 (1 + q_w)), i.e. the same Rodrigues
// form u + v x u + v x (v x u) / (1 + q_w) with v = q_v. The increments of
// the step are made in the frame of the half step (axis nh = R^(1/2) axis,
// the relative velocity at the mid-step chord d - dt (v_j - v_i) / 2) and
// carried by R^(1/2) to the new frame: S' = R S + R^(1/2) dS is
// time-symmetric. Made at the end of the step and carried by all of R (as
// before), they gave the stored loads a lag of half a step's rotation in
// the bond frame, a non-conservative (follower) part that a spinning,
// vibrating fiber turned into energy.
// hcs, hsn: cos and sin of spin / 2; rot: the step's frame rotation.
template <int N>
[[gnu::always_inline]] inline FrameLanes<N> half_step_frame(const L3<N>& axis, const L3<N>& n,
                                                           const FrameLanes<N>& rot,
                                                           const typename Lanes<N>::V& hcs,
                                                           const typename Lanes<N>::V& hsn) {
  using Ln = Lanes<N>;
  using V = typename Ln::V;
  const V zero = Ln::splat(0.0);
  FrameLanes<N> hrot;
  {
    const V opc = 1.0 + dot(axis, n);
    const V root = Ln::sqrt(Ln::splat(2.0) * opc);  // sqrt(2 (1 + c))
    const V ws = root * 0.5;                        // sqrt((1 + c) / 2)
    const V inv_root = 1.0 / root;
    const L3<N> ks = inv_root * rot.k;
    const V qw = hcs * ws;
    hrot.k = (hcs * ks + (hsn * ws) * n) + hsn * cross(n, ks);
    hrot.inv_1pc = 1.0 / (1.0 + qw);
    hrot.n = n;
    hrot.cs = Ln::splat(1.0);
    hrot.sn = zero;
  }
  return hrot;
}

// N bonds: lane l reads p[l], the node kinematics x/v/w of i and j, the state
// s[l], and writes out[l] and s[l].
template <int N>
struct BondLaneRefs {
  static constexpr std::size_t kLanes = static_cast<std::size_t>(N);
  const BondParams* p[kLanes];
  const Vec3* xi[kLanes];
  const Vec3* xj[kLanes];
  const Vec3* vi[kLanes];
  const Vec3* vj[kLanes];
  const Vec3* wi[kLanes];
  const Vec3* wj[kLanes];
  BondState* s[kLanes];
  BondLoad* out[kLanes];
};

template <int N>
[[gnu::always_inline]] inline void update_bonds_lanes(const BondLaneRefs<N>& ref, double dt) {
  using Ln = Lanes<N>;
  using V = typename Ln::V;
  const V zero = Ln::splat(0.0);

  // Gather.
  L3<N> xi, xj, vi, vj, wi, wj, shear, bend, axis;
  V twist, kn, kt, ktwist, kbend, cn, ct, ctwist, cbend, rest;
  for (int l = 0; l < N; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    put(xi, l, *ref.xi[lu]);
    put(xj, l, *ref.xj[lu]);
    put(vi, l, *ref.vi[lu]);
    put(vj, l, *ref.vj[lu]);
    put(wi, l, *ref.wi[lu]);
    put(wj, l, *ref.wj[lu]);
    const BondState& s = *ref.s[lu];
    put(shear, l, s.shear_force);
    put(bend, l, s.bend_moment);
    put(axis, l, s.axis);
    Ln::set(twist, l, s.twist_moment);
    const BondParams& p = *ref.p[lu];
    Ln::set(kn, l, p.kn);
    Ln::set(kt, l, p.kt);
    Ln::set(ktwist, l, p.ktwist);
    Ln::set(kbend, l, p.kbend);
    Ln::set(cn, l, p.cn);
    Ln::set(ct, l, p.ct);
    Ln::set(ctwist, l, p.ctwist);
    Ln::set(cbend, l, p.cbend);
    Ln::set(rest, l, p.rest_length);
  }

  const L3<N> d = xj - xi;
  const V len = Ln::sqrt(dot(d, d));
  const L3<N> n{d.x / len, d.y / len, d.z / len};
  const L3<N> half = Ln::splat(0.5) * d;

  // Frame update of the incremental quantities.
  // Spin of the frame about the new axis: for a rigid rotation by
  // phi = |w| dt about w (w the mean angular velocity, c = cos(w, n)) the
  // exact turn is 2 atan(tan(phi/2) c); for phi^2 < 1e-4, to 5th order,
  // phi c (1 + phi^2 (1 - c^2)/12) = (w.n) dt (1 + dt^2 (|w|^2 - (w.n)^2)/12),
  // which needs no square root. Zero for w = 0.
  const L3<N> wm = Ln::splat(0.5) * (wi + wj);
  const V w2 = dot(wm, wm);
  const V wn_dt = dot(wm, n) * dt;
  const V phi2 = w2 * dt * dt;
  const auto spinning = w2 > zero;
  V spin = Ln::sel(spinning, wn_dt * (1.0 + (phi2 - wn_dt * wn_dt) / 12.0), zero);
  // Cayley factor of the node spin over the step, tan(phi/2) / (phi/2)
  // (below): 1 + phi^2/12 + phi^4/120 for phi^2 < 1e-4 (error 17 phi^6 /
  // 20160 < 1e-15), the exact quotient otherwise (and 1 for w = 0).
  V cayley = 1.0 + phi2 * (1.0 / 12.0 + phi2 / 120.0);
  const auto exact_spin = Ln::mand(spinning, Ln::mnot(phi2 < Ln::splat(1e-4)));
  if (Ln::any(exact_spin)) {
    for (int l = 0; l < N; ++l)
      if (Ln::on(exact_spin, l)) {
        Ln::set(spin, l, spin_exact(Ln::get(phi2, l), Ln::get(wn_dt, l)));
        Ln::set(cayley, l, cayley_factor(Ln::get(phi2, l)));
      }
  }
  FrameLanes<N> rot;
  // |spin| < 1e-2: Taylor to 5th order, error below spin^6/720 ~ 1e-15
  // relative; otherwise std::cos / std::sin (lane fix-up). The same for the
  // half turn spin/2 of the half-step rotation below.
  const V s2 = spin * spin;
  rot.cs = 1.0 - s2 * (0.5 - s2 / 24.0);
  rot.sn = spin * (1.0 - s2 * (1.0 / 6.0 - s2 / 120.0));
  const V hspin = Ln::splat(0.5) * spin;
  const V hs2 = hspin * hspin;
  V hcs = 1.0 - hs2 * (0.5 - hs2 / 24.0);
  V hsn = hspin * (1.0 - hs2 * (1.0 / 6.0 - hs2 / 120.0));
  const auto taylor = Ln::mand(spin < Ln::splat(1e-2), spin > Ln::splat(-1e-2));
  const auto trig = Ln::mnot(taylor);
  if (Ln::any(trig)) {
    for (int l = 0; l < N; ++l) {
      if (!Ln::on(trig, l)) continue;
      Ln::set(rot.cs, l, std::cos(Ln::get(spin, l)));
      Ln::set(rot.sn, l, std::sin(Ln::get(spin, l)));
      Ln::set(hcs, l, std::cos(Ln::get(hspin, l)));
      Ln::set(hsn, l, std::sin(Ln::get(hspin, l)));
    }
  }
  rot.k = cross(axis, n);
  rot.inv_1pc = 1.0 / (1.0 + dot(axis, n));
  rot.n = n;
  shear = carry(shear, rot);
  bend = carry(bend, rot);

  // The half-step frame (half_step_frame).
  const FrameLanes<N> hrot = half_step_frame(axis, n, rot, hcs, hsn);
  // nh = R^(1/2) axis (Rodrigues with hrot.k, without the projection).
  const L3<N> ka = cross(hrot.k, axis);
  const L3<N> nh = (axis + ka) + hrot.inv_1pc * cross(hrot.k, ka);

  // Relative velocity of j's bond point w.r.t. i's, at the bond midpoint of
  // the mid-step chord d_mid = d - dt (v_j - v_i) / 2 (positions drift with
  // the half-step velocities), the node spins by their Cayley rate: for a
  // rigid step rotation Q by phi about e (x' = Q x, both nodes spinning at
  // w = phi e / dt), d' - d = 2 tan(phi/2) e x d_mid exactly, so v_rel = 0 to
  // round-off at any rate.
  const L3<N> dv = vj - vi;
  const L3<N> half_mid = half - (Ln::splat(0.25) * dt) * dv;
  const L3<N> v_rel = dv - cayley * cross(wi + wj, half_mid);
  const V v_n = dot(v_rel, n);
  const L3<N> v_t = v_rel - v_n * n;
  const L3<N> w_rel = wj - wi;
  const V twist_rate = dot(w_rel, n);
  const L3<N> bend_rate = w_rel - twist_rate * n;

  // Increments, Eqs. 4-6 (the stored loads act on j against its relative
  // motion), in the half-step frame and carried to the new one.
  const L3<N> v_t_h = v_rel - dot(v_rel, nh) * nh;
  const V twist_rate_h = dot(w_rel, nh);
  const L3<N> bend_rate_h = w_rel - twist_rate_h * nh;
  shear = shear - (kt * dt) * rodrigues_of(hrot, v_t_h);
  twist = twist - (ktwist * dt) * twist_rate_h;
  bend = bend - (kbend * dt) * rodrigues_of(hrot, bend_rate_h);
  shear = shear - dot(shear, n) * n;
  bend = bend - dot(bend, n) * n;

  // Eq. 3 (total stretch) + damping Eqs. 7-8.
  const L3<N> force_j = ((-kn * (len - rest) - cn * v_n) * n + shear) - ct * v_t;
  // Eqs. 5-6 + damping Eqs. 9-10.
  const L3<N> moment_j = ((twist - ctwist * twist_rate) * n + bend) - cbend * bend_rate;
  // The force acts at the bond midpoint: lever moment (-d/2) x F on both
  // nodes (node i: (d/2) x (-F)), so angular momentum is conserved exactly.
  const L3<N> lever = cross(-half, force_j);
  const L3<N> moment_i = lever - moment_j;
  const L3<N> moment_jt = lever + moment_j;

  // Scatter.
  for (int l = 0; l < N; ++l) {
    const auto lu = static_cast<std::size_t>(l);
    BondState& s = *ref.s[lu];
    s.shear_force = take(shear, l);
    s.twist_moment = Ln::get(twist, l);
    s.bend_moment = take(bend, l);
    s.axis = take(n, l);
    BondLoad& o = *ref.out[lu];
    o.force_j = take(force_j, l);
    o.moment_i = take(moment_i, l);
    o.moment_j = take(moment_jt, l);
  }
}

}  // namespace fiberdem::bond_lanes

