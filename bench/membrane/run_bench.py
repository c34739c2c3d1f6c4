#!/usr/bin/env python3
"""Membrane benchmark: USER-RBC membrane styles vs stock MOLECULE styles on the same 64-cell topology.

usage: run_bench.py --lmp LMP [--np 1] [--steps 2000] [--repeat 3] [--models rbc,stock[,julicher]] [-o results.csv]

Runs in.membrane with "-var model rbc" and "-var model stock" alternately (rbc, stock, rbc, stock, ...)
with the same binary, so slow phases of a shared machine hit both models alike, and reports for each
model the best and median loop time and the per-section times (Bond = bonds + angles + dihedrals,
Modify = fixes, Comm) of the LAMMPS timing breakdown, plus the ratios rbc/stock: of the best times, of
the medians, and the paired ratio (each rbc run against the stock run right after it; the median).
"""
import argparse
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def run(lmp, np_, model, steps, root, mpirun):
    cmd = ([mpirun, "-np", str(np_)] if np_ > 1 else []) + [
        lmp, "-in", os.path.join(HERE, "in.membrane"), "-log", "none",
        "-var", "rbc_root", root, "-var", "model", model, "-var", "steps", str(steps)]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1", OMP_NUM_THREADS="1")
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=HERE)
    text = out.stdout + out.stderr
    if out.returncode != 0 or "ERROR" in text:
        sys.exit(f"run_bench.py: {model} run failed:\n{text[-2000:]}")
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    sections = {}
    for name in ("Bond", "Modify", "Comm", "Neigh", "Output", "Other"):
        s = re.search(rf"^{name}\s*\|\s*([0-9.eE+-]+)\s*\|\s*([0-9.eE+-]+)\s*\|\s*([0-9.eE+-]+)\s*\|", text, re.M)
        if s:
            sections[name] = float(s.group(2))    # average over ranks
    cells = re.search(r"BENCH model \S+ cells (\S+)", text)
    # "x% CPU use with N MPI tasks": the share of the loop time the process really ran, so that
    # loop*x/100 is the loop's CPU time, which other jobs on a shared machine do not inflate
    cpu = re.search(r"^([0-9.]+)% CPU use with", text, re.M)
    loop = float(m.group(1))
    return {"loop": loop, "cpu": loop * (float(cpu.group(1)) / 100.0 if cpu else 1.0), "procs": int(m.group(2)),
            "steps": int(m.group(3)), "atoms": int(m.group(4)), "cells": cells.group(1) if cells else "?",
            "sections": sections}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--root", default=os.path.normpath(os.path.join(HERE, "..", "..")))
    ap.add_argument("--mpirun", default="mpirun")
    ap.add_argument("--models", default="rbc,stock", help="comma-separated: rbc, stock, julicher")
    ap.add_argument("-o", "--output")
    a = ap.parse_args()
    models = a.models.split(",")
    if "rbc" not in models or "stock" not in models:
        sys.exit("run_bench.py: --models must include rbc and stock")

    res = {m: [] for m in models}
    for k in range(a.repeat):
        for model in models:
            r = run(a.lmp, a.np, model, a.steps, a.root, a.mpirun)
            res[model].append(r)
            print(f"  run {k + 1}/{a.repeat} {model:5s}: loop {r['loop']:.3f} s (cpu {r['cpu']:.3f} s)  " +
                  "  ".join(f"{n} {t:.3f}" for n, t in r["sections"].items()), flush=True)

    r0 = res["rbc"][0]
    print(f"\n{r0['cells']} cells, {r0['atoms']} atoms, {r0['steps']} steps, {r0['procs']} MPI rank(s), {a.lmp}")
    print(f"{'':8s} {'best loop/s':>12s} {'median/s':>10s} {'best cpu/s':>11s} {'Bond/s':>8s} {'Modify/s':>9s} "
          f"{'Comm/s':>8s}  us/atom-step")
    best = {}
    for model in models:
        loops = [r["loop"] for r in res[model]]
        b = min(res[model], key=lambda r: r["loop"])
        best[model] = b
        us = 1e6 * b["loop"] / (b["atoms"] * b["steps"])
        bc = min(r["cpu"] for r in res[model])
        print(f"{model:8s} {b['loop']:12.3f} {statistics.median(loops):10.3f} {bc:11.3f} "
              f"{b['sections'].get('Bond', 0):8.3f} "
              f"{b['sections'].get('Modify', 0):9.3f} {b['sections'].get('Comm', 0):8.3f}  {us:.3f}")
    ratio = best["rbc"]["loop"] / best["stock"]["loop"]
    med = statistics.median([r["loop"] for r in res["rbc"]]) / statistics.median([r["loop"] for r in res["stock"]])
    bond_ratio = best["rbc"]["sections"].get("Bond", 0) / max(best["stock"]["sections"].get("Bond", 1e-30), 1e-30)
    cpu_ratio = min(r["cpu"] for r in res["rbc"]) / min(r["cpu"] for r in res["stock"])
    # each rbc run against the stock run right after it, so that both saw the same state of a shared machine
    paired = statistics.median(r["cpu"] / s["cpu"] for r, s in zip(res["rbc"], res["stock"]))
    print(f"\ntime ratio rbc/stock: {ratio:.2f} (best wall), {med:.2f} (median wall), {cpu_ratio:.2f} (best CPU); "
          f"bonded styles alone (Bond section): {bond_ratio:.2f}; target <= 1.2")
    print(f"paired ratio rbc/stock (median over repetitions): cpu {paired:.2f}")
    if "julicher" in models:
        print(f"julicher/stock: {best['julicher']['loop'] / best['stock']['loop']:.2f} (best); "
              f"julicher/rbc: {best['julicher']['loop'] / best['rbc']['loop']:.2f}")
    if a.output:
        with open(a.output, "w") as f:
            f.write("model,run,np,steps,atoms,loop_s,loop_cpu_s," + ",".join(("Bond", "Modify", "Comm")) + "\n")
            for model in models:
                for k, r in enumerate(res[model]):
                    f.write(f"{model},{k + 1},{r['procs']},{r['steps']},{r['atoms']},{r['loop']:.4f},{r['cpu']:.4f}," +
                            ",".join(f"{r['sections'].get(n, 0):.4f}" for n in ("Bond", "Modify", "Comm")) + "\n")


if __name__ == "__main__":
    main()
