"""A parameter loop over the fiber-fiber friction mu_ff with Scene.from_dict.

A 20 mm fiber lies along a clamped fiber, with gravity tilted 20 degrees
along them (tan 20 deg = 0.364). Rigid-block statics: it holds for
mu_ff > 0.364 and slides otherwise. Gravity acts from t = 0, so the
tangential spring overshoots to twice its static force and the fiber may slip
part-way for tan < mu_ff < 2 tan (docs/stability.md); the loop therefore
checks mu_ff < tan (slides: more than 1 mm) and mu_ff > 2 tan (holds: less
than 1 mm), and prints the rest beside the rigid block's Coulomb distance
g (sin - mu cos) t^2 / 2.

    scripts/python dem/python/examples/mu_sweep.py [--quick]
"""
import math
import sys

import fiberdem

tilt = math.radians(20.0)
quick = "--quick" in sys.argv


def scene(mu_ff):
    r = 1.2e-3
    return fiberdem.Scene.from_dict({
        "title": f"mu sweep, mu_ff = {mu_ff}",
        "simulation": {"dt": 5e-6, "duration": 0.05 if quick else 0.1,
                       "gravity": [9.81 * math.sin(tilt), 0.0, -9.81 * math.cos(tilt)]},
        "output": {"vtk": False},
        "materials": [{"name": "cord", "contact_damping": 0.3, "bond_damping": 0.1}],
        "contact": {"mu_ff": mu_ff, "tangential_model": "mindlin"},
        "fibers": [
            {"start": [-0.02, 0.0, 0.0], "direction": [1, 0, 0], "length": 0.04, "radius": r, "nodes": 9},
            {"start": [-0.01, 0.0, 2 * r - 1e-6], "direction": [1, 0, 0], "length": 0.02, "radius": r,
             "nodes": 5},
        ],
        "fixed": [{"fiber": 0, "node": k} for k in range(9)],
    })


ok = True
print(f"tan(tilt) = {math.tan(tilt):.3f}")
for mu in ([0.2, 1.0] if quick else [0.1, 0.2, 0.3, 0.5, 0.6, 1.0, 1.4]):
    sim = fiberdem.Simulation(scene(mu))
    first, count = sim.fiber_ranges[1][0], sim.fiber_ranges[1][1]
    x0 = sim.positions[first:first + count, 0].mean()
    sim.run()
    dx = sim.positions[first:first + count, 0].mean() - x0
    t = sim.time
    block = max(0.0, 0.5 * 9.81 * (math.sin(tilt) - mu * math.cos(tilt)) * t * t)
    if mu < math.tan(tilt):
        verdict = dx > 1e-3
    elif mu > 2 * math.tan(tilt):
        verdict = dx < 1e-3
    else:
        verdict = True  # the overshoot band: reported only
    ok &= verdict
    print(f"mu_ff = {mu:4.2f}: moved {dx * 1e3:8.4f} mm (rigid block, Coulomb: {block * 1e3:.3f} mm)"
          f" {'' if verdict else 'NOT AS EXPECTED'}")
sys.exit(0 if ok else 1)
