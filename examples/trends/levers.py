#!/usr/bin/python3
"""Levers of the implicit-solvent stage (examples/trends/README.md): does the vertex mass (inertia), the friction
scale (fscale) or a larger time step change the gel that in.gel forms by a given *physical* time?

Every setting runs the same cases (the quick sweep's 16-um box, phi = 0.25, 11 RBCs; eps = 0 and 4.4 kBT; three
replicas with their own packing and noise) up to the same physical time, with the sweep runner
(``--protocol implicit``, resumable: finished runs are skipped).  Compared at equal physical time, as a mean and a
95 % Student-t interval over the replicas:

- the cells' centroid mean-squared displacement (diffusion: the time mapping itself),
- the adhesive contacts, the largest cluster and the face-to-face pairs at eps = 4.4 (compute rbc/clusters and
  rbc/shape in the run: aggregation kinetics),
- <l> of the last frame (gel.pores: the structure),
- the temperature of the cells' internal motion (the integration error of a larger step) and of their rigid
  motion (the kinetic energy of their translation and rotation: high when inertia matters),

and the wall time of each run (time-to-result, on this machine, in this one run).  Writes levers.csv (one row per
run), levers.json (per setting and eps) and levers.png into --out.

    PYTHONPATH=python /usr/bin/python3 examples/trends/levers.py --out runs/levers --lmp build/lmp_rbc
"""

import argparse
import glob
import json
import os
import re
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))

from userrbc import sweep as W                                   # noqa: E402
from userrbc.gel import dumps as D, pores as PO                  # noqa: E402
from userrbc.gel.permeability import read_ave_time_vectors       # noqa: E402
from userrbc.gel.stats import t_interval                         # noqa: E402

#: (name, fscale, dt, vertex mass): the deck's default (mv 1, dt 0.002), lighter vertices (less inertia of the
#: cells' motion, at a time step shortened with sqrt(mv)), the friction scale, a longer step
SETTINGS = [("ref", 1, 0.002, 1.0), ("mv0.25", 1, 0.001, 0.25), ("mv0.05", 1, 0.0005, 0.05),
            ("fscale3", 3, 0.002, 1.0), ("fscale3_mv0.25", 3, 0.001, 0.25), ("dt0.004", 1, 0.004, 1.0)]
TAU_S = 0.2803730522                                             # potentials/rbc_params.in rbc_tau_s


def loop_time(log):
    m = re.findall(r"^Loop time of ([0-9.eE+-]+) on", open(log).read(), re.M)
    return float(m[-1]) if m else float("nan")


