#!/usr/bin/env python3
"""The cost-growth table of docs/performance.md from `fiberdem bench --json`
files (issue 22 item 6): per case and thread count, the median over the
files (rounds) of each figure, as a Markdown table.

    scripts/growth_table.py ROUND1.json ROUND2.json ROUND3.json ...

Each file holds one round of `fiberdem bench growth bed --reps 1 --json F`;
rows are the growth_* cases (and bed, when present) in order of elements.
"""
import json
import statistics
import sys


def main(files):
    rows = {}
    for f in files:
        with open(f) as fh:
            for c in json.load(fh)["cases"]:
                if not (c["name"].startswith("growth_") or c["name"] == "bed"):
                    continue
                rows.setdefault((c["name"], c["threads"]), []).append(c)
    if not rows:
        sys.exit("no growth_* or bed cases in " + ", ".join(files))

    def med(v, key, sub=None):
        xs = [(x[key][sub] if sub else x[key]) for x in v if key in x]
        return statistics.median(xs) if xs else float("nan")

    def elements(name):
        v = rows.get((name, 1)) or rows.get((name, 2))
        return v[0].get("elements", 5500)

    names = sorted({n for n, _ in rows}, key=lambda n: (elements(n), n))
    print("| case | fibers | elements | threads | rounds | wall ns/el-step | CPU ns/el-step | heap B/el | "
          "peak RSS B/el | ff contacts/el | wall contacts/el | floor+piston el share | rebuilds/1000 steps | "
          "neighbor share | fiber contacts | walls | bonds | integration |")
    print("|" + "---|" * 18)
    for n in names:
        for t in (1, 2):
            v = rows.get((n, t))
            if not v:
                continue
            steps = v[0].get("steps", 1500)
            reb = med(v, "neighbor_rebuilds")
            print("| {} | {} | {:,} | {} | {} | {:.0f} | {:.0f} | {:.0f} | {} | {:.2f} | {} | {} | {} | "
                  "{:.1f} % | {:.1f} % | {:.1f} % | {:.1f} % | {:.1f} % |".format(
                      n, v[0].get("fibers", 550), elements(n), t, len(v), med(v, "ns_per_element_step"),
                      med(v, "cpu_ns_per_item"), med(v, "bytes_per_element"),
                      "{:.0f}".format(med(v, "peak_rss_bytes_per_element")) if "peak_rss_bytes_per_element" in v[0] else "-",
                      med(v, "ff_contacts_per_element"),
                      "{:.3f}".format(med(v, "fw_contacts_per_element")) if "fw_contacts_per_element" in v[0] else "-",
                      "{:.3f}".format(med(v, "floor_piston_elements_per_element")) if "floor_piston_elements_per_element" in v[0] else "-",
                      "{:.0f}".format(1000 * reb / steps) if reb == reb else "-",
                      100 * med(v, "phase_share", "neighbor"), 100 * med(v, "phase_share", "fiber_contacts"),
                      100 * med(v, "phase_share", "wall_contacts"), 100 * med(v, "phase_share", "bonds"),
                      100 * med(v, "phase_share", "integration")))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
