# Calibration and references from Python (issue 20): the kappa and damping
# fits return the CLI's result.json object; the elastica matches linear beam
# theory at small loads.
import csv
import json
import subprocess

import numpy as np
import pytest

import fiberdem


def read_curve(path):
    rows = [r for r in csv.reader(open(path)) if r and not r[0].startswith("#")]
    header, body = rows[0], rows[1:]
    cols = {h: np.array([float(r[i]) for r in body]) for i, h in enumerate(header)}
    return cols


def test_kappa_fit_equals_the_cli_result_json(tmp_path, exe, source):
    data = source / "data" / "calibration" / "kappa_crossed_90deg_synthetic.csv"
    c = read_curve(data)
    py = fiberdem.calibrate.kappa(c["overlap_m"], c["force_N"], force_std=c["force_std_N"],
                                  radius=0.01, youngs=6.35e6, poisson=0.3, angle=90.0)
    subprocess.run([exe, "calibrate", "kappa", "--data", str(data), "--radius", "0.01",
                    "--youngs", "6.35e6", "--poisson", "0.3", "--out", str(tmp_path), "--no-plot"],
                   check=True, capture_output=True)
    cli = json.load(open(tmp_path / "result.json"))
    for key in ("kappa", "kappa_std", "kappa_ci95", "n_points", "reduced_chi2", "rms_residual_N"):
        assert py[key] == cli[key], key
    # The synthetic file's truth is kappa = 2.5 (its header): within 3 standard errors.
    assert abs(py["kappa"] - 2.5) < 3 * py["kappa_std"]


def test_kappa_refuses_bad_arrays():
    with pytest.raises(ValueError, match="same length"):
        fiberdem.calibrate.kappa([1e-4, 2e-4], [1.0], radius=0.01, youngs=6.35e6)
    with pytest.raises(ValueError, match="angle"):
        fiberdem.calibrate.kappa([1e-4, 2e-4, 3e-4], [1, 2, 3], radius=0.01, youngs=6.35e6, angle=120)
    with pytest.raises(ValueError):
        fiberdem.calibrate.kappa([1e-4, -2e-4, 3e-4], [1, 2, 3], radius=0.01, youngs=6.35e6)
    with pytest.raises(ValueError, match="loss"):
        fiberdem.calibrate.kappa([1e-4, 2e-4, 3e-4], [1, 2, 3], radius=0.01, youngs=6.35e6, loss="l1")
    with pytest.raises(ValueError, match="numbers"):
        fiberdem.calibrate.kappa(["a", "b", "c"], [1, 2, 3], radius=0.01, youngs=6.35e6)


def test_elastica_tends_to_linear_beam_theory():
    # Small load: tip deflection / L -> alpha / 3 (Euler-Bernoulli), shortening ~ (alpha/3)^2 * 3/5... only
    # the first is used here: relative error O(alpha^2).
    for alpha in (1e-3, 1e-2):
        tip = fiberdem.elastica.cantilever(alpha)
        assert tip["tip_deflection_over_L"] == pytest.approx(alpha / 3.0, rel=5 * alpha * alpha)
    # The paper's Fig. 2 point: alpha = 1 gives 0.30172 (docs/verification.md).
    assert fiberdem.elastica.cantilever(1.0)["tip_deflection_over_L"] == pytest.approx(0.30172, abs=1e-5)
    with pytest.raises(ValueError):
        fiberdem.elastica.cantilever(float("nan"))
