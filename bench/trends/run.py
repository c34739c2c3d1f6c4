#!/usr/bin/python3
"""Time-to-result of the trend campaign's protocols in one run (examples/trends/README.md): the full deck
(examples/sweep/in.suspension: cells in SDPD plasma and cytosol, counter-force sedimentation) against the
implicit stage (examples/trends/in.gel: the cells alone under fix rbc/langevin) on the same packing.

usage: bench/trends/run.py [--lmp LMP] [--np 2] [--box 16] [--phi 0.25] [--eps 4.4] [--nsteps 1000]
                           [--out bench/trends] [--work runs/bench-trends]

Builds the quick sweep's packing twice (with fluid and cytosol, and with none; same seed, so the same
cells), then runs full, implicit, full, implicit (ABAB: the two timings of one deck differ by the machine's
noise) for --nsteps steps each, and for the implicit deck also its levers (vertex mass 0.25 at dt 0.001,
friction scale 3).  Reports ms per step, physical seconds per step, wall seconds per physical second and
the ratio to the full deck.  Run it on an otherwise idle machine (it prints the load average before and
after).  Writes RESULTS.md and results.json into --out."""
import argparse
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TAU_S = 0.2803730522
ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp_rbc"))
ap.add_argument("--np", type=int, default=2)
ap.add_argument("--box", type=float, default=16.0)
ap.add_argument("--phi", type=float, default=0.25)
ap.add_argument("--eps", type=float, default=4.4)
ap.add_argument("--nsteps", type=int, default=1000)
ap.add_argument("--out", default=os.path.join(ROOT, "bench", "trends"))
ap.add_argument("--work", default=os.path.join(ROOT, "runs", "bench-trends"))
a = ap.parse_args()
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1", PYTHONPATH=os.path.join(ROOT, "python"))
py = "/usr/bin/python3"


def build(name, extra):
    d = os.path.join(a.work, name)
    if not os.path.exists(os.path.join(d, "data.suspension")):
        subprocess.run([py, "-m", "userrbc", "suspension", "--box", str(a.box), "--phi", str(a.phi), "--eps",
                        str(a.eps), "--quiet", "-o", d] + extra, check=True, env=env)
    return d


full_dir = build("full", ["--cytosol"])
gel_dir = build("gel", ["--fluid-density", "0"])
runs = [("full", full_dir, "examples/sweep/in.suspension",
         ["-var", "cytosol", "1", "-var", "phi", str(a.phi), "-var", "nrelax", "0"], 0.002, 1),
        ("implicit", gel_dir, "examples/trends/in.gel", [], 0.002, 1),
        ("full", full_dir, "examples/sweep/in.suspension",
         ["-var", "cytosol", "1", "-var", "phi", str(a.phi), "-var", "nrelax", "0"], 0.002, 1),
        ("implicit", gel_dir, "examples/trends/in.gel", [], 0.002, 1),
        ("implicit mv 0.25, dt 0.001", gel_dir, "examples/trends/in.gel",
         ["-var", "mv", "0.25", "-var", "dt", "0.001"], 0.001, 1),
        ("implicit fscale 3", gel_dir, "examples/trends/in.gel", ["-var", "fscale", "3"], 0.002, 3)]
load0 = os.getloadavg()
res = []
t0 = time.time()
for k, (name, d, deck, extra, dt, fscale) in enumerate(runs):
    el = time.time() - t0
    eta = el / k * (len(runs) - k) if k else float("nan")
    print(f"bench/trends: run {k + 1}/{len(runs)} {name}; {el:.0f} s so far, ETA {eta:.0f} s", flush=True)
    log = f"log.bench.{k}"
    cmd = ["mpirun", "-np", str(a.np), os.path.abspath(a.lmp), "-in", os.path.join(ROOT, deck), "-var", "rbc_root",
           ROOT, "-var", "eps", str(a.eps), "-var", "nsteps", str(a.nsteps), "-var", "nthermo", str(a.nsteps),
           "-var", "ndump", str(a.nsteps), "-var", "nrestart", str(10 * a.nsteps), "-log", log,
           "-screen", "none"] + extra
    subprocess.run(cmd, cwd=d, env=env, check=True)
    text = open(os.path.join(d, log)).read()
    m = re.findall(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    t, _, n, natoms = m[-1]
    ms = 1e3 * float(t) / int(n)
    phys = dt * TAU_S * fscale
    res.append({"run": name, "deck": deck, "atoms": int(natoms), "steps": int(n), "ms_per_step": ms,
                "phys_s_per_step": phys, "wall_s_per_phys_s": ms * 1e-3 / phys})
load1 = os.getloadavg()
full = sum(r["wall_s_per_phys_s"] for r in res if r["run"] == "full") / 2
for r in res:
    r["time_to_result_speedup_vs_full"] = full / r["wall_s_per_phys_s"]
os.makedirs(a.out, exist_ok=True)
meta = {"date": time.strftime("%Y-%m-%d %H:%M"), "np": a.np, "box": a.box, "phi": a.phi, "eps": a.eps,
        "nsteps": a.nsteps, "loadavg_before": load0, "loadavg_after": load1, "runs": res}
with open(os.path.join(a.out, "results.json"), "w") as fh:
    json.dump(meta, fh, indent=1)
lines = [f"# Time-to-result of the trend protocols ({meta['date']}, {a.np} MPI ranks)", "",
         f"{a.box:g} µm box, φ = {a.phi}, ε = {a.eps} kBT, {a.nsteps} steps per run; load average before "
         f"{load0[0]:.2f}, after {load1[0]:.2f} (2 cores).", "",
         "| run | atoms | ms/step | physical s/step | wall s per physical s | speed-up vs full |",
         "|---|---|---|---|---|---|"]
for r in res:
    lines.append(f"| {r['run']} | {r['atoms']} | {r['ms_per_step']:.2f} | {r['phys_s_per_step']:.3g} | "
                 f"{r['wall_s_per_phys_s']:.1f} | {r['time_to_result_speedup_vs_full']:.1f} |")
open(os.path.join(a.out, "RESULTS.md"), "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
