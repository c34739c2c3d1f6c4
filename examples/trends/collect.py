#!/usr/bin/env python3
"""Collect a finished trend campaign (run_campaign.sh) into a directory to commit, and draw its figures.

    /usr/bin/python3 examples/trends/collect.py runs/trends examples/trends/campaign [--log campaign.log]

Copies (never restarts, dumps or data files):
  gel/ and flow/   each report's table.csv, replicas.csv, trends.csv, table.json and figures
  logs/gel|flow/   every case's LAMMPS log (<case>.log) and case.json (<case>.json)
  claims.md/csv, structure.csv (the esr predict table)
and draws
  trends.png       k(eps), <l>(eps) flowing and static, p_phi(eps), <l>(eps) of RBCs/rigid/spheres, k against
                   <l>^2 with the fit, the paired changes from eps = 0 (95 % intervals over replicas)
  snapshots.png    replica 0 of every eps at phi = 0.25 (end of stage 2), cells coloured by cluster
  esr.png          esr predict at 74, 147 and 295 mg/dl from structure.csv beside the paper's fitted h(t)
  MANIFEST.md      date, machine, commit, wall time and core-hours (from the campaign log), what is where, and
                   which points have settled (issue 18's drift criterion: table.csv <q>_settled)

A campaign run in parts (examples/trends/README.md, *A campaign in parts*): each part is its own OUT, collected
into the same DEST with ``--part NAME``; its report rows are merged with those of the parts collected before (a
row of the same group, ε and replica is replaced), the reports' ε figures are drawn again, and the claim table
and structure.csv are made from the merged reports once stage 2 is there.  parts.json records every part.
"""
import argparse
import csv
import datetime
import glob
import json
import os
import platform
import re
import shutil
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))

REPORT_FILES = ("table.csv", "replicas.csv", "trends.csv", "table.json")


def read_rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def read_rows_commented(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(ln for ln in fh if not ln.lstrip().startswith("#")))


def num(r, k):
    try:
        return float(r.get(k, "nan"))
    except (TypeError, ValueError):
        return float("nan")


def in_group(r, group):
    """group 'kind phi=X': the flowing (non-static) rows of that kind at phi X (report names write 0.2 as 0.20)."""
    kind, phi = group.split(" phi=")
    return (r.get("kind") == kind and abs(num(r, "phi") - float(phi)) < 1e-9
            and str(r.get("static", "")).lower() not in ("1", "true"))


def same_group(name, group):
    """A report's group name ('rbc phi=0.20', 'rbc phi=0.25 static') is the flowing group 'kind phi=X'."""
    w = name.split()
    return len(w) == 2 and w[1].startswith("phi=") and in_group({"kind": w[0], "phi": w[1][4:]}, group)


def series(rows, group, y):
    rr = sorted((r for r in rows if in_group(r, group)), key=lambda r: num(r, "eps"))
    return (np.array([num(r, "eps") for r in rr]), np.array([num(r, y) for r in rr]),
            np.array([num(r, y + "_ci95") for r in rr]))


#: the keys of a report's rows: a row of the new part replaces the row of an earlier part with the same key
ROW_KEYS = {"table.csv": ("group", "eps"), "replicas.csv": ("group", "eps", "replica"),
            "trends.csv": ("group", "quantity", "eps_from", "eps_to"), "timing.csv": ("stage", "case")}


def _key(r, cols):
    return tuple(f"{float(r[c]):g}" if c in ("eps", "eps_from", "eps_to") else str(r[c]) for c in cols)


def merge_rows(old, new, cols):
    """``old`` rows with those that ``new`` has (same key) replaced, then ``new``'s other rows."""
    nk = {_key(r, cols) for r in new}
    return [r for r in old if _key(r, cols) not in nk] + list(new)


def merge_csv(path, new_rows, cols):
    old, names = [], []
    if os.path.exists(path):
        with open(path, newline="") as fh:
            rd = csv.DictReader(fh)
            old, names = list(rd), list(rd.fieldnames or [])
    rows = merge_rows(old, new_rows, cols)
    for r in new_rows:
        names += [k for k in r if k not in names]
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=names, restval="")
        w.writeheader()
        w.writerows(rows)
    return rows


