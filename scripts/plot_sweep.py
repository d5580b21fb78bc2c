#!/usr/bin/python3
"""Plots of `fiberdem sweep` results like the paper's Figs 7 and 10-14.

Usage: plot_sweep.py KIND SWEEP_DIR [--out DIR] [--prefix NAME]
  KIND  fig7   F_p vs phi of the contact-model cases (Fig. 7; for another
               sweep: one curve per case, replicates pooled)
        mu_ff  F_p and sigma_rr vs phi per mu_ff, F_p at fixed phi vs mu_ff
               (Fig. 10a/c), sigma_rr (Fig. 11a), stress ratio vs mu_ff
               (Fig. 12a), force PDFs (Fig. 13a-b), static fraction (Fig. 14)
        mu_fw  the same against mu_fw (Figs 10b/d, 11b, 12b with y = mu_fw, 13c-d)
Reads SWEEP_DIR/sweep.csv (fiberdem sweep's table) and, per case,
SWEEP_DIR/cases/<case>/timeseries.csv and contact_forces.csv. Replicates
(same parameters, other pour seeds) are shown as their mean with a min/max
band. PNGs go to --out (default SWEEP_DIR/plots) named <prefix>_<figure>.png
(prefix: the sweep folder name). Prints the PNG paths and a markdown table
of the replicate means of sweep.csv per case or friction value."""
import argparse
import csv
import math
import os
import re
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def num(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def first_loading(ts, piston="piston"):
    """Arrays of the first loading (piston going down), the rule of fiberdem
    sweep: rows up to the lowest piston position before it first rises by
    more than 1 um."""
    pos = np.array([num(r[piston + "_position_m"]) for r in ts])
    end, pmin = 0, pos[0]
    for i, p in enumerate(pos):
        if p <= pmin:
            pmin, end = p, i
        elif p > pmin + 1e-6:
            break
    cols = {}
    for c in ("solid_fraction", piston + "_force_N", "wall_sigma_rr_Pa", "wall_stress_ratio",
              "ff_static_fraction"):
        cols[c] = np.array([num(r[c]) for r in ts[: end + 1]]) if c in ts[0] else None
    return cols


class Case:
    def __init__(self, sweep_dir, row):
        self.row = row
        self.name = row["case"]
        self.dir = os.path.join(sweep_dir, "cases", self.name)
        self.ok = row["status"] == "SUCCESS"
        self._load = None

    def loading(self):
        if self._load is None:
            ts = read_csv(os.path.join(self.dir, "timeseries.csv"))
            self._load = first_loading(ts)
        return self._load

    def forces(self):
        p = os.path.join(self.dir, "contact_forces.csv")
        if not os.path.exists(p):
            return None, None
        fn, ft = [], []
        with open(p) as f:
            for r in csv.DictReader(f):
                fn.append(float(r["normal_force_N"]))
                ft.append(abs(float(r["tangential_force_N"])))
        return np.array(fn), np.array(ft)


def groups(cases, key):
    """OrderedDict value -> [cases] (successful ones), by the column key."""
    g = OrderedDict()
    for c in cases:
        if c.ok:
            g.setdefault(c.row[key], []).append(c)
    return g


def mean_curve(cases, column, n=200):
    """Replicate mean, min and max of column against phi on the first loading,
    on the phi range all replicates cover."""
    curves = [c.loading() for c in cases]
    lo = max(np.nanmin(cv["solid_fraction"]) for cv in curves)
    hi = min(np.nanmax(cv["solid_fraction"]) for cv in curves)
    if not hi > lo:
        return None
    grid = np.linspace(lo, hi, n)
    ys = []
    for cv in curves:
        phi, y = cv["solid_fraction"], cv[column]
        ok = np.isfinite(phi) & np.isfinite(y)
        order = np.argsort(phi[ok], kind="stable")
        ys.append(np.interp(grid, phi[ok][order], y[ok][order]))
    ys = np.array(ys)
    return grid, ys.mean(axis=0), ys.min(axis=0), ys.max(axis=0)


def color_of(k, n, qualitative=False):
    """Ordered parameters: viridis; unordered cases (models): tab10."""
    if qualitative:
        return plt.get_cmap("tab10")(k % 10)
    return plt.get_cmap("viridis")(0.9 * k / max(1, n - 1))


def plot_vs_phi(ax, g, column, label_fmt, logy=False, qualitative=False):
    for k, (val, cs) in enumerate(g.items()):
        m = mean_curve(cs, column)
        if m is None:
            continue
        grid, mean, mn, mx = m
        color = color_of(k, len(g), qualitative)
        ax.plot(grid, mean, color=color, label=label_fmt(val, len(cs)))
        if len(cs) > 1:
            ax.fill_between(grid, mn, mx, color=color, alpha=0.2, lw=0)
    ax.set_xlabel("solid fraction $\\phi$")
    if logy:
        ax.set_yscale("log")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)


