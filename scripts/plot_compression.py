#!/usr/bin/python3
"""Plots of a compression run (paper Figs 7-8, 11): piston force F_p and
wall normal stress sigma_rr against the solid fraction, loading and
unloading, from one or more timeseries.csv files.
Usage: plot_compression.py OUT.png RUN_DIR [RUN_DIR...]   (label = folder name)
Also prints a short F_p-phi table of the first run (the demo's summary)."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(run):
    with open(os.path.join(run, "timeseries.csv")) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def branches(rows):
    """Split into monotone piston-motion branches (loading: piston going down)."""
    out, cur, sign = [], [], 0
    for a, b in zip(rows, rows[1:]):
        d = b["piston_position_m"] - a["piston_position_m"]
        s = (d > 0) - (d < 0)
        if s == 0:
            continue
        if sign and s != sign:
            out.append((sign, cur))
            cur = []
        sign = s
        cur.append(b)
    if cur:
        out.append((sign, cur))
    return out


def main():
    png, runs = sys.argv[1], sys.argv[2:]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for run in runs:
        rows = [r for r in read(run) if "piston_position_m" in r]
        name = os.path.basename(os.path.normpath(run))
        for k, (sign, br) in enumerate(branches(rows)):
            style = "-" if sign < 0 else "--"
            lab = f"{name} {'load' if sign < 0 else 'unload'} {k // 2 + 1}"
            a1.plot([r["solid_fraction"] for r in br], [r["piston_force_N"] for r in br], style, label=lab)
            a2.plot([r["solid_fraction"] for r in br], [r["wall_sigma_rr_Pa"] for r in br], style, label=lab)
    a1.set_xlabel("solid fraction")
    a1.set_ylabel("piston force F_p (N)")
    a1.set_yscale("symlog", linthresh=0.1)
    a2.set_xlabel("solid fraction")
    a2.set_ylabel("wall normal stress sigma_rr (Pa)")
    for a in (a1, a2):
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    rows = [r for r in read(runs[0]) if "piston_position_m" in r]
    print("loading branch of", runs[0])
    print(f"{'solid_fraction':>15} {'piston_force_N':>15} {'sigma_rr_Pa':>12} {'static_frac':>12}")
    br = branches(rows)
    if br:
        load = br[0][1]
        step = max(1, len(load) // 12)
        for r in load[::step] + [load[-1]]:
            print(f"{r['solid_fraction']:15.4f} {r['piston_force_N']:15.4g} {r['wall_sigma_rr_Pa']:12.4g} "
                  f"{r.get('ff_static_fraction', float('nan')):12.3f}")


if __name__ == "__main__":
    main()