def merge_report(src, d):
    """Merge the report ``src`` into the collected report ``d`` (a campaign collected in parts: examples/trends/
    README.md, *A campaign in parts*): rows by ROW_KEYS, table.json's rows, replicas, paired trends and fits, the
    pore-size figures per group; the report's ε figures are then drawn again from the merged rows."""
    from userrbc.gel import plots
    for f, cols in ROW_KEYS.items():
        if f != "timing.csv" and os.path.exists(os.path.join(src, f)):
            merge_csv(os.path.join(d, f), read_rows(os.path.join(src, f)), cols)
    new = json.load(open(os.path.join(src, "table.json")))
    tj = os.path.join(d, "table.json")
    old = json.load(open(tj)) if os.path.exists(tj) else {}
    out = dict(new)
    out["rows"] = merge_rows(old.get("rows", []), new.get("rows", []), ROW_KEYS["table.csv"])
    out["replicas"] = merge_rows(old.get("replicas", []), new.get("replicas", []), ROW_KEYS["replicas.csv"])
    out["trends_paired_by_replica"] = merge_rows(old.get("trends_paired_by_replica", []),
                                                 new.get("trends_paired_by_replica", []), ROW_KEYS["trends.csv"])
    out["fits_k_A_plus_B_l2"] = {**old.get("fits_k_A_plus_B_l2", {}), **new.get("fits_k_A_plus_B_l2", {})}
    with open(tj, "w") as fh:
        json.dump(out, fh, indent=1)
    for png in glob.glob(os.path.join(src, "pores_*.png")):
        shutil.copy2(png, d)
    rows = sorted(out["rows"], key=lambda r: (r["group"], r["eps"]))
    plots.sweep_plots(rows, d, fits=out["fits_k_A_plus_B_l2"])


def copy_reports(out, dest, part=None):
    """Copy the reports of ``out`` (and every case's log and case.json) to ``dest``.  ``part``: ``out`` is one
    part of a campaign run in parts; its reports are merged into what ``dest`` holds (merge_report), and a part
    may lack stage 2."""
    for stage in ("gel", "flow"):
        src = os.path.join(out, stage, "report")
        if not os.path.isdir(src):
            if part and stage == "flow" and not glob.glob(os.path.join(out, "flow", "*", "case.json")):
                continue                                       # a part of stage-1 cases only
            raise SystemExit(f"collect: {src} missing: the campaign has not finished")
        d = os.path.join(dest, stage)
        os.makedirs(d, exist_ok=True)
        if part:
            merge_report(src, d)
        else:
            for f in REPORT_FILES + tuple(os.path.basename(p) for p in glob.glob(os.path.join(src, "*.png"))):
                if os.path.exists(os.path.join(src, f)):
                    shutil.copy2(os.path.join(src, f), d)
        logs = os.path.join(dest, "logs", stage)
        os.makedirs(logs, exist_ok=True)
        for case in sorted(glob.glob(os.path.join(out, stage, "*", "case.json"))):
            cdir = os.path.dirname(case)
            name = os.path.basename(cdir)
            shutil.copy2(case, os.path.join(logs, name + ".json"))
            for lg in sorted(glob.glob(os.path.join(cdir, "log.lammps*"))):
                suffix = lg.rsplit("log.lammps", 1)[1]
                shutil.copy2(lg, os.path.join(logs, name + (suffix if suffix not in ("", ".0") else "") + ".log"))
    if part:
        derived(dest)
    else:
        for f in ("claims.md", "claims.csv", "structure.csv"):
            if os.path.exists(os.path.join(out, f)):
                shutil.copy2(os.path.join(out, f), dest)


def derived(dest):
    """The claim table and the esr predict table from the collected (merged) reports, as run_campaign.sh makes
    them from its own (campaign_args.sh CLAIMS_ARGS); nothing while stage 2 is missing."""
    flow, gel = os.path.join(dest, "flow"), os.path.join(dest, "gel")
    if not (os.path.exists(os.path.join(flow, "replicas.csv")) and os.path.exists(os.path.join(gel, "replicas.csv"))):
        return False
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "python"))
    for cmd in (["-m", "userrbc", "gel", "claims", flow, "--static", gel, "--also", gel, "-o", dest],
                ["-m", "userrbc.esr", "table", flow, "-o", os.path.join(dest, "structure.csv"),
                 "--note", f"trend campaign collected in parts in {dest}"]):
        r = subprocess.run([sys.executable] + cmd, env=env, capture_output=True, text=True)
        if r.returncode:
            raise SystemExit(f"collect: {' '.join(cmd)} failed:\n{r.stderr}")
    return True


