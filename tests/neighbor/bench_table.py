#!/usr/bin/python3
"""Markdown table of bench_neighbor medians (docs/performance.md, Neighbor search).

Usage: bench_neighbor --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
         --benchmark_out=neighbor.json --benchmark_out_format=json
       tests/neighbor/bench_table.py neighbor.json
"""
import json
import sys

data = json.load(open(sys.argv[1]))
print(f"date {data['context']['date']}, load average {data['context'].get('load_avg')}")
print("| fibers | elements | threads | real ns/el | CPU ns/el (main thread) "
      "| box tests/el | distance tests/el | pairs/el | el/cell |")
print("|---|---|---|---|---|---|---|---|---|")
for b in data["benchmarks"]:
    if b.get("aggregate_name") != "median" or not b["name"].startswith("BM_Build"):
        continue
    _, fibers, threads = b["run_name"].split("/")[:3]
    n = b["elements"]
    scale = 1e3 if b["time_unit"] == "us" else 1.0  # to ns
    print(f"| {fibers} | {n:.0f} | {threads} | {b['real_time'] * scale / n:.0f} "
          f"| {b['cpu_time'] * scale / n:.0f} | {b['box_tests_per_el']:.1f} "
          f"| {b['dist_tests_per_el']:.2f} | {b['pairs_per_el']:.2f} | {b['el_per_cell']:.2f} |")
for b in data["benchmarks"]:
    if b.get("aggregate_name") == "median" and b["name"].startswith("BM_NeedsRebuild"):
        print(f"needs_rebuild {b['run_name']}: {b['sec_per_node'] * 1e9:.2f} ns per node (real)")
