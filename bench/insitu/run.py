#!/usr/bin/python3
"""Time the in-situ gel analysis in the suspension deck (bench/insitu/in.insitu_cost) and write its table.

usage: bench/insitu/run.py --data DIR/data.suspension [--lmp LMP] [--np 2] [--eps 4.4] [--phi 0.35]
                           [--ncost 20] [--every 100] [--out bench/insitu]

Runs the deck once (its 100-step production writes the in-situ outputs every --every steps), then 20 steps
without the computes, 20 steps with each compute evaluated at every step, and 20 without again.  The cost of
one evaluation is (T_compute - T_baseline)/ncost (T_baseline the mean of the two baseline runs; their
difference is the noise); the fraction of a step when evaluated every --every steps is cost/(every x step).
Writes RESULTS.md and results.json in --out and prints them."""
import argparse
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--data", required=True)
ap.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp_rbc"))
ap.add_argument("--np", type=int, default=2)
ap.add_argument("--eps", type=float, default=4.4)
ap.add_argument("--phi", type=float, default=0.35)
ap.add_argument("--ncost", type=int, default=20)
ap.add_argument("--every", type=int, default=100)
ap.add_argument("--out", default=os.path.join(ROOT, "bench", "insitu"))
ap.add_argument("--parse-only", action="store_true", help="only read the log of a previous run")
a = ap.parse_args()
work = os.path.dirname(os.path.abspath(a.data))
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
cmd = ["mpirun", "-np", str(a.np), os.path.abspath(a.lmp), "-in", os.path.join(ROOT, "bench", "insitu", "in.insitu_cost"),
       "-var", "rbc_root", ROOT, "-var", "data", os.path.abspath(a.data), "-var", "eps", str(a.eps),
       "-var", "phi", str(a.phi), "-var", "cytosol", "1", "-var", "nrelax", "20", "-var", "nsteps", "100",
       "-var", "insitu", str(a.every), "-var", "insitu_pores", str(a.every), "-var", "ncost", str(a.ncost),
       "-var", "nthermo", "20",
       "-log", "log.insitu_cost"]
t0 = time.time()
p = None if a.parse_only else subprocess.Popen(cmd, cwd=work, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
phase, total_runs, runs_done = "set-up", 8, 0
for line in (p.stdout if p else []):
    if line.startswith("Loop time"):
        runs_done += 1
        el = time.time() - t0
        eta = el / runs_done * (total_runs - runs_done)
        print(f"insitu_cost: {runs_done}/{total_runs} runs ({phase}), {el:.0f} s, ETA {eta:.0f} s", flush=True)
    m = re.match(r"INSITU_COST (\S+)", line)
    if m:
        phase = m.group(1)
if p and p.wait():
    sys.exit(f"LAMMPS failed: see {work}/log.insitu_cost")
log = open(os.path.join(work, "log.insitu_cost")).read()
loops, phase = {}, None
for line in log.splitlines():
    if line.startswith("INSITU_COST "):          # the print's output (its echoed command starts with 'print')
        phase = line.split()[1]
    m = re.match(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", line)
    if m and phase:
        loops[phase] = (float(m.group(1)), int(m.group(3)), int(m.group(4)))
        phase = None
base = 0.5 * (loops["baseline"][0] + loops["baseline_again"][0])
base_lo = min(loops["baseline"][0], loops["baseline_again"][0])
natoms = loops["baseline"][2]
step = base / a.ncost
rows = []
for name in ("rbc/shape", "rbc/clusters", "rbc/structure", "rbc/pores"):
    if name not in loops:          # a log of the deck before compute rbc/pores
        continue
    cost = (loops[name][0] - base) / a.ncost
    hi = (loops[name][0] - base_lo) / a.ncost        # against the faster baseline: an upper bound
    rows.append({"compute": name, "cost_per_evaluation_s": cost, "fraction_every": cost / (a.every * step),
                 "cost_upper_s": hi, "fraction_every_upper": hi / (a.every * base_lo / a.ncost)})
noise = abs(loops["baseline"][0] - loops["baseline_again"][0]) / a.ncost
res = {"date": time.strftime("%Y-%m-%d %H:%M"), "atoms": natoms, "ranks": a.np, "step_s": step,
       "baseline_noise_per_step_s": noise, "every": a.every, "rows": rows,
       "total_fraction_every": sum(r["fraction_every"] for r in rows),
       "load_average": os.getloadavg()[0],
       "outputs": sorted(f for f in os.listdir(work) if f.startswith("insitu_"))}
lines = [f"# In-situ gel analysis: cost in the suspension deck ({res['date']})", "",
         f"{natoms} atoms, {a.np} MPI ranks, step {step:.3f} s (baseline; the two baseline runs differ by "
         f"{noise:.4f} s per step), load average {res['load_average']:.2f} at the end.", "",
         f"| compute | cost per evaluation (s) | fraction of a step, evaluated every {a.every} steps | upper bound "
         "(against the faster baseline) |",
         "|---|---|---|---|"]
for r in rows:
    lines.append(f"| {r['compute']} | {r['cost_per_evaluation_s']:.4f} | {100 * r['fraction_every']:.3f} % | "
                 f"{100 * r['fraction_every_upper']:.3f} % |")
res["total_fraction_every_upper"] = sum(r["fraction_every_upper"] for r in rows)
lines += [f"| all {len(rows)} | {sum(r['cost_per_evaluation_s'] for r in rows):.4f} | "
          f"{100 * res['total_fraction_every']:.3f} % | {100 * res['total_fraction_every_upper']:.3f} % "
          "(target <= 5 %) |", "",
          f"In-situ outputs written by the 100-step production: {', '.join(res['outputs'])}."]
os.makedirs(a.out, exist_ok=True)
open(os.path.join(a.out, "RESULTS.md"), "w").write("\n".join(lines) + "\n")
json.dump(res, open(os.path.join(a.out, "results.json"), "w"), indent=1)
print("\n".join(lines))
