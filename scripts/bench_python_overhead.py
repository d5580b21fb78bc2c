#!/usr/bin/env python3
"""Stepping the bench bed from Python against the C++ loop (issue 20: < 2 %).

Uses the bed that `fiberdem bench bed --cache DIR` prepared (DIR/bed_densify/
checkpoint.bin, made by the same binary), then times 1500 steps after 200
warm-up steps, as `fiberdem bench bed` does: once with sim.step(1500) (one
call) and once with an observer every 100 steps (15 trips to Python).
Run with scripts/python; prints ns per element-step, wall and process CPU
(on a shared machine the CPU figure of a one-thread run is the one to
compare with the CPU column of `fiberdem bench bed`).

    scripts/python scripts/bench_python_overhead.py CACHE_DIR [THREADS]
"""
import pathlib
import sys
import time

import fiberdem

cache = pathlib.Path(sys.argv[1]).resolve()
threads = int(sys.argv[2]) if len(sys.argv) > 2 else 1
root = pathlib.Path(__file__).resolve().parents[1]
scene = fiberdem.Scene.load(root / "data" / "scenes" / "bench" / "bed_bench.toml",
                            overrides={"packing.from": str(cache / "bed_densify" / "checkpoint.bin")})
for mode in ("step", "observer"):
    sim = fiberdem.Simulation(scene, threads=threads)
    sim.step(200)
    elements = int(sum(n - 1 for _, n, _ in sim.fiber_ranges))
    t0 = time.perf_counter()
    c0 = time.process_time()
    if mode == "step":
        sim.step(1500)
    else:
        calls = []
        sim.run(steps=1500, observers=[(100, lambda s: calls.append(s.step_count))])
    wall = time.perf_counter() - t0
    cpu = time.process_time() - c0
    print(f"python {mode}: {wall * 1e9 / (1500 * elements):.1f} ns per element-step "
          f"(CPU {cpu * 1e9 / (1500 * elements):.1f}; {elements} elements)")
