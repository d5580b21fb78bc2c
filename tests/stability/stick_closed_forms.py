#!/usr/bin/env python3
"""Closed forms behind docs/stability.md, issue 16, "The start" (standard
library only; not run by ctest): the stick scene of stick_scenes.hpp (5-node
fiber, L = 20 mm, r = 1.2 mm, paper material) at mu 1.4, 0.9 atan(mu).

1. Static demand per wall contact of a rigid fiber and of a beam on the wall
   as an elastic foundation, with Mindlin springs sharing one displacement
   (F_t,i ~ K_t,i ~ sqrt(F_n,i)), before and after capping at mu F_n.
2. The undamped start: one mass on a spring K = K0 sqrt(t / T) loaded by
   F0 t / T (RK4), its universal overshoot and crossing times, and a linear
   spring's (K_t with a floor).
Figures of the model (settled shares, K_ref) are inputs measured with the
probe StickStartProbe.DISABLED_ContactForcesDuringTheRamp.
"""
import math

MU = 1.4
TILT = 0.9 * math.atan(MU)
TAN = math.tan(TILT)
R, L_C, L_B = 1.2e-3, 17.6e-3, 4.4e-3  # radius, contact line (end nodes), element
RHO, E_B = 1157.5, 6.35e6
M_FIBER = RHO * (math.pi * R * R * L_C + 4.0 / 3.0 * math.pi * R**3)
W = M_FIBER * 9.81


def mindlin_share(n):
    """|F_t| / (mu F_n) per contact, no slip: F_t ~ sqrt(F_n), sum = W sin a."""
    sq = [math.sqrt(v) for v in n]
    scale = sum(n) / sum(sq)
    return [TAN / MU * scale / s for s in sq]


def capped(n):
    """The same with every contact past the limit held at mu F_n."""
    fixed, free = set(), list(range(len(n)))
    while True:
        rest = TAN * sum(n) - sum(MU * n[i] for i in fixed)
        ssum = sum(math.sqrt(n[i]) for i in free)
        ratio = {i: rest * math.sqrt(n[i]) / ssum / (MU * n[i]) for i in free}
        over = [i for i in free if ratio[i] > 1.0]
        if not over:
            return [1.0 if i in fixed else ratio[i] for i in range(len(n))]
        fixed.update(over)
        free = [i for i in free if i not in over]


def rk4_start(eps, p=0.5, tau_end=0.5, n=200000, threshold=None):
    """eps v'' = tau - s, s' = tau^p v': peak of s / tau, where, first crossing."""
    h, w, s, t = tau_end / n, 0.0, 0.0, 0.0
    best, t_best, cross = 0.0, 0.0, None

    def f(t, w, s):
        return (t - s) / eps, (t**p) * w

    for _ in range(n):
        k1 = f(t, w, s)
        k2 = f(t + h / 2, w + h / 2 * k1[0], s + h / 2 * k1[1])
        k3 = f(t + h / 2, w + h / 2 * k2[0], s + h / 2 * k2[1])
        k4 = f(t + h, w + h * k3[0], s + h * k3[1])
        w += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        s += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        t += h
        if t > 1e-6 and s / t > best:
            best, t_best = s / t, t
        if threshold and cross is None and t > 1e-6 and s / t >= threshold:
            cross = t
    return best, t_best, cross


def main():
    print(f"tilt {math.degrees(TILT):.3f} deg, tan {TAN:.4f}, tan/mu {TAN / MU:.4f}, "
          f"margin {1 - TAN / MU:.4f}, m {M_FIBER:.4e} kg, W {W:.4e} N")
    # 1. Rigid fiber: linear normal load, resultant tan(a) r downhill.
    e = TAN * R
    centres = [-6.6e-3, -2.2e-3, 2.2e-3, 6.6e-3]
    rigid = [1 + 12 * e * x / L_C**2 for x in centres]
    print("rigid shares", [round(v, 3) for v in rigid], "no slip", [round(v, 3) for v in mindlin_share(rigid)],
          "capped", [round(v, 3) for v in capped(rigid)])
    # Beam on an elastic foundation: k_f from the settled mean overlap.
    n_mean = W * math.cos(TILT) / 4
    delta = 5.99e-9  # settled centre overlap (probe)
    k_f = n_mean / (L_B * delta)
    ei = E_B * math.pi * R**4 / 4
    lam = (4 * ei / k_f) ** 0.25
    beta = 1 / lam

    def carried(u):  # integral_0^u of 2 e^-s cos s: share of an end load within u
        return 1 + math.exp(-u) * (math.sin(u) - math.cos(u))

    c1 = carried(beta * L_B)
    c2 = carried(2 * beta * L_B) - c1
    m_hemi = RHO * 2 / 3 * math.pi * R**3
    m_elem = RHO * math.pi * R * R * L_B
    q = 4 * m_hemi / M_FIBER      # end hemisphere weight / mean element load
    p = 4 * TAN * R / L_C         # friction moment's end force / mean element load
    u = 4 * m_elem / M_FIBER      # uniform part
    beam = [u + (q - p) * c1, u + (q - p) * c2, u + (q + p) * c2, u + (q + p) * c1]
    print(f"beam: EI {ei:.4e} N m^2, k_f {k_f:.3e} N/m^2, lambda {lam * 1e3:.3f} mm "
          f"(fiber {L_C / lam:.1f} lambda, element {L_B / lam:.2f}); end share {c1:.3f}, next {c2:.3f}")
    print("beam shares", [round(v, 3) for v in beam], "no slip", [round(v, 3) for v in mindlin_share(beam)])
    model = [0.794, 0.977, 0.619, 1.610]  # settled shares (probe, beta_c 0.3)
    k_ref = [15.61, 19.39, 15.04, 23.28]  # settled K_ref (N/m, probe)
    k_sum = sum(k_ref)
    print("model, springs' shares", [round(TAN / MU * 4 * k / k_sum / n, 3) for k, n in zip(k_ref, model)])
    # 2. The start.
    for w0t in (30, 70, 200, 700):
        best, t_best, _ = rk4_start(1 / w0t**2, tau_end=1.0, n=400000)
        print(f"w0 T {w0t}: S/F peak {best:.9f} at tau {t_best:.5f} = {t_best * w0t**0.8:.3f} (w0 T)^-4/5")
    w0 = math.sqrt(k_sum / M_FIBER)
    for ramp in (0.1, 0.3, 1.0):
        _, _, cross = rk4_start(1 / (w0 * ramp) ** 2, threshold=MU / TAN)
        print(f"w0 {w0:.1f} rad/s, ramp {ramp} s: 1-DOF crosses mu at {cross * ramp * 1e3:.2f} ms")
    best, t_best, _ = rk4_start(1 / (w0 * 0.1) ** 2, p=0.0, threshold=MU / TAN)
    print(f"linear spring: peak {best:.4f} at {t_best * 0.1 * 1e3:.2f} ms (1 - sin x / x: 1.2172)")


if __name__ == "__main__":
    main()
