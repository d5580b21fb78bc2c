#!/usr/bin/python3
"""Plot a calibration fit written by `fiberdem calibrate kappa|damping|bond-damping`.

Reads DIR/fit.csv (data, fit, residual per point) and DIR/model.csv (dense
model curve) and writes DIR/fit.png: data and fitted model on top, residuals
below. Called by the command itself; run by hand as
    /usr/bin/python3 calibration/scripts/plot_fit.py --kind kappa --dir OUT
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--kind", choices=["kappa", "damping", "bond-damping"], required=True)
    ap.add_argument("--dir", required=True)
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    fit = read(os.path.join(a.dir, "fit.csv"))
    model = read(os.path.join(a.dir, "model.csv"))
    if a.kind == "kappa":
        x, y, s, xs, xl, yl, res_unit = ("overlap_m", "force_N", "force_std_N", 1e3,
                                          "overlap [mm]", "normal force [N]", "N")
        fy = "fit_N"
        ry = "residual_N"
    elif a.kind == "bond-damping":
        x, y, s, xs, xl, yl, res_unit = ("time_s", "tip_displacement_m", "std", 1.0,
                                          "time [s]", "tip displacement [m]", "m")
        fy = "fit"
        ry = "residual"
    else:
        x, y, s, xs, xl, yl, res_unit = ("impact_speed_m_s", "restitution", "restitution_std",
                                          1.0, "impact speed [m/s]", "restitution [-]", "-")
        fy = "fit"
        ry = "residual"
    fig, (ax, axr) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.0),
                                  gridspec_kw={"height_ratios": [3, 1]})
    curves = sorted({r["curve"] for r in fit})
    for k, c in enumerate(curves):
        color = f"C{k}"
        pts = [r for r in fit if r["curve"] == c]
        mod = [r for r in model if r["curve"] == c]
        px = [float(r[x]) * xs for r in pts]
        py = [float(r[y]) for r in pts]
        ps = [float(r[s]) for r in pts]
        label = mod[0]["label"] if mod else f"curve {c}"
        if a.kind == "bond-damping":
            ax.plot(px, py, ".", ms=2, color=color, label=f"data {c}")
        elif any(v > 0 for v in ps):
            ax.errorbar(px, py, yerr=ps, fmt="o", ms=3, color=color, label=f"data {c}")
        else:
            ax.plot(px, py, "o", ms=3, color=color, label=f"data {c}")
        ax.plot([float(r[x]) * xs for r in mod], [float(r[fy]) for r in mod], "-",
                color=color, label=f"fit: {label}")
        axr.plot(px, [float(r[ry]) for r in pts], "o", ms=3, color=color)
    axr.axhline(0.0, color="k", lw=0.8)
    ax.set_ylabel(yl)
    axr.set_ylabel(f"residual [{res_unit}]")
    axr.set_xlabel(xl)
    ax.legend(fontsize=8)
    ax.set_title(a.title, fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(a.dir, "fit.png"), dpi=120)


if __name__ == "__main__":
    main()
