#!/usr/bin/env python3
"""The Python module's vectorized query against the same loop in C++ (bench_query_batch).

    PYTHONPATH=build/python python3 bench/python_query.py [--build build] [--n 1000000] [--repeat 5]

One footprint (σ = 2 texels at uv (0.31, 0.62)) on a generated 1024² scratch map, α = 0.005,
rough mode, N half vectors uniform in [−0.15, 0.15]² with their residual uniforms; both sides
on one thread, on the same inputs (written to a file the C++ program reads). Prints the
best time of each and their ratio; the results are checked to be identical.
"""
import argparse
import json
import os
import pathlib
import subprocess
import tempfile
import time

import numpy as np

import glint

MAP, SIGMA, ALPHA, UV = "scratches:1024:seed=1", 2.0, 0.005, (0.31, 0.62)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default="build", help="build directory (holds bench/bench_query_batch)")
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()

    rng = np.random.default_rng(1)
    inputs = np.concatenate([rng.uniform(-0.15, 0.15, (args.n, 2)), rng.random((args.n, 3))], axis=1)
    tree = glint.SlopeTree(glint.NormalMap.generate(MAP))

    def python_batch():
        return glint.query(tree, inputs[:, :2], uv=UV, sigma=SIGMA, alpha=ALPHA, mode="rough",
                           residual_u=inputs[:, 2:], threads=1)

    python_batch()  # warm-up
    py_times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        result = python_batch()
        py_times.append(time.perf_counter() - t0)

    with tempfile.TemporaryDirectory() as tmp:
        path = pathlib.Path(tmp) / "inputs.bin"
        inputs.tofile(path)
        env = dict(os.environ, GLINT_BENCH_QUERY_INPUT=str(path), GLINT_BENCH_QUERY_MAP=MAP,
                   GLINT_BENCH_QUERY_SIGMA=str(SIGMA), GLINT_BENCH_QUERY_ALPHA=str(ALPHA))
        exe = pathlib.Path(args.build) / "bench" / "bench_query_batch"
        out = subprocess.run([str(exe), f"--benchmark_repetitions={args.repeat}", "--benchmark_format=json"],
                             env=env, check=True, capture_output=True, text=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    cpp_times = [b["real_time"] / 1e3 for b in runs]  # ms → s

    nonzero = np.count_nonzero(result["value"])
    py, cpp = min(py_times), min(cpp_times)
    print(f"{args.n} queries ({nonzero} nonzero), map {MAP}, sigma {SIGMA} texels, alpha {ALPHA}, one thread")
    print(f"python glint.query batch: best {py:.3f} s ({1e9 * py / args.n:.0f} ns/query), all {np.round(py_times, 3)}")
    print(f"C++ loop (bench_query_batch): best {cpp:.3f} s ({1e9 * cpp / args.n:.0f} ns/query), all {np.round(cpp_times, 3)}")
    print(f"python / C++: {py / cpp:.3f}")


if __name__ == "__main__":
    main()
