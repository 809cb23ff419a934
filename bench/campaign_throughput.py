#!/usr/bin/python3
"""Throughput of the campaign driver with 1 and 2 Dask workers (docs/campaign.md).

    PYTHONPATH=build/python /usr/bin/python3 bench/campaign_throughput.py [--cases N] [--out DIR]

Runs the same matrix (N OLAF connections: the followable sea, N seeds, ideal joints) on an
embedded LocalCluster of 1 then 2 workers, each in a fresh folder, and prints the cases per
minute of each (cluster start included) and their ratio. Not a test: a measurement, for
docs/results.md.
"""
import argparse
import os
import sys
import tempfile
import time

from openmla.campaign import run_campaign

MATRIX = """\
name: throughput
arms:
  olaf:
    base: olaf-sine
    scale: 4
    overrides: {{duration_s: 150}}
sea: {{period_kind: t1, vessels: parametric}}
axes:
  hs_m: [0.15]
  period_s: [9]
  heading_deg: [90]
  arm: [olaf]
  planner: [predictive]
  reference: [oracle]
  joints: [ideal]
  seeds: [{seeds}]
"""


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=16, help="cases per run (default 16)")
    parser.add_argument("--out", help="folder for the campaign folders (default: a temporary one)")
    args = parser.parse_args()
    if not 2 <= args.cases <= 10000:
        parser.error(f"--cases {args.cases}: expected 2 to 10000")
    root = args.out or tempfile.mkdtemp(prefix="mla-campaign-bench-")
    matrix = os.path.join(root, "matrix.yaml")
    os.makedirs(root, exist_ok=True)
    with open(matrix, "w") as f:
        f.write(MATRIX.format(seeds=", ".join(str(s) for s in range(1, args.cases + 1))))
    rates = {}
    for workers in (1, 2):
        out = os.path.join(root, f"workers{workers}")
        if os.path.exists(os.path.join(out, "results.jsonl")):
            os.remove(os.path.join(out, "results.jsonl"))
        start = time.perf_counter()
        counts = run_campaign(matrix, out, workers=workers, stream=open(os.devnull, "w"))
        elapsed = time.perf_counter() - start
        if counts["done"] != args.cases or counts["failed"]:
            sys.exit(f"{workers} worker(s): {counts}")
        rates[workers] = 60.0 * args.cases / elapsed
        print(f"{workers} worker(s): {args.cases} cases in {elapsed:.1f} s, "
              f"{rates[workers]:.2f} cases/min", flush=True)
    print(f"speed-up 2 workers / 1 worker: {rates[2] / rates[1]:.2f}")


if __name__ == "__main__":
    main()
