#!/usr/bin/python3
"""Plot of paper Fig. 2b: tip deflection y0/L against alpha = F L^2/(E I) for the
DEM discretizations in a `fiberdem verify cantilever` CSV, over the elastica.
Usage: plot_cantilever.py CSV PNG [FEM_CSV...]"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    head, data = rows[0], rows[1:]
    return [{k: float(v) for k, v in zip(head, r)} for r in data]


def main():
    rows = read(sys.argv[1])
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ref = sorted({(r["alpha"], r["elastica_y0_over_L"]) for r in rows})
    ax.plot([a for a, _ in ref], [y for _, y in ref], "k-", label="elastica (project solver)")
    markers = {7: "o", 11: "s", 21: "^"}
    for n in sorted({int(r["nodes"]) for r in rows}):
        pts = sorted((r["alpha"], r["y0_over_L"]) for r in rows if int(r["nodes"]) == n)
        ax.plot([a for a, _ in pts], [y for _, y in pts], markers.get(n, "x"), mfc="none",
                label=f"DEM N_n = {n}")
    for extra in sys.argv[3:]:
        fem = read(extra)
        ax.plot([r["alpha"] for r in fem], [r["y0_over_L"] for r in fem], "r+", label=f"FEM {extra.split('/')[-1]}")
    ax.set_xscale("log")
    ax.set_xlabel(r"$F L^2 / (E I)$")
    ax.set_ylabel(r"$y_0 / L$")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=120)


if __name__ == "__main__":
    main()
