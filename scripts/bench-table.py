#!/usr/bin/env python3
"""Prints the criterion results under target/criterion as a Markdown table (median and its
95 % confidence interval), so BENCHMARKS.md holds numbers as measured, not typed.

Usage: cargo bench && python3 scripts/bench-table.py [target/criterion] [filter]
"""
import json
import pathlib
import sys


def fmt(ns: float) -> str:
    if ns >= 1e6:
        return f"{ns / 1e6:.3f} ms"
    if ns >= 1e3:
        return f"{ns / 1e3:.3f} us"
    return f"{ns:.1f} ns"


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "target/criterion")
    needle = sys.argv[2] if len(sys.argv) > 2 else ""
    rows = []
    for est in sorted(root.glob("**/new/estimates.json")):
        bench = est.parent.parent
        meta = bench / "new" / "benchmark.json"
        name = json.loads(meta.read_text())["full_id"] if meta.exists() else str(bench.relative_to(root))
        if needle not in name:
            continue
        m = json.loads(est.read_text())["median"]
        ci = m["confidence_interval"]
        rows.append((name, m["point_estimate"], ci["lower_bound"], ci["upper_bound"]))
    if not rows:
        print(f"no criterion results under {root}", file=sys.stderr)
        return 1
    print("| benchmark | median | 95 % CI |")
    print("|---|---|---|")
    for name, med, lo, hi in rows:
        print(f"| {name} | {fmt(med)} | {fmt(lo)} .. {fmt(hi)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