def table_stat(g, column):
    """Per group value: x (float), mean, min, max of a sweep.csv column."""
    xs, ms, los, his = [], [], [], []
    for val, cs in g.items():
        v = np.array([num(c.row[column]) for c in cs])
        v = v[np.isfinite(v)]
        if v.size == 0:
            continue
        xs.append(float(val))
        ms.append(v.mean())
        los.append(v.min())
        his.append(v.max())
    return np.array(xs), np.array(ms), np.array(los), np.array(his)


def errorbar(ax, x, m, lo, hi, **kw):
    ax.errorbar(x, m, yerr=[m - lo, hi - m], capsize=3, marker="o", **kw)


def fp_phi_columns(rows):
    return [c for c in rows[0].keys() if c.startswith("piston_force_N_at_phi_")]


def save(fig, out, prefix, name, made):
    path = os.path.join(out, f"{prefix}_{name}.png")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    made.append(path)


def fig7(sweep_dir, rows, out, prefix, made):
    cases = [Case(sweep_dir, r) for r in rows]
    g = groups(cases, "cases_name")
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    plot_vs_phi(a1, g, "piston_force_N", lambda v, n: f"{v} (n={n})", logy=True, qualitative=True)
    a1.set_ylabel("piston force $F_p$ (N)")
    a1.set_title("Fig. 7: contact models, first loading" if prefix.startswith("fig7")
                 else prefix + ": first loading")
    # F_p at the table's solid fractions, one marker per model.
    cols = fp_phi_columns(rows)
    phis = [float(c.rsplit("_", 1)[1]) for c in cols]
    for k, (val, cs) in enumerate(g.items()):
        ms = np.array([[num(c.row[col]) for c in cs] for col in cols])
        m = np.nanmean(ms, axis=1)
        errorbar(a2, np.array(phis), m, np.nanmin(ms, axis=1), np.nanmax(ms, axis=1),
                 label=f"{val} (n={len(cs)})", color=color_of(k, len(g), True))
    a2.set_yscale("log")
    a2.set_xlabel("solid fraction $\\phi$")
    a2.set_ylabel("$F_p$ at $\\phi$ (N; sweep.csv)")
    a2.grid(alpha=0.3)
    a2.legend(fontsize=7)
    save(fig, out, prefix, "fig7_fp_vs_phi" if prefix.startswith("fig7") else "fp_vs_phi", made)


