"""The cantilever of the paper's Fig. 2b against the elastica.

An 11-node fiber of aspect ratio 25, node 0 clamped, a vertical tip load; for
each alpha = F L_b^2 / (E I) the scene data/scenes/cantilever.toml is run to
static equilibrium and the tip deflection compared with fiberdem.elastica.

    scripts/python dem/python/examples/cantilever_elastica.py [--quick]
"""
import math
import pathlib
import sys

import fiberdem

HERE = pathlib.Path(__file__).resolve()
SCENE = HERE.parents[3] / "data" / "scenes" / "cantilever.toml"

quick = "--quick" in sys.argv
alphas = [1.0] if quick else [0.5, 1.0, 2.0, 5.0]
base = fiberdem.Scene.load(SCENE)
d = base.to_dict()
r = d["fibers"][0]["radius"]
length = d["fibers"][0]["length"]
youngs = d["materials"][0]["youngs"]
lb = length - 2 * r                  # bonded length from node 0 to node N_n - 1
ei = youngs * math.pi * r ** 4 / 4
force1 = d["loads"][0]["force"]      # the file's load, alpha = 1
worst = 0.0
print(f"{'alpha':>6} {'DEM y0/Lb':>10} {'elastica':>10} {'error':>8}")
for alpha in alphas:
    scene = fiberdem.Scene.load(SCENE)
    f = [c * alpha for c in force1]
    scene.set("loads[0].force", f)
    scene.set("stop.max_force_below", 1e-7 * math.hypot(*f))  # static: 1e-7 of the load
    sim = fiberdem.Simulation(scene)
    sim.run()
    x = sim.positions
    y0 = abs(x[-1, 1] - x[0, 1]) / lb if abs(f[1]) > 0 else abs(x[-1, 2] - x[0, 2]) / lb
    ref = fiberdem.elastica.cantilever(alpha)["tip_deflection_over_L"]
    err = y0 / ref - 1
    worst = max(worst, abs(err))
    print(f"{alpha:6.2f} {y0:10.5f} {ref:10.5f} {err:+8.2%}")
print(f"largest error {worst:.2%}")
sys.exit(0 if worst < 0.02 else 1)
