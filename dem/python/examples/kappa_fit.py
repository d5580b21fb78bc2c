"""Fit kappa (Eqs. 18-22) to a crossed-cylinder force-overlap curve from a CSV.

The default file is SYNTHETIC (data/calibration/kappa_crossed_90deg_synthetic.csv,
made with kappa = 2.5; its header says how): the fit should find 2.5 within
its uncertainty.

    scripts/python dem/python/examples/kappa_fit.py [FILE.csv]
"""
import csv
import pathlib
import sys

import fiberdem

HERE = pathlib.Path(__file__).resolve()
path = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 and not sys.argv[1].startswith("--") else \
    HERE.parents[3] / "data" / "calibration" / "kappa_crossed_90deg_synthetic.csv"
rows = [r for r in csv.reader(open(path)) if r and not r[0].startswith("#")]
header = rows[0]
col = {h: [float(r[i]) for r in rows[1:]] for i, h in enumerate(header)}
res = fiberdem.calibrate.kappa(col["overlap_m"], col["force_N"], force_std=col.get("force_std_N"),
                               radius=0.01, youngs=6.35e6, poisson=0.3, angle=90.0)
lo, hi = res["kappa_ci95"]
print(f"{path.name}: kappa = {res['kappa']:.4f} +- {res['kappa_std']:.4f} (95 %: {lo:.4f}..{hi:.4f}), "
      f"{res['n_points']} points, reduced chi2 {res['reduced_chi2']:.3f}")
sys.exit(0 if lo <= 2.5 <= hi or "synthetic" not in path.name else 1)
