#!/usr/bin/python3
"""FEM vs elastica tip deflection y0/L(alpha) -> data/reference/fem/cantilever_y0.png.

3D curves: cantilever_refine*.csv; the finest 2D plane-stress curve
(cantilever_2d_refine*.csv), if present, is overlaid.

Usage: plot_cantilever.py DATA_DIR. The elastica curve is computed here by an
independent shooting method (RK4 + bisection), not read from the CSV.
"""
import glob
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def elastica_y0(alpha, n=2000):
    def shoot(k0):
        th, dth, y = 0.0, k0, 0.0
        h = 1.0 / n
        f = lambda s: (s[1], -alpha * math.cos(s[0]), math.sin(s[0]))
        for _ in range(n):
            s = (th, dth, y)
            k1 = f(s)
            k2 = f([a + 0.5 * h * b for a, b in zip(s, k1)])
            k3 = f([a + 0.5 * h * b for a, b in zip(s, k2)])
            k4 = f([a + h * b for a, b in zip(s, k3)])
            th, dth, y = [a + h / 6 * (b + 2 * c + 2 * d + e)
                          for a, b, c, d, e in zip(s, k1, k2, k3, k4)]
        return dth, y
    lo, hi = 0.0, alpha
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if shoot(mid)[0] < 0:
            lo = mid
        else:
            hi = mid
    return shoot(0.5 * (lo + hi))[1]


def read(path):
    rows = [l for l in open(path) if not l.startswith("#")]
    head = rows[0].strip().split(",")
    data = [list(map(float, l.split(","))) for l in rows[1:] if l.strip()]
    return {k: [r[i] for r in data] for i, k in enumerate(head)}


data_dir = sys.argv[1] if len(sys.argv) > 1 else "data/reference/fem"
alphas = [0.05 + 0.1 * i for i in range(101)]  # 0.05 .. 10.05
plt.plot(alphas, [elastica_y0(a) for a in alphas], "k-", label="elastica (shooting)")
for path in sorted(glob.glob(os.path.join(data_dir, "cantilever_refine*.csv"))):
    d = read(path)
    ref = os.path.basename(path)[len("cantilever_refine"):-4]
    plt.plot(d["alpha"], d["y0_over_L"], "o", mfc="none", label=f"FEM Q2 3D, refine {ref}")
paths_2d = sorted(glob.glob(os.path.join(data_dir, "cantilever_2d_refine*.csv")))
if paths_2d:
    d = read(paths_2d[-1])
    ref = os.path.basename(paths_2d[-1])[len("cantilever_2d_refine"):-4]
    plt.plot(d["alpha"], d["y0_over_L"], "x", label=f"FEM Q2 2D plane stress, refine {ref}")
plt.xlabel(r"$\alpha = F L^2 / (E I)$")
plt.ylabel(r"$y_0 / L$")
plt.title("Cantilever, tip load: deal.II FEM (3D, 2D) vs elastica")
plt.legend()
plt.grid(alpha=0.3)
out = os.path.join(data_dir, "cantilever_y0.png")
plt.savefig(out, dpi=120)
print(out)