def thermo_temp(log):
    """Mean internal temperature (fix rbc/langevin, 1) and rigid-body temperature of the cells (mean of its
    translational and rotational ones, 2 and 3) over the second half of the thermo rows."""
    rows, cols, inside = [], None, False
    for ln in open(log):
        w = ln.split()
        if w[:2] == ["Step", "v_phys_s"]:
            cols, inside = w, True
            continue
        if inside and len(w) == len(cols):
            try:
                rows.append([float(x) for x in w])
                continue
            except ValueError:
                pass
        inside = False
    if not rows:
        return float("nan"), float("nan")
    A = np.array(rows)[len(rows) // 2:]
    return (float(A[:, cols.index("f_lang[1]")].mean()),
            float(0.5 * (A[:, cols.index("f_lang[2]")] + A[:, cols.index("f_lang[3]")]).mean()))


def analyse_run(d):
    cj = json.load(open(os.path.join(d, "case.json")))
    dt_s = cj["numbers"]["dt_s"]
    log = sorted(glob.glob(os.path.join(d, "log.lammps.*")))
    frames, F = D.load_cells(os.path.join(d, "dump.cells.0"), cj["template_mol"])
    C = np.array([f.X.mean(axis=1) for f in frames])              # (frames, cells, 3) centroids
    # unwrapped centroids: follow each cell across periodic boundaries from frame to frame
    L = frames[0].L
    dC = np.diff(C, axis=0)
    dC -= np.round(dC / L) * L
    Cu = np.concatenate([C[:1], C[:1] + np.cumsum(dC, axis=0)])
    msd = np.mean(np.sum((Cu - Cu[0]) ** 2, axis=2), axis=1)
    t_dump = np.array([f.step for f in frames]) * dt_s
    s_cl, v_cl = read_ave_time_vectors(os.path.join(d, "insitu_clusters.dat.0"))
    s_sh, v_sh = read_ave_time_vectors(os.path.join(d, "insitu_shape.dat.0"))
    last = frames[-1]
    pores = PO.summarise([PO.pore_chords(last.X, F, last.L, step=last.step)])
    T_int, T_rig = thermo_temp(log[0])
    return {"eps": cj["eps"], "replica": cj["replica"], "dt_s": dt_s, "wall_s": sum(loop_time(p) for p in log),
            "steps": int(frames[-1].step), "phys_s": frames[-1].step * dt_s, "T_mean": T_int, "T_rigid": T_rig,
            "t_dump": t_dump.tolist(), "msd": msd.tolist(), "t_insitu": (s_cl * dt_s).tolist(),
            "contacts": v_cl[:, 9].tolist(), "largest": v_cl[:, 3].tolist(), "f2f": v_sh[:, 7].tolist(),
            "mean_l": pores["mean_l"], "n_cells": int(C.shape[1])}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="runs/levers")
    p.add_argument("--lmp", default=os.path.join(HERE, "..", "..", "build", "lmp_rbc"))
    p.add_argument("--np", type=int, default=2)
    p.add_argument("--time", type=float, default=12.0, help="physical time of every run (s), default 12")
    p.add_argument("--eps", default="0,4.4")
    p.add_argument("--replicas", type=int, default=3)
    p.add_argument("--points", type=int, default=60, help="in-situ outputs per run")
    p.add_argument("--only", default=None, help="comma-separated setting names")
    a = p.parse_args(argv)
    epss = tuple(float(x) for x in a.eps.split(","))
    settings = [s for s in SETTINGS if a.only is None or s[0] in a.only.split(",")]
    cost = [1.0 / (f * dt) for _, f, dt, _ in settings]               # steps per physical time, relative
    t0 = time.time()
    for k, (name, fscale, dt, mv) in enumerate(settings):
        nsteps = int(round(a.time / (dt * TAU_S * fscale)))
        every = max(1, nsteps // a.points)
        nsteps = every * a.points
        opts = dict(nsteps=nsteps, dt=dt, fscale=fscale, mv=mv, insitu=every, ndump=every * (a.points // 12),
                    nthermo=every, nrestart=every * (a.points // 4))
        cases = W.replicate(W.reduced_cases(epss=epss), a.replicas)
        el = time.time() - t0
        done_cost = sum(cost[:k])
        eta = el / done_cost * (sum(cost) - done_cost) if done_cost > 0 and el > 5 else float("nan")
        sys.stderr.write(f"levers: setting {k + 1}/{len(settings)} {name}: fscale {fscale}, dt {dt}, mv {mv}, "
                         f"{nsteps} steps "
                         f"per run; {el / 60:.1f} min so far, ~{eta / 60:.0f} min left\n")
        r = W.run_sweep(cases, os.path.join(a.out, name), a.lmp, a.np, deck_opts=opts, analyse=False,
                        protocol="implicit")
        bad = [c for c, s in r["status"].items() if s == "FAILED"]
        if bad:
            sys.stderr.write(f"levers: {name}: FAILED runs {', '.join(bad)} (see their log.lammps.*)\n")
            return 1
    rows, summary = [], {}
    for name, fscale, dt, mv in settings:
        for d in sorted(glob.glob(os.path.join(a.out, name, "rbc_*"))):
            if not os.path.exists(os.path.join(d, "done")):
                continue                                          # an unfinished run of another --eps
            with open(os.path.join(d, "case.json")) as fh:
                if not any(abs(json.load(fh)["eps"] - e) < 1e-9 for e in epss):
                    continue
            r = analyse_run(d)
            r.update(setting=name, fscale=fscale, dt=dt, mv=mv)
            rows.append(r)
    for name, fscale, dt, mv in settings:
        for e in epss:
            g = [r for r in rows if r["setting"] == name and abs(r["eps"] - e) < 1e-9]
            if not g:
                continue
            s = {"fscale": fscale, "dt": dt, "mv": mv, "n": len(g)}
            for q in ("wall_s", "phys_s", "T_mean", "T_rigid", "mean_l"):
                s[q] = t_interval([r[q] for r in g])
            for q in ("msd", "contacts", "largest", "f2f"):
                s[q + "_final"] = t_interval([r[q][-1] for r in g])
            s["wall_s_per_phys_s"] = s["wall_s"]["mean"] / s["phys_s"]["mean"]
            summary[f"{name} eps={e:g}"] = s
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "levers.csv"), "w") as fh:
        cols = ["setting", "fscale", "dt", "mv", "eps", "replica", "steps", "phys_s", "wall_s", "T_mean", "T_rigid",
                "mean_l"]
        fh.write(",".join(cols + ["msd_final", "contacts_final", "largest_final", "f2f_final"]) + "\n")
        for r in rows:
            fh.write(",".join(str(r[c]) for c in cols) + "," +
                     ",".join(f"{r[q][-1]:.6g}" for q in ("msd", "contacts", "largest", "f2f")) + "\n")
    with open(os.path.join(a.out, "levers.json"), "w") as fh:
        json.dump({"time_s": a.time, "replicas": a.replicas, "np": a.np, "loadavg_at_analysis": os.getloadavg(),
                   "summary": summary}, fh, indent=1)
    plot(rows, settings, epss, os.path.join(a.out, "levers.png"), a.np)
    w = max(len(k) for k in summary)
    sys.stdout.write(f"{'setting':{w}s}  wall/phys  T_int      T_rigid    <l> (um)       MSD (um^2)     "
                     "contacts   f2f\n")
    for k, s in summary.items():
        f = lambda q: f"{s[q]['mean']:.3g}±{s[q]['half_width']:.2g}"           # noqa: E731
        sys.stdout.write(f"{k:{w}s}  {s['wall_s_per_phys_s']:8.2f}  {f('T_mean'):10s} {f('T_rigid'):10s} "
                         f"{f('mean_l'):14s} "
                         f"{f('msd_final'):14s} {f('contacts_final'):10s} {f('f2f_final')}\n")
    sys.stdout.write(f"wrote {a.out}/levers.csv, levers.json, levers.png\n")
    return 0


def plot(rows, settings, epss, path, nranks):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(2, 2, figsize=(10, 7.5))
    for name, _, _, _ in settings:
        for e, ls in zip(epss, ("--", "-")):
            g = [r for r in rows if r["setting"] == name and abs(r["eps"] - e) < 1e-9]
            if not g:
                continue
            lab = f"{name}, eps={e:g}"
            t = np.array(g[0]["t_dump"])
            n = min(len(r["msd"]) for r in g)
            ax[0, 0].plot(t[:n], np.mean([r["msd"][:n] for r in g], axis=0), ls, label=lab)
            if e > 0:
                ti = np.array(g[0]["t_insitu"])
                m = min(len(r["contacts"]) for r in g)
                ax[0, 1].plot(ti[:m], np.mean([r["contacts"][:m] for r in g], axis=0), ls, label=lab)
                ax[1, 0].plot(ti[:m], np.mean([r["largest"][:m] for r in g], axis=0), ls, label=lab)
    ax[0, 0].set(xlabel="physical time (s)", ylabel="centroid MSD (µm²)", title="diffusion")
    ax[0, 1].set(xlabel="physical time (s)", ylabel="adhesive contacts", title="aggregation, eps = 4.4 kBT")
    ax[1, 0].set(xlabel="physical time (s)", ylabel="largest cluster fraction", title="clusters, eps = 4.4 kBT")
    names = [s[0] for s in settings]
    for j, e in enumerate(epss):
        wall = [np.mean([r["wall_s"] / r["phys_s"] for r in rows if r["setting"] == n and abs(r["eps"] - e) < 1e-9])
                for n in names]
        ax[1, 1].bar(np.arange(len(names)) + 0.4 * j, wall, 0.4, label=f"eps={e:g}")
    ax[1, 1].set_xticks(np.arange(len(names)) + 0.2, names, rotation=30, ha="right")
    ax[1, 1].set(ylabel=f"wall s per physical s ({nranks} rank{'s' if nranks > 1 else ''})", title="time-to-result")
    for a_ in ax.flat:
        a_.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