def friction(sweep_dir, rows, out, prefix, made, key):
    mu = "mu_ff" if key == "contact.mu_ff" else "mu_fw"
    sym = "\\mu_{ff}" if mu == "mu_ff" else "\\mu_{fw}"
    cases = [Case(sweep_dir, r) for r in rows]
    g = groups(cases, key)
    g = OrderedDict(sorted(g.items(), key=lambda kv: float(kv[0])))
    lab = lambda v, n: f"${sym}$ = {v} (n={n})"  # noqa: E731
    a = "a" if mu == "mu_ff" else "b"
    # Fig. 10a/b: F_p vs phi; F_p at fixed phi vs mu.
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    plot_vs_phi(a1, g, "piston_force_N", lab, logy=True)
    a1.set_ylabel("piston force $F_p$ (N)")
    a1.set_title(f"Fig. 10{a}: loading curves (mean, min-max of replicates)")
    for col in fp_phi_columns(rows):
        x, m, lo, hi = table_stat(g, col)
        if x.size:
            errorbar(a2, x, m, lo, hi, label="$\\phi$ = " + col.rsplit("_", 1)[1])
    a2.set_xlabel(f"${sym}$")
    a2.set_ylabel("$F_p$ at fixed $\\phi$ (N)")
    a2.set_yscale("log")
    a2.grid(alpha=0.3)
    a2.legend(fontsize=7)
    save(fig, out, prefix, f"fig10{a}_fp", made)
    # Fig. 10c/d: F_p scaled by the paper's fits.
    fig, ax = plt.subplots(figsize=(5.5, 4))
    scale = (lambda m: 5.7 * m**3 - 33.8 * m**2 + 68.5 * m + 1) if mu == "mu_ff" else (
        lambda m: 0.34 * m + 1)
    for k, (val, cs) in enumerate(g.items()):
        mc = mean_curve(cs, "piston_force_N")
        if mc is not None:
            ax.plot(mc[0], mc[1] / scale(float(val)), color=color_of(k, len(g)),
                    label=lab(val, len(cs)))
    ax.set_yscale("log")
    ax.set_xlabel("solid fraction $\\phi$")
    ax.set_ylabel("$F_p$ / " + ("$(5.7\\mu^3 - 33.8\\mu^2 + 68.5\\mu + 1)$" if mu == "mu_ff"
                                else "$(0.34\\mu + 1)$") + " (N)")
    ax.set_title(f"Fig. 10{'c' if mu == 'mu_ff' else 'd'}: scaled by the paper's fit")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6)
    save(fig, out, prefix, f"fig10{'c' if mu == 'mu_ff' else 'd'}_scaled", made)
    # Fig. 11: sigma_rr vs phi.
    fig, ax = plt.subplots(figsize=(5.5, 4))
    plot_vs_phi(ax, g, "wall_sigma_rr_Pa", lab, logy=True)
    ax.set_ylabel("wall normal stress $\\sigma_{rr}$ (Pa)")
    ax.set_title(f"Fig. 11{a}")
    save(fig, out, prefix, f"fig11{a}_sigma_rr", made)
    # Fig. 12: mean stress ratio over the window vs mu.
    rcol = [c for c in rows[0] if c.startswith("mean_stress_ratio_phi_")][0]
    x, m, lo, hi = table_stat(g, rcol)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    errorbar(ax, x, m, lo, hi, label="$\\sigma_{ry}/\\sigma_{rr}$, mean over $\\phi$ " +
             rcol[len("mean_stress_ratio_phi_"):].replace("_", "-"))
    if mu == "mu_fw":
        xx = np.linspace(0, max(x) * 1.05 if x.size else 2, 10)
        ax.plot(xx, xx, "k--", lw=1, label="$y = \\mu_{fw}$")
        if x.size >= 2:
            p = np.polyfit(x, m, 1)
            ax.plot(xx, np.polyval(p, xx), ":", color="C1",
                    label=f"fit {p[0]:.3f} $\\mu_{{fw}}$ {p[1]:+.3f}")
    ax.set_xlabel(f"${sym}$")
    ax.set_ylabel("wall stress ratio $\\sigma_{ry}/\\sigma_{rr}$")
    ax.set_title(f"Fig. 12{a}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    save(fig, out, prefix, f"fig12{a}_stress_ratio", made)
    # Fig. 13: PDFs of fiber-fiber normal and tangential forces (all samples
    # of the replicates pooled; phi window of the scene's force samples).
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    any_pdf = False
    for k, (val, cs) in enumerate(g.items()):
        fns, fts = [], []
        for c in cs:
            fn, ft = c.forces()
            if fn is not None:
                fns.append(fn)
                fts.append(ft)
        if not fns:
            continue
        any_pdf = True
        color = color_of(k, len(g))
        for ax, f in ((a1, np.concatenate(fts)), (a2, np.concatenate(fns))):
            f = f[f > 0]
            if f.size < 10:
                continue
            bins = np.logspace(np.log10(np.percentile(f, 0.5)), np.log10(f.max()), 40)
            h, e = np.histogram(f, bins=bins, density=True)
            c_ = np.sqrt(e[1:] * e[:-1])
            ax.loglog(c_[h > 0], h[h > 0], color=color, label=lab(val, len(cs)))
    for ax, what in ((a1, "tangential $F_t$"), (a2, "normal $F_n$")):
        ax.set_xlabel(f"fiber-fiber {what} (N)")
        ax.set_ylabel("PDF (1/N)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    a1.set_title(f"Fig. 13{'a' if mu == 'mu_ff' else 'c'}")
    a2.set_title(f"Fig. 13{'b' if mu == 'mu_ff' else 'd'}")
    if any_pdf:
        save(fig, out, prefix, f"fig13{'ab' if mu == 'mu_ff' else 'cd'}_force_pdf", made)
    else:
        plt.close(fig)
    # Fig. 14: static fraction vs mu (mu_ff sweep; also shown for mu_fw).
    scol = [c for c in rows[0] if c.startswith("mean_ff_static_fraction_phi_")][0]
    x, m, lo, hi = table_stat(g, scol)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    errorbar(ax, x, 100 * m, 100 * lo, 100 * hi, label="mean over $\\phi$ " +
             scol[len("mean_ff_static_fraction_phi_"):].replace("_", "-"))
    ax.axhline(90, color="k", ls="--", lw=1, label="90 %")
    ax.set_xlabel(f"${sym}$")
    ax.set_ylabel("static fiber-fiber contacts (%)")
    ax.set_title("Fig. 14" if mu == "mu_ff" else "static contacts vs $\\mu_{fw}$ (paper: 92-93 %)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    save(fig, out, prefix, "fig14_static_fraction" if mu == "mu_ff" else "static_fraction", made)


def summary_table(rows, key):
    """Markdown table of the replicate means of sweep.csv per value of key."""
    cols = [c for c in rows[0] if c.startswith("piston_force_N_at_phi_")]
    cols += [c for c in rows[0] if c.startswith("sigma_rr_Pa_at_phi_")][-1:]
    cols += [c for c in rows[0] if c.startswith("mean_stress_ratio_phi_") or
             c.startswith("mean_ff_static_fraction_phi_")]
    short = {c: c.replace("piston_force_N_at_phi_", "F_p(N) phi=").replace(
        "sigma_rr_Pa_at_phi_", "sigma_rr(Pa) phi=").replace(
        "mean_stress_ratio_phi_", "ratio ").replace("mean_ff_static_fraction_phi_", "static ")
        for c in cols}
    g = OrderedDict()
    for r in rows:
        if r["status"] == "SUCCESS":
            g.setdefault(r[key], []).append(r)
    lines = ["| " + key + " | n | " + " | ".join(short[c] for c in cols) + " |",
             "|" + "---|" * (len(cols) + 2)]
    for val, rs in g.items():
        cells = []
        for c in cols:
            v = np.array([num(r[c]) for r in rs])
            v = v[np.isfinite(v)]
            cells.append(f"{v.mean():.4g}" if v.size else "")
        lines.append(f"| {val} | {len(rs)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("kind", choices=["fig7", "mu_ff", "mu_fw"])
    ap.add_argument("sweep_dir")
    ap.add_argument("--out", help="folder for the PNGs (default SWEEP_DIR/plots)")
    ap.add_argument("--prefix", help="file name prefix (default: the sweep folder name)")
    a = ap.parse_args()
    table = os.path.join(a.sweep_dir, "sweep.csv")
    if not os.path.exists(table):
        sys.exit(f"error: {table}: no such file (run fiberdem sweep first)")
    rows = read_csv(table)
    if not rows:
        sys.exit(f"error: {table}: no cases")
    out = a.out or os.path.join(a.sweep_dir, "plots")
    os.makedirs(out, exist_ok=True)
    prefix = a.prefix or os.path.basename(os.path.normpath(a.sweep_dir))
    made = []
    if a.kind == "fig7":
        if "cases_name" not in rows[0]:
            # Any other sweep: one curve per case name without its replicate.
            for r in rows:
                r["cases_name"] = re.sub(r"_rep[0-9]+$", "", r["case"])
        fig7(a.sweep_dir, rows, out, prefix, made)
    else:
        key = "contact." + a.kind
        if key not in rows[0]:
            sys.exit(f"error: {table} has no column {key}")
        friction(a.sweep_dir, rows, out, prefix, made, key)
    for p in made:
        print(p)
    print()
    print(summary_table(rows, "cases_name" if a.kind == "fig7" else "contact." + a.kind))


if __name__ == "__main__":
    main()
