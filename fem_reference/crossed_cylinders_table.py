#!/usr/bin/python3
"""Markdown tables of the shipped crossed-cylinder curves (for crossed_cylinders.md).

    fem_reference/crossed_cylinders_table.py [--png FILE] [DATA_DIR] [ANGLE ...]

Reads DATA_DIR/crossed_cylinders_<angle>deg_refine<N>.csv (default
data/reference/fem, angles 90 60 30) and prints, per angle, the finest curve
against Hertz (90 deg formula and elliptical Hertz at the angle), against
Hertz with the finite-body compliance C of the same file, against Eq. 19/21
with kappa = 2.5 (alpha = 0.974, as `fiberdem calibrate kappa`), the local
kappa, the patch extents over the Hertz semi-axes, and the change between
refinements |F_N - F_(N-1)| / F_N. --png also plots F_n / elliptical Hertz
against delta/r for every angle and refinement, with Hertz + C and Eq. 19/21.
"""
import math
import os
import sys

ALPHA = 0.974  # Eq. 19 ellipticity correction, default of `fiberdem calibrate kappa`


def read(path):
    meta, rows, header = {}, [], None
    for line in open(path):
        line = line.strip()
        if line.startswith("#"):
            if " = " in line:
                k, v = line[1:].split(" = ", 1)
                meta[k.strip()] = v.strip()
            continue
        cells = line.split(",")
        if header is None:
            header = cells
        else:
            rows.append(dict(zip(header, map(float, cells))))
    return meta, rows


def hertz_axes(r, theta, delta):
    """Semi-axes (a along the bisector, b across) of the Hertz ellipse."""
    from scipy.special import ellipe, ellipk
    from scipy.optimize import brentq
    ca, cb = math.sin(theta / 2) ** 2 / r, math.cos(theta / 2) ** 2 / r
    if abs(cb - ca) < 1e-12 * cb:
        a = math.sqrt(r * delta)
        return a, a
    m = brentq(lambda m: (ellipe(m) / (1 - m) - ellipk(m)) / (ellipk(m) - ellipe(m)) - cb / ca,
               1e-10, 1 - 1e-14)
    k, e = ellipk(m), ellipe(m)
    a = math.sqrt(delta * (k - e) / (ca * m * k))
    return a, a * math.sqrt(1 - m)


def eq21_factor(theta):
    """F_n / F_n^min of Eq. 21 for 0.1 pi <= theta <= 0.5 pi."""
    return 2 - 5 / (2 * math.pi) * (theta - 0.1 * math.pi)


def main():
    args = sys.argv[1:]
    png = None
    if args[:1] == ["--png"]:
        png, args = args[1], args[2:]
    data = args[0] if args else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "data", "reference", "fem")
    angles = [float(a) for a in args[1:]] or [90.0, 60.0, 30.0]
    curves = []
    for ang in angles:
        tag = "%gdeg" % ang
        runs = []
        for n in range(10):
            p = os.path.join(data, "crossed_cylinders_%s_refine%d.csv" % (tag, n))
            if os.path.exists(p):
                runs.append((n, read(p)))
        if not runs:
            continue
        curves.append((ang, runs))
        n_fin, (meta, rows) = runs[-1]
        r = float(meta["radius"].split()[0])
        e = float(meta["youngs_modulus"].split()[0])
        nu = float(meta["poisson_ratio"])
        th = math.radians(ang)
        print("\n%s, refine %d (%s)\n" % (tag, n_fin, meta.get("mesh", "")))
        cols = ["delta/r", "F_n [N]", "F/Hertz90", "F/Hertz(angle)", "F/Hertz+C",
                "C E r", "F/Eq19-21 (k 2.5)", "local kappa", "extent/a, /b"]
        cols += ["dF ref %d-%d" % (runs[i][0], runs[i - 1][0]) for i in range(1, len(runs))]
        print("| " + " | ".join(cols) + " |")
        print("|" + "---:|" * len(cols))
        for i, row in enumerate(rows):
            d, f = row["overlap_m"], row["force_N"]
            eq19 = 2 / 3 * 2.5 * math.sqrt(r) * ALPHA ** -1.5 * e / (1 - nu * nu) * d ** 1.5
            eq = eq19 * eq21_factor(th)
            kappa = 2.5 * f / eq
            a, b = hertz_axes(r, th, d)
            cells = ["%.4g" % (d / r), "%.4g" % f, "%.3f" % (f / row["hertz_N"]),
                     "%.3f" % (f / row["hertz_angle_N"]), "%.3f" % (f / row["hertz_finite_body_N"]),
                     "%.2f" % (row["bulk_compliance_m_per_N"] * e * r), "%.3f" % (f / eq),
                     "%.3f" % kappa,
                     "%.2f, %.2f" % (row["patch_extent_bisector_m"] / a,
                                     row["patch_extent_cross_m"] / b)]
            for j in range(1, len(runs)):
                fa = runs[j][1][1][i]["force_N"]
                fb = runs[j - 1][1][1][i]["force_N"]
                cells.append("%.2f %%" % (100 * abs(fa - fb) / fa))
            print("| " + " | ".join(cells) + " |")
    if png:
        plot(png, curves)


def plot(path, curves):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    colors = {90.0: "C0", 60.0: "C1", 30.0: "C2"}
    for ang, runs in curves:
        c = colors.get(ang, "k")
        for n, (meta, rows) in runs:
            r = float(meta["radius"].split()[0])
            x = [row["overlap_m"] / r for row in rows]
            y = [row["force_N"] / row["hertz_angle_N"] for row in rows]
            last = n == runs[-1][0]
            ax.plot(x, y, "o-" if last else ":", color=c, alpha=1 if last else 0.5,
                    ms=3, label="%g deg FEM refine %d" % (ang, n))
        meta, rows = runs[-1][1]
        r = float(meta["radius"].split()[0])
        x = [row["overlap_m"] / r for row in rows]
        ax.plot(x, [row["hertz_finite_body_N"] / row["hertz_angle_N"] for row in rows], "--",
                color=c, label="%g deg Hertz + finite-body C" % ang)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("delta_n / r (approach of the axes)")
    ax.set_ylabel("F_n / Hertz (elliptical, same angle)")
    ax.set_title("Crossed cylinders r = 10 mm, E = 6.35 MPa, nu = 0.3 (deal.II Q2)")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