def trends_figure(dest, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    gel = read_rows(os.path.join(dest, "gel", "table.csv"))
    flow = read_rows(os.path.join(dest, "flow", "table.csv"))
    fits = json.load(open(os.path.join(dest, "flow", "table.json"))).get("fits_k_A_plus_B_l2", {})
    fig, axs = plt.subplots(2, 3, figsize=(13, 7.5))

    def eb(ax, rows, group, y, label, **kw):
        e, v, c = series(rows, group, y)
        if e.size:
            ax.errorbar(e, v, yerr=np.where(np.isfinite(c), c, 0), marker="o", capsize=3, label=label, **kw)

    ax = axs[0, 0]
    for phi in ("0.25", "0.35"):
        eb(ax, flow, f"rbc phi={phi}", "k", f"φ = {phi}")
    ax.set(xlabel="ε (kBT)", ylabel="permeability k (µm²)", title="(a) k(ε), stage 2")
    ax = axs[0, 1]
    for n, phi in enumerate(("0.25", "0.35")):
        eb(ax, flow, f"rbc phi={phi}", "mean_l", f"φ = {phi}, flowing", color=f"C{n}")
        eb(ax, gel, f"rbc phi={phi}", "mean_l", f"φ = {phi}, static (stage 1)", color=f"C{n}", ls="--", mfc="w")
    ax.set(xlabel="ε (kBT)", ylabel="⟨l⟩ (µm)", title="(b) mean pore size")
    ax = axs[0, 2]
    for phi in ("0.2", "0.25", "0.35"):
        eb(ax, gel, f"rbc phi={phi}", "p_phi", f"φ = {phi}")
    ax.set(xlabel="ε (kBT)", ylabel="p_φ", title="(c) percolation probability, stage 1", ylim=(-0.05, 1.05))
    ax = axs[1, 0]
    for g, lab in (("rbc phi=0.25", "RBC"), ("rigid phi=0.25", "rigid RBC (10× moduli)"),
                   ("sphere phi=0.25", "spheres")):
        eb(ax, gel, g, "mean_l", lab)
    ax.set(xlabel="ε (kBT)", ylabel="⟨l⟩ (µm)", title="(d) φ = 0.25, stage 1 (no flow)")
    ax = axs[1, 1]
    for n, phi in enumerate(("0.25", "0.35")):
        g = f"rbc phi={phi}"
        rr = [r for r in flow if in_group(r, g)]
        if not rr:
            continue                                   # a campaign collected in parts: this φ not yet in
        l = np.array([num(r, "mean_l") for r in rr])
        k = np.array([num(r, "k") for r in rr])
        ax.errorbar(l ** 2, k, xerr=2 * l * np.array([num(r, "mean_l_ci95") for r in rr]),
                    yerr=np.array([num(r, "k_ci95") for r in rr]), fmt="o", capsize=3, color=f"C{n}",
                    label=f"φ = {phi}")
        f = next((v for k, v in fits.items() if k.startswith("rbc phi=") and abs(float(k[8:]) - float(phi)) < 1e-9),
                 {})
        if isinstance(f.get("B"), (int, float)) and np.isfinite(f["B"]):
            x = np.linspace(0, 1.1 * np.nanmax(l ** 2), 50)
            ax.plot(x, f["A"] + f["B"] * x, "--", color=f"C{n}",
                    label=f"k = {f['A']:.2g} + ({f['B']:.2g} ± {f['B_err']:.1g}, 1σ) ⟨l⟩²")
    ax.set(xlabel="⟨l⟩² (µm²)", ylabel="k (µm²)", title="(e) k against ⟨l⟩²")
    ax = axs[1, 2]
    trends = read_rows(os.path.join(dest, "flow", "trends.csv"))
    for n, q in enumerate(("k", "mean_l")):
        for m, phi in enumerate(("0.25", "0.35")):
            rr = [r for r in trends if same_group(r["group"], f"rbc phi={phi}") and r["quantity"] == q
                  and num(r, "eps_from") == 0.0]
            rr.sort(key=lambda r: num(r, "eps_to"))
            if not rr:
                continue
            x = np.array([num(r, "eps_to") for r in rr]) + 0.08 * (2 * n + m - 1.5)
            ax.errorbar(x, [num(r, "diff") for r in rr], yerr=[num(r, "ci95") for r in rr], fmt="os"[n],
                        capsize=3, color=f"C{m}", mfc="w" if n else None,
                        label=f"Δ{'k (µm²)' if q == 'k' else '⟨l⟩ (µm)'}, φ = {phi}")
    ax.axhline(0, color="gray", lw=0.6)
    ax.set(xlabel="ε (kBT)", ylabel="change from ε = 0, paired by replica",
           title="(f) paired changes (95 % intervals)")
    for a in axs.flat:
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def snapshots_figure(out, path, group_prefix="rbc_phi0.25_eps"):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    pics = []
    for d in sorted(glob.glob(os.path.join(out, "flow", group_prefix + "*"))):
        name = os.path.basename(d)
        m = re.fullmatch(re.escape(group_prefix) + r"([0-9.]+)", name)   # replica 0 only
        png = os.path.join(d, "analysis", "snapshot_clusters.png")
        if m and os.path.exists(png):
            pics.append((float(m.group(1)), png))
    pics.sort()
    if not pics:
        return None
    fig, axs = plt.subplots(1, len(pics), figsize=(3.6 * len(pics), 3.8))
    for ax, (e, png) in zip(np.atleast_1d(axs), pics):
        ax.imshow(plt.imread(png))
        ax.set_title(f"ε = {e:g} kBT", fontsize=10)
        ax.axis("off")
    fig.suptitle("φ = 0.25, replica 0, end of stage 2: a 10 µm slab seen along z, cells coloured by cluster",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def esr_figure(dest, path):
    from userrbc.esr.predict import Predictor, read_structure_table
    from userrbc.esr.model import PhysicalParams
    from userrbc.esr.plotting import plot_predictions
    phys = PhysicalParams()
    st = os.path.join(dest, "structure.csv")
    phis = sorted({num(r, "phi") for r in read_rows_commented(st)})
    phi = min(phis, key=lambda x: abs(x - phys.phi0))            # closest to the cuvette's hematocrit
    table = read_structure_table(st, kind="k", phi=phi)
    table.source = f"this campaign, k at φ = {phi:g} (structure.csv)"
    pred = Predictor(table=table, phys=phys)
    preds = [pred.predict(f) for f in (74.0, 147.0, 295.0)]
    plot_predictions(preds, path, paper=phys, title=f"structure: {table.source}\n{pred.calibration}")
    rows = [{k: v for k, v in p.items() if k not in ("t_s", "h_mm")} for p in preds]
    with open(os.path.splitext(path)[0] + ".csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return path, rows, pred.describe()


LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def timings(out, path, part=None):
    """Every case's LAMMPS loop times (all segments): timing.csv and the totals per stage.  ``part``: the rows
    are merged into the ``path`` of earlier parts (a column names each row's part) and the totals are over all."""
    rows = []
    for stage in ("gel", "flow"):
        for cdir in sorted(glob.glob(os.path.join(out, stage, "*", ""))):
            wall = core = steps = atoms = 0
            for lg in sorted(glob.glob(os.path.join(cdir, "log.lammps*"))):
                for m in LOOP.finditer(open(lg, errors="replace").read()):
                    t, n, st, at = float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))
                    wall, core, steps, atoms = wall + t, core + t * n, steps + st, max(atoms, at)
            if steps:
                rows.append({"stage": stage, "case": os.path.basename(os.path.dirname(cdir)), "atoms": atoms,
                             "steps": steps, "wall_s": round(wall, 2), "core_s": round(core, 2),
                             "core_s_per_atom_step": f"{core / (steps * atoms):.3g}"})
    cols = ["stage", "case", "atoms", "steps", "wall_s", "core_s", "core_s_per_atom_step"]
    if part:
        for r in rows:
            r["part"] = part
        rows = merge_csv(path, rows, ROW_KEYS["timing.csv"])
    else:
        with open(path, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=cols)
            w.writeheader()
            w.writerows(rows)
    return {st: (sum(float(r["wall_s"]) for r in rows if r["stage"] == st),
                 sum(float(r["core_s"]) for r in rows if r["stage"] == st),
                 sum(1 for r in rows if r["stage"] == st)) for st in ("gel", "flow")}


def wall_time(log):
    if not log or not os.path.exists(log):
        return None
    m = re.findall(r"run_campaign: finished in (\d+) s", open(log, errors="replace").read())
    return int(m[-1]) if m else None


def stationarity(dest):
    """Lines for MANIFEST.md: per stage and quantity, how many points have settled (the drift over the last
    third of the run within the 95 % replica interval: table.csv <q>_settled), and the ones that have not."""
    out = []
    for st, qs in (("gel", ("mean_l", "p_phi")), ("flow", ("mean_l", "p_phi", "k"))):
        if not os.path.exists(os.path.join(dest, st, "table.csv")):
            continue                                    # a campaign collected in parts, stage 2 still missing
        rows = read_rows(os.path.join(dest, st, "table.csv"))
        if not rows or "k_settled" not in rows[0]:
            continue
        for q in qs:
            flags = [r.get(q + "_settled", "") for r in rows]
            no = [f"{r['group']} ε {float(r['eps']):g} ({float(r[q + '_drift3']):+.3g} against ±"
                  f"{float(r[q + '_ci95']):.2g})" for r in rows if r.get(q + "_settled") == "no"]
            out.append(f"- stage {'1' if st == 'gel' else '2'}, {q}: settled in {flags.count('yes')} of "
                       f"{len(flags)} points" + (f", unknown in {flags.count('')}" if flags.count("") else "")
                       + (f"; not in {', '.join(no)}" if no else ""))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", help="the campaign directory (run_campaign.sh OUT)")
    ap.add_argument("dest", help="where to collect (e.g. examples/trends/campaign)")
    ap.add_argument("--log", help="run_campaign.sh's output (for the wall time)")
    ap.add_argument("--np", type=int, default=2, help="ranks the campaign ran on (core-hours)")
    ap.add_argument("--wall-s", type=float, help="the campaign's wall time in s (default: from --log)")
    ap.add_argument("--machine-note", default="", help="a line on the machine's state (idle, contended, ...)")
    ap.add_argument("--part", help="OUT is one part of a campaign run in parts (README, *A campaign in parts*): "
                                   "merge it into what DEST holds under this name; re-collecting a part replaces it")
    a = ap.parse_args(argv)
    if a.part is not None and not re.fullmatch(r"[A-Za-z0-9_.-]+", a.part):
        raise SystemExit(f"collect: --part {a.part!r}: letters, digits, '_', '.' and '-' only")
    os.makedirs(a.dest, exist_ok=True)
    copy_reports(a.out, a.dest, part=a.part)
    complete = os.path.exists(os.path.join(a.dest, "flow", "table.csv"))
    made = []
    if complete:
        made.append(trends_figure(a.dest, os.path.join(a.dest, "trends.png")))
    made.append(snapshots_figure(a.out, os.path.join(a.dest, "snapshots.png")))
    esr_rows, assumptions = [], None
    if complete:
        _, esr_rows, assumptions = esr_figure(a.dest, os.path.join(a.dest, "esr.png"))
        made.append(os.path.join(a.dest, "esr.png"))
    tot = timings(a.out, os.path.join(a.dest, "timing.csv"), part=a.part)
    wall = a.wall_s or wall_time(a.log)
    log_dest = os.path.join(a.dest, f"campaign_{a.part}.log" if a.part else "campaign.log")
    if a.log and not (os.path.exists(log_dest) and os.path.samefile(a.log, log_dest)):
        shutil.copy2(a.log, log_dest)
    rev = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True,
                         text=True).stdout.strip()
    cpu = next((ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo") if ln.startswith("model name")), "?")
    machine = f"{platform.node()}, {os.cpu_count()} cores ({cpu}), {platform.platform()}"
    parts = {}
    if a.part:
        pj = os.path.join(a.dest, "parts.json")
        parts = json.load(open(pj)) if os.path.exists(pj) else {}
        parts[a.part] = {"out": a.out, "date": str(datetime.date.today()), "commit": rev, "machine": machine,
                         "machine_note": a.machine_note, "wall_s": wall, "np": a.np,
                         "cases": sorted(f"{st}/{os.path.basename(os.path.dirname(c))}" for st in ("gel", "flow")
                                         for c in glob.glob(os.path.join(a.out, st, "*", "case.json")))}
        with open(pj, "w") as fh:
            json.dump(parts, fh, indent=1)
    with open(os.path.join(a.dest, "MANIFEST.md"), "w") as fh:
        fh.write("# Trend campaign outputs\n\n")
        if parts:
            fh.write(f"Collected in {len(parts)} part(s) (`parts.json`; README, *A campaign in parts*)"
                     + ("" if complete else "; **stage 2 not collected yet: no claim table, k or figures**")
                     + ":\n")
            for name, pt in parts.items():
                w_s = pt.get("wall_s")
                fh.write(f"- part `{name}`: {len(pt['cases'])} runs, collected {pt['date']} from `{pt['out']}` at "
                         f"commit {pt['commit']}"
                         + (f", wall time {w_s:.0f} s ({w_s / 3600:.2f} h, {w_s * pt['np'] / 3600:.2f} core-hours "
                            f"on {pt['np']} ranks)" if w_s else "")
                         + f". Machine: {pt['machine']}. {pt['machine_note']}\n")
            ws = [pt["wall_s"] for pt in parts.values() if pt.get("wall_s")]
            if len(ws) == len(parts):
                fh.write(f"Wall time of all parts {sum(ws):.0f} s ({sum(ws) / 3600:.2f} h).\n")
        else:
            fh.write(f"Collected {datetime.date.today()} from `{a.out}` at commit {rev}.\n"
                     f"Machine: {machine}. {a.machine_note}\n")
            if wall:
                fh.write(f"Wall time {wall:.0f} s ({wall / 3600:.2f} h) on {a.np} ranks: "
                         f"{wall * a.np / 3600:.2f} core-hours.\n")
        for st, (w_s, c_s, n) in tot.items():
            if not n:
                continue
            fh.write(f"LAMMPS loop time, stage {'1 (gels)' if st == 'gel' else '2 (k runs)'}: {n} runs, "
                     f"{w_s / 60:.1f} min wall, {c_s / 3600:.2f} core-hours (`timing.csv`: per case).\n")
        fh.write("\n- `trends.png`, `snapshots.png`, `esr.png` (+ `esr.csv`): the figures (collect.py)\n"
                 "- `claims.md`, `claims.csv`: the paper's claims, point by point (`gel claims`)\n"
                 "- `gel/`, `flow/`: the reports of stage 1 and stage 2 (table, replicas, paired trends, figures)\n"
                 "- `structure.csv`: k and ⟨l⟩ against ε, the default table of `esr predict`\n"
                 "- `logs/`: every case's LAMMPS log and case.json; `campaign"
                 + ("_<part>" if parts else "") + ".log`: the runner's progress\n"
                 "- `timing.csv`: every case's atoms, steps, wall and core seconds (LAMMPS loop times)\n")
        if assumptions:
            fh.write(f"\nESR prediction assumptions: {json.dumps(assumptions['gamma_calibration'])}\n")
        for r in esr_rows:
            fh.write(f"- {r['fibrinogen_mgdl']:g} mg/dl: ε = {r['eps_kbt']:.2f} kBT, γ = {r['gamma']:.3g}, "
                     f"ESR(1 h) = {r['westergren_1h_mm']:.1f} mm/h\n")
        st = stationarity(a.dest)
        if st:
            fh.write("\nSettled (the change over the last third of the run within the point's 95 % replica "
                     "interval; `<q>_settled` in the tables):\n" + "\n".join(st) + "\n")
    for p in made:
        if p:
            print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
