"""A pour and a compression with the piston force plotted live (F_p against phi).

A small bed built in code (the paper's cords, N_n = 6, in a 40 mm cell): the
pour settles under gravity, its state is saved, and a second scene starts from
it (packing.from) with a piston pressing down at 80 mm/s. A callback every
`every` steps records the piston force (Simulation.wall), the solid fraction
and the static share of fiber-fiber contacts (Simulation.contacts) and, with
--live, redraws the figure; the end result is saved as pour_compress.png.

    scripts/python dem/python/examples/pour_compress_live.py [--quick] [--live] [--out DIR]
"""
import math
import os
import pathlib
import sys
import tempfile

import fiberdem

quick = "--quick" in sys.argv
live = "--live" in sys.argv
out = pathlib.Path(sys.argv[sys.argv.index("--out") + 1]) if "--out" in sys.argv else \
    pathlib.Path(tempfile.mkdtemp(prefix="fiberdem_example_"))
out.mkdir(parents=True, exist_ok=True)

count = 30 if quick else 80
cord = {"name": "rubber_cord", "density": 1157.5, "youngs": 6.35e6, "poisson": 0.3,
        "bond_damping": 0.0335, "contact_damping": 0.016}
walls = [
    {"name": "bottom", "type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "youngs": 3.2e9},
    {"name": "container", "type": "cylinder", "point": [0, 0, 0], "axis": [0, 0, 1], "radius": 0.02,
     "youngs": 3.2e9},
]
packing = {"count": count, "batch": 5, "material": "rubber_cord", "length": 0.03, "radius": 0.0012,
           "nodes": 6, "column_fraction": 0.06}
pour = fiberdem.Scene.from_dict({
    "title": "example: pour",
    "simulation": {"dt": 1e-5, "duration": 0.3 if quick else 0.8, "gravity": [0, 0, -9.81],
                   "global_damping": 10.0, "seed": 1},
    "output": {"vtk": False},
    "materials": [cord],
    "contact": {"mu_ff": 1.4, "mu_fw": 0.6},
    "walls": walls,
    "packing": packing,
})
sim = fiberdem.Simulation(pour)
sim.run()
packed = out / "pour.bin"
sim.save(packed)
print(f"poured {count} fibers: t = {sim.time:.3f} s, kinetic energy {sim.energies()['kinetic']:.3g} J, "
      f"phi {sim.observables()['solid_fraction']:.3f}")

# The piston stops where the bed would reach phi = 0.4 (fiber volume / area).
r, length = packing["radius"], packing["length"]
fiber_volume = math.pi * r * r * (length - 2 * r) + 4.0 / 3.0 * math.pi * r ** 3
stop_height = count * fiber_volume / (0.4 * math.pi * 0.02 ** 2)
compress = fiberdem.Scene.from_dict({
    "title": "example: compression",
    "simulation": {"dt": 1e-5, "duration": 2.0, "gravity": [0, 0, -9.81]},  # ends with the piston
    "output": {"vtk": False},
    "materials": [cord],
    "contact": {"mu_ff": 1.4, "mu_fw": 0.6, "max_overlap_ratio": 2.0},
    "walls": walls + [{"name": "piston", "type": "plane", "point": [0, 0, 0.3], "normal": [0, 0, -1],
                       "youngs": 3.2e9, "start_gap": 1e-3,
                       "motion": [{"velocity": -0.08, "until_position": stop_height}]}],
    "packing": dict(packing, **{"from": str(packed)}),
})
phi, force, static = [], [], []
plt = None
if live:
    import matplotlib.pyplot as plt  # interactive backend if there is a display
    plt.ion()
    fig, ax = plt.subplots()


def record(s):
    phi.append(s.observables()["solid_fraction"])
    force.append(s.wall("piston")["normal_force"])  # F_p: the bed's push along -normal (up)
    # The contact records: the static share of fiber-fiber contacts (paper Fig. 14).
    c = s.contacts()
    pairs = c[c["b"] >= 0]
    static.append(pairs["static"].mean() if len(pairs) else float("nan"))
    if live and len(phi) % 10 == 0:
        ax.clear()
        ax.plot(phi, force)
        ax.set_xlabel("solid fraction phi")
        ax.set_ylabel("piston force F_p (N)")
        plt.pause(0.001)


sim = fiberdem.Simulation(compress)
sim.run(observers=[(100, record)])
print(f"compressed: {len(phi)} samples, phi {phi[0]:.3f} -> {max(phi):.3f}, max F_p {max(force):.3g} N, "
      f"static fiber-fiber contacts at the end {static[-1]:.0%}")
try:
    import matplotlib
    matplotlib.use("Agg") if not live else None
    import matplotlib.pyplot as plt2
    fig2, ax2 = plt2.subplots()
    ax2.plot(phi, force)
    ax2.set_xlabel("solid fraction phi")
    ax2.set_ylabel("piston force F_p (N)")
    fig2.savefig(out / "pour_compress.png", dpi=100)
    print(f"plot: {out / 'pour_compress.png'}")
except ImportError:
    print("matplotlib not installed: no plot")
# A compression that loads the bed: the force grows with phi.
sys.exit(0 if max(force) > 0 and max(phi) > phi[0] else 1)
