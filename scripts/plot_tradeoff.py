#!/usr/bin/python3
"""Pareto plot and curves of a `fiberdem tradeoff` study.

Usage: plot_tradeoff.py STUDY_DIR [--out DIR] [--prefix NAME] [--cost cpu|wall]
Reads STUDY_DIR/tradeoff.csv (fiberdem tradeoff's table) and the case folders
STUDY_DIR/cases/<case>_rep<k>/timeseries.csv. Writes
  <prefix>_pareto.png   error of the loading curve (F_p/A) against cost, one
                        marker per run, coloured by knob; the grey band is the
                        reference's replicate scatter; the line joins the
                        runs no other run beats in both cost and error
  <prefix>_curves.png   F_p against solid fraction of every run (reference
                        replicates in black), one panel per knob
(prefix: the study folder name) in --out (default STUDY_DIR/plots) and
prints their paths."""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def num(s):
    try:
        v = float(s)
        return v if math.isfinite(v) else None
    except (TypeError, ValueError):
        return None


def series(path):
    cols = {}
    with open(path) as f:
        r = csv.reader(f)
        head = next(r)
        data = [[] for _ in head]
        for row in r:
            if len(row) != len(head):
                continue
            for i, v in enumerate(row):
                data[i].append(num(v))
    for i, h in enumerate(head):
        cols[h] = data[i]
    return cols


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study_dir")
    ap.add_argument("--out")
    ap.add_argument("--prefix")
    ap.add_argument("--cost", choices=["cpu", "wall"], default="cpu")
    a = ap.parse_args()
    table = os.path.join(a.study_dir, "tradeoff.csv")
    if not os.path.exists(table):
        sys.exit(f"{table}: no such file (run fiberdem tradeoff first)")
    with open(table) as f:
        rows = list(csv.DictReader(f))
    out = a.out or os.path.join(a.study_dir, "plots")
    os.makedirs(out, exist_ok=True)
    prefix = a.prefix or os.path.basename(os.path.normpath(a.study_dir))
    cost_key = "cpu_time_s" if a.cost == "cpu" else "wall_time_s"

    refs = [r for r in rows if r["knob"] == "reference" and r["status"] == "SUCCESS"]
    knobs = []
    for r in rows:
        if r["knob"] not in ("reference", "scatter_mean", "scatter_max") and r["knob"] not in knobs:
            knobs.append(r["knob"])
    cmap = plt.get_cmap("tab10")
    colour = {k: cmap(i % 10) for i, k in enumerate(knobs)}

    scatter = None
    for r in rows:
        if r["knob"] == "scatter_mean":
            scatter = num(r["err_pressure_loading"])

    fig, ax = plt.subplots(figsize=(10, 5.5))
    errs = [num(r["err_pressure_loading"]) for r in rows
            if r["knob"] not in ("reference", "scatter_mean", "scatter_max")]
    errs = [e for e in errs if e is not None and e > 0]
    floor = min(errs + ([scatter] if scatter else [])) / 2 if errs else 1e-3
    pts = []
    for r in rows:
        if r["knob"] in ("reference", "scatter_mean", "scatter_max") or r["status"] != "SUCCESS":
            continue
        c, e = num(r[cost_key]), num(r["err_pressure_loading"])
        if c is None or e is None:
            continue
        pts.append((c, e, r))
        ax.scatter(c, max(e, floor), color=colour[r["knob"]], s=36, zorder=3)
        ax.annotate(r["case"], (c, max(e, floor)), fontsize=7, xytext=(3, 3),
                    textcoords="offset points")
    for k in knobs:
        ax.scatter([], [], color=colour[k], label=k)
    ref_cost = [num(r[cost_key]) for r in refs if num(r[cost_key]) is not None]
    if ref_cost:
        ref_cost.sort()
        m = ref_cost[len(ref_cost) // 2]
        ax.axvline(m, color="k", ls=":", lw=1, label=f"reference cost ({m:.0f} s)")
    if scatter:
        ax.axhspan(floor, scatter, color="0.85", zorder=0,
                   label=f"reference replicate scatter ({100 * scatter:.1f} %)")
    # Pareto front: no other run is both cheaper and more accurate.
    front = sorted(p for p in pts if not any(q[0] <= p[0] and q[1] < p[1] or
                                             q[0] < p[0] and q[1] <= p[1] for q in pts))
    if front:
        ax.plot([p[0] for p in front], [max(p[1], floor) for p in front], "k-", lw=0.8,
                label="Pareto front")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(bottom=floor)
    ax.set_xlabel(("CPU" if a.cost == "cpu" else "wall") + " time of the run (s, one thread)")
    ax.set_ylabel("relative L2 error of F_p/A on loading, phi 0.25-0.5\n(runs with error 0 drawn at the bottom)")
    ax.set_title("speed-accuracy trade: one knob at a time from the reference")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    p1 = os.path.join(out, f"{prefix}_pareto.png")
    fig.savefig(p1, dpi=120)
    plt.close(fig)
    print(p1)

    n = max(1, len(knobs))
    ncol = min(3, n)
    nrow = (n + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.4 * nrow), squeeze=False)
    for i, k in enumerate(knobs):
        ax = axes[i // ncol][i % ncol]
        for r in refs + [r for r in rows if r["knob"] == k and r["status"] == "SUCCESS"]:
            d = os.path.join(a.study_dir, "cases", f"{r['case']}_rep{r['replicate']}")
            ts = os.path.join(d, "timeseries.csv")
            if not os.path.exists(ts):
                continue
            s = series(ts)
            phi, fp = s.get("solid_fraction"), s.get("piston_force_N")
            if not phi or not fp:
                continue
            is_ref = r["knob"] == "reference"
            ax.plot(phi, fp, color="k" if is_ref else None, lw=0.8 if is_ref else 1.0,
                    label=("reference" if r["replicate"] == "1" else None) if is_ref
                    else r["case"])
        ax.set_xlim(0.2, 0.52)
        ax.set_title(k, fontsize=9)
        ax.set_xlabel("solid fraction")
        ax.set_ylabel("F_p (N)")
        ax.legend(fontsize=6)
        ax.grid(True, alpha=0.3)
    for j in range(len(knobs), nrow * ncol):
        axes[j // ncol][j % ncol].axis("off")
    fig.tight_layout()
    p2 = os.path.join(out, f"{prefix}_curves.png")
    fig.savefig(p2, dpi=110)
    plt.close(fig)
    print(p2)


if __name__ == "__main__":
    main()
