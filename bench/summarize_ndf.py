#!/usr/bin/env python3
"""Turns bench_ndf_query's JSON output (--benchmark_out=F --benchmark_out_format=json,
with --benchmark_repetitions) into the README's Markdown tables and ratios.

    python3 bench/summarize_ndf.py /tmp/bench_ndf.json
"""
import json
import sys

MODES = {0: "rough", 1: "conservative", 2: "smooth", 3: "brute"}


def main(path):
    data = json.load(open(path))
    med = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") != "median" or not b["name"].startswith("BM_NdfQuery/"):
            continue
        args = dict(kv.split(":") for kv in b["run_name"].split("/")[1:] if ":" in kv and not kv.startswith("min_time"))
        key = (int(args["map"]), int(args["texels"]), int(args["alpha_milli"]), MODES[int(args["mode"])])
        med[key] = b
    us = lambda k: med[k]["real_time"] / 1000.0 if k in med else float("nan")
    print("| map | footprint | α | rough µs (nodes/tris) | conservative µs (nodes/tris) | smooth µs (nodes/tris) | brute µs (tris) |")
    print("|---|---|---|---|---|---|---|")
    for size in (1024, 4096, 8192):
        for texels in (16, 256, 4096):
            for am in (0, 1, 10, 50):
                cells = []
                for mode in ("rough", "conservative", "smooth", "brute"):
                    k = (size, texels, am, mode)
                    if k not in med:
                        cells.append("—")
                        continue
                    b = med[k]
                    if mode == "brute":
                        cells.append(f"{us(k):.1f} ({b['tris_integrated']:.0f})")
                    else:
                        cells.append(f"{us(k):.2f} ({b['nodes']:.0f}/{b['tris_integrated']:.1f})")
                print(f"| {size // 1024}k | {texels} | {am / 1000:g} | " + " | ".join(cells) + " |")
    print()
    print("Ratios (medians of one run):")
    for size in (8192,):
        for texels in (16, 256, 4096):
            r = []
            for am in (1, 10):
                r.append(f"α={am / 1000:g}: brute/rough {us((size, texels, am, 'brute')) / us((size, texels, am, 'rough')):.1f}×, "
                         f"conservative/rough {us((size, texels, am, 'conservative')) / us((size, texels, am, 'rough')):.2f}×")
            r.append(f"α=0: brute/smooth {us((size, texels, 0, 'brute')) / us((size, texels, 0, 'smooth')):.1f}×, "
                     f"rough(α=0.001)/smooth {us((size, texels, 1, 'rough')) / us((size, texels, 0, 'smooth')):.2f}×")
            print(f"- {size // 1024}k map, {texels}-texel footprint: " + "; ".join(r))
    for b in data["benchmarks"]:
        if b.get("aggregate_name") == "median" and b["name"].startswith(("BM_TreeBuild", "BM_FootprintKernel")):
            extra = ""
            if "tree_MiB" in b:
                extra = f" tree {b['tree_MiB']:.1f} MiB = {b['overhead_pct']:.2f}% of the {b['map_MiB']:.0f} MiB slope map"
            print(f"- {b['run_name']}: {b['real_time']:.3g} {b['time_unit']}{extra}")


if __name__ == "__main__":
    main(sys.argv[1])
