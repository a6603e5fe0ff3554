#!/usr/bin/env python3
"""Turns bench_simplex_qp's JSON output into the ratio tables of docs/benchmarks.md.

usage: bench/summarize.py results.json > tables.md
Times are CPU times per solve (Google Benchmark's cpu_time), ratios are within one run.
"""
import json
import re
import sys
from collections import defaultdict

runs = json.load(open(sys.argv[1]))
ctx = runs["context"]
rows = defaultdict(dict)
gaps = defaultdict(dict)
for b in runs["benchmarks"]:
    m = re.match(r"(\w+)/(net|blend)/K=(\d+)/d=(\d+)", b["name"])
    if not m or b.get("error_occurred"):
        continue
    what, kind, k, d = m.group(1), m.group(2), int(m.group(3)), int(m.group(4))
    rows[(kind, d, k)][what] = b["cpu_time"]
    if "max_gap" in b:
        gaps[(kind, d, k)][what] = b["max_gap"]
    if "free/frame" in b and what == "qp_warm_dynamic":
        rows[(kind, d, k)]["free"] = b["free/frame"]
        rows[(kind, d, k)]["changes"] = b["support_changes/frame"]


def ns(x):
    return "-" if x is None else (f"{x:.0f}" if x >= 100 else f"{x:.1f}")


print(f"Machine: {ctx.get('num_cpus')} x {ctx.get('mhz_per_cpu')} MHz, "
      f"load average {', '.join(f'{x:.2f}' for x in ctx.get('load_avg', []))}; "
      f"library build type reported by Google Benchmark: {ctx.get('library_build_type')}.\n")
for kind in ("net", "blend"):
    print(f"\n### `{kind}` sequence\n")
    print("| d | K | free/frame | support changes/frame | warm fixed ns | warm dynamic ns | cold dynamic ns "
          "| FISTA ns | ALGLIB best ns (which) | ALGLIB best / warm | FISTA / warm "
          "| E^T s floor ns | whole step ns | step / floor |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for (knd, d, k) in sorted(rows):
        if knd != kind:
            continue
        r = rows[(knd, d, k)]
        warm = min(x for x in (r.get("qp_warm_fixed"), r.get("qp_warm_dynamic")) if x is not None)
        alg = {n: r[n] for n in ("alglib_bleic_warm", "alglib_dense_aul_warm", "alglib_dense_ipm_warm") if n in r}
        best = min(alg, key=alg.get) if alg else None
        floor = min(x for x in (r.get("floor_Ets_fixed"), r.get("floor_Ets_dynamic")) if x is not None)
        step = min(x for x in (r.get("step_warm_fixed"), r.get("step_warm_dynamic")) if x is not None)
        print(f"| {d} | {k} | {r.get('free', 0):.2f} | {r.get('changes', 0):.2f} | {ns(r.get('qp_warm_fixed'))} "
              f"| {ns(r.get('qp_warm_dynamic'))} | {ns(r.get('qp_cold_dynamic'))} | {ns(r.get('fista_warm'))} "
              f"| {ns(alg.get(best)) if best else '-'} ({best.replace('alglib_', '').replace('_warm', '') if best else 'n/a'}) "
              f"| {alg[best] / warm:.0f}x | {r['fista_warm'] / warm:.1f}x | {ns(floor)} | {ns(step)} | {step / floor:.2f}x |"
              if best else
              f"| {d} | {k} | {r.get('free', 0):.2f} | {r.get('changes', 0):.2f} | {ns(r.get('qp_warm_fixed'))} "
              f"| {ns(r.get('qp_warm_dynamic'))} | {ns(r.get('qp_cold_dynamic'))} | {ns(r.get('fista_warm'))} "
              f"| - | - | {r['fista_warm'] / warm:.1f}x | {ns(floor)} | {ns(step)} | {step / floor:.2f}x |")
    print(f"\nWorst relative duality gap over the {kind} sequence (accuracy each solver reached):\n")
    print("| d | K | SimplexQP | FISTA (tol 1e-12, max 20000 it) | ALGLIB BLEIC | ALGLIB DENSE-AUL | ALGLIB DENSE-IPM |")
    print("|---|---|---|---|---|---|---|")
    for (knd, d, k) in sorted(gaps):
        if knd != kind:
            continue
        g = gaps[(knd, d, k)]
        f = lambda n: f"{g[n]:.1e}" if n in g else "-"
        print(f"| {d} | {k} | {f('qp_warm_dynamic')} | {f('fista_warm')} | {f('alglib_bleic_warm')} "
              f"| {f('alglib_dense_aul_warm')} | {f('alglib_dense_ipm_warm')} |")
