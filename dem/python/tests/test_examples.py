# The examples of dem/python/examples run on their small cases (--quick); each
# checks its own result against its reference and exits non-zero otherwise.
import os
import pathlib
import subprocess
import sys

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


@pytest.mark.parametrize("name", ["cantilever_elastica.py", "pour_compress_live.py", "kappa_fit.py",
                                  "mu_sweep.py"])
def test_example_runs_and_checks_itself(name, tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, str(EXAMPLES / name), "--quick", "--out", str(tmp_path)],
                       capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
