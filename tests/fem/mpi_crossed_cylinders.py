#!/usr/bin/python3
"""ctest (label mpi): the distributed crossed-cylinder solver against the dense
one on the same coarse mesh.

Runs `fiberdem-fem crossed-cylinders --solver dense` (one process), then the
distributed solver under `MPIEXEC --oversubscribe -np RANKS`, optionally also
the distributed solver without mpirun (one rank), and compares force_N row by
row: |F_dist - F_dense| <= rtol F_dense, and the one-rank run against the
multi-rank run within 1e-8 (CG tolerance). Exit 1 on a violation.
"""
import argparse
import csv
import os
import subprocess
import sys


def read(path):
    with open(path) as f:
        rows = [line for line in f if not line.startswith("#")]
    return list(csv.DictReader(rows))


def run(cmd):
    print("+", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fem", required=True)
    ap.add_argument("--mpiexec", required=True)
    ap.add_argument("--prm", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--rtol", type=float, required=True)
    ap.add_argument("--one-rank", action="store_true", help="also run without mpirun")
    a = ap.parse_args()
    stem = None
    results = {}
    for name in ["dense", "dist"] + (["one"] if a.one_rank else []):
        out = os.path.join(a.out, name)
        os.makedirs(out, exist_ok=True)
        solver = "dense" if name == "dense" else "distributed"
        cmd = [a.fem, "crossed-cylinders", "--prm", a.prm, "--solver", solver, "--out", out]
        if name == "dist":
            cmd = [a.mpiexec, "--oversubscribe", "-np", str(a.ranks)] + cmd
        for f in os.listdir(out):
            os.remove(os.path.join(out, f))
        run(cmd)
        csvs = [f for f in os.listdir(out) if f.endswith(".csv")]
        if len(csvs) != 1:
            sys.exit(f"{out}: expected one CSV, found {csvs}")
        results[name] = read(os.path.join(out, csvs[0]))
    ok = True
    dense, dist = results["dense"], results["dist"]
    if len(dense) != len(dist):
        sys.exit("row counts differ")
    print(f"{'overlap_m':>12} {'F dense':>14} {'F distributed':>14} {'rel diff':>10}")
    for d, m in zip(dense, dist):
        fd, fm = float(d["force_N"]), float(m["force_N"])
        rel = (fm - fd) / fd
        print(f"{d['overlap_m']:>12} {fd:14.8g} {fm:14.8g} {rel:10.2e}")
        ok = ok and abs(rel) <= a.rtol
        if float(m["max_penetration_m"]) > 1e-12 * float(m["overlap_m"]):
            print("  penetration", m["max_penetration_m"])
            ok = False
    if "one" in results:
        for m, o in zip(dist, results["one"]):
            rel = abs(float(o["force_N"]) - float(m["force_N"])) / float(m["force_N"])
            if rel > 1e-8:
                print(f"  1 rank vs {a.ranks}: {rel:.2e} at {m['overlap_m']}")
                ok = False
    print("PASS" if ok else f"FAIL (rtol {a.rtol})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
