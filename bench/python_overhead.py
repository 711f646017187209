#!/usr/bin/env python3
"""The Python module's overhead over the C++ solve pipeline (make bench-python, docs/PYTHON.md).

Times rameno.solve() on the bundled 1400-frame abduction with the defaults (file read, solve,
report, the results converted to numpy arrays, every Site's position per frame) against the same
job run by the C++ pipeline in Google Benchmark (BM_PipelineSolve_ABD, bench/pipeline_bench.cpp),
in interleaved rounds on the same machine, and prints the medians and the overhead per frame.
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import time

import rameno

ROOT = pathlib.Path(__file__).resolve().parents[1]


def cpp_seconds(bench, repetitions):
    out = subprocess.run([bench, "--benchmark_filter=^BM_PipelineSolve_ABD", f"--benchmark_repetitions={repetitions}",
                          "--benchmark_min_time=0.5", "--benchmark_format=json"],
                         capture_output=True, text=True, check=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    return [b["real_time"] / 1000.0 for b in runs]  # ms -> s


def python_seconds(path, repetitions):
    times = []
    for _ in range(repetitions):
        t0 = time.perf_counter()
        s = rameno.solve(path)
        times.append(time.perf_counter() - t0)
    return times, s.angles.shape[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", required=True, help="the rameno_bench executable")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--json", help="write the figures to this file")
    a = ap.parse_args()
    trial = ROOT / "data" / "trials" / "synthetic" / "ABD.tsv"
    python_seconds(trial, 1)  # warm the caches
    cpp, py = [], []
    frames = 0
    for _ in range(a.rounds):
        cpp += cpp_seconds(a.bench, 3)
        t, frames = python_seconds(trial, 5)
        py += t
    c, p = statistics.median(cpp), statistics.median(py)
    overhead = (p - c) / c
    result = {"trial": str(trial.relative_to(ROOT)), "frames": frames, "cpp_seconds_median": c,
              "python_seconds_median": p, "cpp_runs": len(cpp), "python_runs": len(py),
              "overhead_per_frame_us": (p - c) / frames * 1e6, "overhead_fraction": overhead}
    print(f"C++ pipeline  {c * 1000:8.1f} ms  ({frames / c:,.0f} frames/s, median of {len(cpp)})")
    print(f"rameno.solve  {p * 1000:8.1f} ms  ({frames / p:,.0f} frames/s, median of {len(py)})")
    print(f"overhead      {overhead * 100:+8.2f} %  ({result['overhead_per_frame_us']:+.2f} us a frame; target <= 5 %)")
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps(result, indent=2) + "\n")
    return 0 if overhead <= 0.05 else 1


if __name__ == "__main__":
    sys.exit(main())
