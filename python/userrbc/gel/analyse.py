"""One-stop analysis of a finished run directory and of a whole sweep.

A run (case) directory, as written by :mod:`userrbc.sweep` (doc/gel-analysis.md)::

    case.json          case parameters and particle numbers (kind, phi, eps, box, N_v, N_f, forces, eta, ...)
    dump.cells*        dump custom ... id mol type xu yu zu   (membrane vertices)
    sed.dat*           fix ave/time: TimeStep v_vrbc v_vfl    (mean z velocities)
    img.*.png|jpg      optional dump image frames

:func:`analyse_case` writes ``analysis/analysis.json`` (pores, percolation, shape, structure, permeability),
``analysis/chords.csv`` and the per-run pictures (slab snapshot, slice with chords, pore-size histogram, movie
when image frames exist).  :func:`sweep_report` collects the analyses of every case of a sweep into
``report/table.csv`` / ``report/table.json``, fits k = A + B⟨l⟩² per group, and draws the sweep figures.
"""

from __future__ import annotations

import csv
import glob
import json
import os
import time

import numpy as np

from ..progress import Progress
from . import contact as C
from . import dumps as D
from . import percolation as P
from . import permeability as K
from . import pores as PO
from . import shape as SH
from . import structure as ST

__all__ = ["analyse_case", "sweep_report", "load_case", "case_files", "combine_replicas", "fit_groups"]


def _json_default(o):
    if isinstance(o, np.integer):
        return int(o)
    if isinstance(o, np.floating):
        return float(o)
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, np.bool_):
        return bool(o)
    raise TypeError(type(o))


def _dump_json(obj, path):
    """Valid JSON: NaN and inf are written as null (read back as nan by :func:`_row`)."""
    from ..argtypes import json_clean
    with open(path, "w") as fh:
        json.dump(json_clean(obj), fh, indent=1, sort_keys=True, default=_json_default, allow_nan=False)
        fh.write("\n")


def load_case(case_dir) -> dict:
    p = os.path.join(case_dir, "case.json")
    if not os.path.exists(p):
        raise FileNotFoundError(f"{case_dir}: no case.json (not a sweep case directory)")
    with open(p) as fh:
        return json.load(fh)


def _segment_key(p):
    tail = p.rsplit(".", 1)[-1]
    return int(tail) if tail.isdigit() else -1


def case_files(case_dir, stem):
    """``stem`` and ``stem.N`` files in run-segment order."""
    fs = [p for p in glob.glob(os.path.join(case_dir, stem + "*"))
          if os.path.basename(p) == stem or os.path.basename(p)[len(stem):].lstrip(".").isdigit()]
    return sorted(fs, key=_segment_key)


def analyse_case(case_dir, every=1, discard=0.5, n_slices=10, n_lines=100, cutoff=None, grid=96,
                 figures=True, template=None, quiet=True) -> dict:
    """Analyse one run directory (module docstring).  ``discard``: fraction of the frames and of the velocity
    samples treated as transient at least; the k series' own transient is detected (MSER, gel.stats) and the
    frames before k became stationary are dropped too (``frames_rule`` in analysis.json)."""
    t0 = time.time()
    case = load_case(case_dir)
    out_dir = os.path.join(case_dir, "analysis")
    os.makedirs(out_dir, exist_ok=True)
    tpl = template or case.get("template_mol")
    if not tpl or not os.path.exists(tpl):
        raise FileNotFoundError(f"{case_dir}: template molecule file {tpl!r} not found")
    # adhesive contact from the case's pair potential (eps, sigma, rc; userrbc.gel.contact); ``cutoff`` overrides
    cutoff = float(cutoff) if cutoff is not None else C.rule_from_case(case)
    frames = []
    F = None
    for dp in case_files(case_dir, "dump.cells"):
        fr, F = D.load_cells(dp, tpl, every=every)
        frames.extend(fr)
    # drop duplicate steps (a restarted segment re-dumps its first step)
    seen, uniq = set(), []
    for f in frames:
        if f.step not in seen:
            seen.add(f.step)
            uniq.append(f)
    frames = uniq
    res = {"case": case, "n_frames_total": len(frames)}
    sed = case_files(case_dir, "sed.dat")
    if sed and case.get("f_rbc", 0) > 0:
        rows = []
        for p in sed:
            try:
                cols = K.read_ave_time(p)
            except ValueError:
                continue
            rows.append(np.column_stack([cols[c] for c in ("TimeStep", "v_vrbc", "v_vfl")]))
        if rows:
            A = np.concatenate(rows)
            _, idx = np.unique(A[:, 0], return_index=True)
            A = A[np.sort(idx)]
            tmp = os.path.join(out_dir, "sed_joined.dat")
            with open(tmp, "w") as fh:
                fh.write("# joined\n# TimeStep v_vrbc v_vfl\n")
                np.savetxt(fh, A)
            try:
                res["permeability"] = K.permeability_from_file(
                    tmp, phi=case["phi"], eta=case["eta"], n_vertices=case["n_vertices"],
                    n_fluid=case["n_fluid"], f_rbc=case["f_rbc"], f_fl=case["f_fl"], volume=case["volume"],
                    discard=discard)
            except (KeyError, ValueError) as e:
                res["permeability_error"] = str(e)
    if figures and "permeability" in res and res["permeability"].get("k_stats"):
        from . import plots
        pk = res["permeability"]
        res.setdefault("figures", {})["k_series"] = plots.series_with_error(
            pk["steps"], pk["k_series"], pk["k_stats"], os.path.join(out_dir, "k_series.png"), ylabel="k (µm²)")
    # the in-situ value of fix rbc/sediment (k of the paper, output 6; Darcy k, output 8), when it was used
    ks = case_files(case_dir, "ksed.dat")
    if ks and "permeability" in res:
        kk, kd = [], []
        for p in ks:
            try:
                cols = K.read_ave_time(p)
            except ValueError:
                continue
            if "f_sed[6]" in cols:
                kk.append(cols["f_sed[6]"])
                kd.append(cols["f_sed[8]"])
        if kk:
            k_fix, e_fix = K.block_average(np.concatenate(kk), discard=discard)
            kd_fix, ed_fix = K.block_average(np.concatenate(kd), discard=discard)
            res["permeability"].update({"k_fix": k_fix, "k_fix_err": e_fix, "k_darcy_fix": kd_fix,
                                        "k_darcy_fix_err": ed_fix})
    if frames:
        # frames: after the first ``discard`` fraction, and not before k became stationary (MSER on the k series)
        k0 = min(len(frames) - 1, int(len(frames) * discard))
        ks_step = res.get("permeability", {}).get("k_transient_step", float("nan"))
        if np.isfinite(ks_step):
            later = [i for i, f in enumerate(frames) if f.step >= ks_step]
            k0 = max(k0, later[0] if later else len(frames) - 1)
        use = frames[k0:]
        res["frames_used"] = [f.step for f in use]
        res["frames_rule"] = {"discard_fraction": discard, "k_stationary_from_step": ks_step,
                              "first_step_used": int(use[0].step)}
        # each frame on the x/y lines and on oblique closed lines 3.6 box lengths long (chords not cut at the box
        # length); the contact-gap test of a frame is built once for both
        samples, oblique = [], []
        for f in use:
            g = PO.ContactGaps(f.X, F, f.L, PO.gap_distance())
            samples.append(PO.pore_chords(f.X, F, f.L, n_slices=n_slices, n_lines=n_lines, step=f.step, gaps=g))
            oblique.append(PO.pore_chords(f.X, F, f.L, n_slices=n_slices, n_lines=n_lines, step=f.step, gaps=g,
                                          directions=PO.OBLIQUE_DIRECTIONS))
        res["pores"] = PO.summarise(samples)       # lines that meet no cell apart, contact gaps not pores
        res["pores_with_spanning"] = {k: v for k, v in PO.summarise(samples, spanning=True).items()
                                      if not isinstance(v, (list, dict))}
        res["pores_oblique"] = PO.summarise(oblique)
        res["pores_oblique"]["directions"] = [list(d) for d in PO.OBLIQUE_DIRECTIONS]
        perc = [P.percolation(f.X, f.L, cutoff, step=f.step) for f in use]
        res["percolation"] = P.percolation_probability(perc)
        res["percolation_frames"] = [r.as_dict() for r in perc]
        res["shape"] = SH.rouleau_order(use[-1].X, use[-1].L, cutoff=cutoff)
        I = ST.void_field(use[-1].X, F, use[-1].L, grid)
        res["structure"] = ST.structure_summary(I, use[-1].L)
        allL = np.concatenate([s.length[~s.spanning] for s in samples])
        PO.write_chords_csv(samples, os.path.join(out_dir, "chords.csv"))
        PO.write_chords_csv(oblique, os.path.join(out_dir, "chords_oblique.csv"))
        if figures:
            from . import plots
            last = use[-1]
            lab = f"{case.get('kind', '')} phi={case.get('phi', float('nan')):.3g} eps={case.get('eps', 0):g}"
            res.setdefault("figures", {}).update({
                "snapshot": plots.slab_snapshot(last.X, F, last.L, os.path.join(out_dir, "snapshot.png"),
                                                thickness=min(10.0, float(last.L[2])),
                                                title=f"{lab}, step {last.step}"),
                "slice": plots.slice_with_chords(last.X, F, last.L, 0.5 * float(last.L[2]),
                                                 os.path.join(out_dir, "slice_chords.png")),
                "pores": plots.pore_distributions({lab: allL}, os.path.join(out_dir, "pore_sizes.png")),
                "clusters": plots.slab_snapshot(
                    last.X, F, last.L, os.path.join(out_dir, "snapshot_clusters.png"),
                    thickness=min(10.0, float(last.L[2])), colours=plots.cluster_colours(perc[-1].labels, True),
                    title=f"{lab}: largest cluster (red) {perc[-1].largest}/{perc[-1].n_cells} cells"),
            })
    imgs = sorted(glob.glob(os.path.join(case_dir, "img.*.png")) + glob.glob(os.path.join(case_dir, "img.*.jpg")))
    if figures and len(imgs) >= 2:
        from . import plots
        try:
            res.setdefault("figures", {})["movie"] = plots.movie(imgs, os.path.join(out_dir, "movie.mp4"))
        except (OSError, FileNotFoundError) as e:
            res["movie_error"] = str(e)
    res["time_s"] = time.time() - t0
    _dump_json(res, os.path.join(out_dir, "analysis.json"))
    return res


#: columns of report/replicas.csv (one row per run) and, with the replica columns, of report/table.csv
REPLICA_COLUMNS = ["case", "replica", "run", "group", "kind", "phi", "eps", "static", "n_frames", "mean_l", "sem_l",
                   "mean_l_drifting", "mean_l_x", "mean_l_y", "cauchy_l", "n_chords", "n_spanning", "spanning_fraction",
                   "gap_line_fraction", "p_phi", "p_phi_sem", "p_x", "p_y", "largest_fraction", "k", "k_err",
                   "k_drifting", "k_tau_int", "k_transient_step", "k_fix", "k_fix_err", "k_darcy", "v_rbc", "v_fl",
                   "correlation_length", "length_from_peak", "chord_from_slope", "void_fraction",
                   "nematic_in_clusters", "face_to_face_per_cell", "fraction_in_rouleaux", "mean_rouleau_size",
                   "asphericity_mean", "contact_distance", "mean_l_drift3", "p_phi_drift3", "k_drift3",
                   "mean_l_oblique", "sem_l_oblique", "spanning_fraction_oblique"]
#: quantities whose drift over the last third of the run (gel.stats.drift_last_third, column <q>_drift3 per
#: run) is compared with their 95 % replica interval: <q>_settled is "yes" when the replica mean of the drifts
#: is within the interval, "no" when not, "" when either is unknown (issue 18's "stopped drifting")
DRIFT_QUANTITIES = ("mean_l", "p_phi", "k")
#: quantities averaged over replicas with a 95 % Student-t interval (column <name>_ci95) in report/table.csv
REPLICA_STATS = ["mean_l", "p_phi", "k", "k_fix", "mean_l_oblique"]
TABLE_COLUMNS = ["case", "n_replicas"] + [c for c in REPLICA_COLUMNS if c not in ("case", "replica", "run")] + \
    [c + "_ci95" for c in REPLICA_STATS] + [q + "_settled" for q in DRIFT_QUANTITIES]


def _drifts(a) -> dict:
    """{<q>_drift3: change over the last third of the run} of ⟨l⟩ (per-frame means), p_φ (whether each
    frame's largest cluster spans x and y) and k (its series) of one analysis."""
    from .stats import drift_last_third

    c = a.get("case", {})
    last = c.get("total_steps") or c.get("nsteps")
    po = a.get("pores", {})
    k = a.get("permeability", {})
    fr = [f for f in a.get("percolation_frames") or [] if "step" in f]
    xy = [float(bool(f.get("percolates_x")) and bool(f.get("percolates_y"))) for f in fr]
    nan = float("nan")
    out = {}
    for q, steps, vals in (("mean_l", po.get("steps"), po.get("per_frame_mean_l")),
                           ("p_phi", [f["step"] for f in fr], xy),
                           ("k", k.get("steps"), k.get("k_series"))):
        ok = steps and vals and len(steps) == len(vals)
        out[q + "_drift3"] = drift_last_third(steps, [nan if v is None else v for v in vals], last) if ok else nan
    return out


def _row(name, a):
    c = a.get("case", {})
    po = a.get("pores", {})
    pe = a.get("percolation", {})
    k = a.get("permeability", {})
    st = a.get("structure", {})
    sh = a.get("shape", {})
    static = bool(c.get("static", False))
    group = c.get("group") or f"{c.get('kind', '')} phi={c.get('phi', 0):.2f}" + (" static" if static else "")
    nan = float("nan")
    fr = a.get("percolation_frames") or [{}]
    row = {"case": c.get("case_base") or name, "replica": int(c.get("replica", 0)), "run": name, "group": group,
            "kind": c.get("kind"), "phi": c.get("phi", nan), "eps": c.get("eps", nan),
            "static": static, "n_frames": po.get("n_frames", 0), "mean_l": po.get("mean_l", nan),
            "sem_l": po.get("sem_l", nan), "mean_l_drifting": (po.get("sem_l_detail") or {}).get("drifting", ""),
            "mean_l_x": po.get("mean_l_x", nan), "mean_l_y": po.get("mean_l_y", nan),
            "cauchy_l": po.get("cauchy_l", nan), "n_chords": po.get("n_chords", 0),
            "n_spanning": po.get("n_spanning", 0), "spanning_fraction": po.get("spanning_fraction", nan),
            "gap_line_fraction": po.get("gap_line_fraction", nan),
            "p_phi": pe.get("p_phi", nan), "p_phi_sem": pe.get("p_phi_sem", nan),
            "p_x": pe.get("p_x", nan), "p_y": pe.get("p_y", nan),
            "largest_fraction": pe.get("mean_largest_fraction", nan), "k": k.get("k", nan),
            "k_err": k.get("k_err", nan), "k_drifting": k.get("k_drifting", ""), "k_tau_int": k.get("k_tau_int", nan),
            "k_transient_step": k.get("k_transient_step", nan),
            "k_fix": k.get("k_fix", nan), "k_fix_err": k.get("k_fix_err", nan),
            "k_darcy": k.get("k_darcy", nan),
            "v_rbc": k.get("v_rbc", nan), "v_fl": k.get("v_fl", nan),
            "correlation_length": st.get("correlation_length", nan),
            "length_from_peak": st.get("length_from_peak", nan),
            "chord_from_slope": st.get("chord_from_slope", nan), "void_fraction": st.get("void_fraction", nan),
            "nematic_in_clusters": sh.get("nematic_in_clusters", nan),
            "face_to_face_per_cell": sh.get("face_to_face_per_cell", nan),
            "fraction_in_rouleaux": sh.get("fraction_in_rouleaux", nan),
            "mean_rouleau_size": sh.get("mean_rouleau_size", nan), "asphericity_mean": sh.get("asphericity_mean", nan),
            "contact_distance": (fr[0].get("contact_rule") or {}).get("distance", fr[0].get("cutoff", nan)),
            "mean_l_oblique": a.get("pores_oblique", {}).get("mean_l", nan),
            "sem_l_oblique": a.get("pores_oblique", {}).get("sem_l", nan),
            "spanning_fraction_oblique": a.get("pores_oblique", {}).get("spanning_fraction", nan),
            **_drifts(a)}
    # a number that was NaN is null in analysis.json: nan again here
    return {k: (nan if v is None and k != "kind" else v) for k, v in row.items()}


def combine_replicas(rows) -> list:
    """One row per case from its replica rows: every number the mean over the replicas; for
    :data:`REPLICA_STATS` the 95 % Student-t half-width over replicas (``<name>_ci95``, nan for one replica) and
    the error of the replica mean (the within-run error combined, sqrt(Σσ²)/N, for one replica); for
    :data:`DRIFT_QUANTITIES` whether the point has settled (``<q>_settled``: the replica mean of the drifts over
    the last third within the 95 % interval)."""
    from .stats import t_interval

    errs = {"mean_l": "sem_l", "p_phi": "p_phi_sem", "k": "k_err", "k_fix": "k_fix_err",
            "mean_l_oblique": "sem_l_oblique"}
    out = []
    for name in sorted({r["case"] for r in rows}):
        rr = sorted((r for r in rows if r["case"] == name), key=lambda r: r["replica"])
        o = {k: v for k, v in rr[0].items() if k not in ("replica", "run")}
        o["n_replicas"] = len(rr)
        for k, v in rr[0].items():
            if isinstance(v, (int, float)) and not isinstance(v, bool) and k not in ("replica", "phi", "eps"):
                vals = np.array([r.get(k, np.nan) for r in rr], float)
                o[k] = float(np.nanmean(vals)) if np.isfinite(vals).any() else float("nan")
        for flag in ("k_drifting", "mean_l_drifting"):      # drifting if any replica drifts
            o[flag] = any(r.get(flag) is True for r in rr) if any(isinstance(r.get(flag), bool) for r in rr) else ""
        for k in REPLICA_STATS:
            ti = t_interval([r.get(k, np.nan) for r in rr])
            o[k] = ti["mean"]
            o[k + "_ci95"] = ti["half_width"]
            if ti["n"] >= 2:
                o[errs[k]] = ti["sd"] / np.sqrt(ti["n"])
            else:
                e = np.array([r.get(errs[k], np.nan) for r in rr], float)
                o[errs[k]] = float(np.sqrt(np.sum(e ** 2)) / len(e)) if len(e) else float("nan")
        for q in DRIFT_QUANTITIES:
            d, h = o.get(q + "_drift3", np.nan), o.get(q + "_ci95", np.nan)
            o[q + "_settled"] = "" if not (np.isfinite(d) and np.isfinite(h)) else ("yes" if abs(d) <= h else "no")
        out.append(o)
    return out


#: quantities whose change with ε :func:`paired_trends` reports
TREND_QUANTITIES = ("mean_l", "k", "p_phi")
TREND_COLUMNS = ["group", "quantity", "eps_from", "eps_to", "n_pairs", "diff", "ci95", "sign"]


def paired_trends(rows) -> list:
    """The change of ⟨l⟩, k and p_φ from one ε to another within each group, paired by replica: replica r of
    every ε of a group starts from the same packing and noise seed (:func:`userrbc.sweep.replicate`), so the
    difference is taken replica by replica and the packing's scatter cancels.  For every group and quantity:
    each ε against the next, and the smallest against the largest; mean difference over the replicas both
    have, its 95 % Student-t half-width, and ``sign`` = "+" or "-" when the interval excludes 0, "0" when it
    does not, "" for fewer than 2 pairs.  ``rows``: the replica rows of report/replicas.csv."""
    from .stats import t_interval

    out = []
    for g in sorted({r["group"] for r in rows}):
        rr = [r for r in rows if r["group"] == g]
        epss = sorted({float(r["eps"]) for r in rr})
        pairs = list(zip(epss[:-1], epss[1:]))
        if len(epss) > 2:
            pairs.append((epss[0], epss[-1]))
        for q in TREND_QUANTITIES:
            def at(e):
                d = {}
                for r in rr:
                    try:
                        v = float(r.get(q, np.nan))
                    except (TypeError, ValueError):
                        continue
                    if abs(float(r["eps"]) - e) < 1e-9 and np.isfinite(v):
                        d[int(r["replica"])] = v
                return d
            for e0, e1 in pairs:
                a, b = at(e0), at(e1)
                common = sorted(set(a) & set(b))
                ti = t_interval([b[k] - a[k] for k in common])
                h = ti["half_width"]
                if not np.isfinite(h):
                    sign = ""
                else:
                    sign = "0" if abs(ti["mean"]) <= h else ("+" if ti["mean"] > 0 else "-")
                out.append({"group": g, "quantity": q, "eps_from": e0, "eps_to": e1, "n_pairs": len(common),
                            "diff": ti["mean"], "ci95": h, "sign": sign})
    return out


def _write_csv(path, rows, columns):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{r[k]:.6g}" if isinstance(r.get(k), float) else r.get(k, "")) for k in columns})


def fit_groups(rows) -> dict:
    """k = A + B<l>² per group of the case rows (:func:`userrbc.gel.stats.fit_k_l2`, weighted by the error of
    the case's k); a refused fit is {'refused': reason, 'n': points}."""
    from .stats import FitRefused, fit_k_l2

    fits = {}
    for g in sorted({r["group"] for r in rows}):
        rr = [r for r in rows if r["group"] == g]
        try:
            fits[g] = fit_k_l2([r["mean_l"] for r in rr], [r["k"] for r in rr], [r["k_err"] for r in rr])
        except FitRefused as e:
            fits[g] = {"refused": str(e), "n": len(rr)}
    return fits


def _stale(d, reanalyse):
    aj = os.path.join(d, "analysis", "analysis.json")
    return reanalyse or not os.path.exists(aj) or os.path.getmtime(aj) < _newest_output(d)


def _analyse_all(todo, jobs, progress, **kw) -> dict:
    """{case_dir: analysis} of every case in ``todo``, ``jobs`` at a time (processes; default: the cores), with a
    progress bar and ETA on ``progress``."""
    if not todo:
        return {}
    jobs = max(1, min(len(todo), jobs or os.cpu_count() or 1))
    pr = Progress(len(todo), progress)
    out = {}
    if jobs == 1:
        for d in todo:
            pr.show(os.path.basename(d), note="analysing")
            out[d] = analyse_case(d, **kw)
            pr.done += 1
            pr.show(os.path.basename(d), note="analysed")
    else:
        from concurrent.futures import ProcessPoolExecutor, as_completed
        pr.show(note=f"analysing on {jobs} processes")
        with ProcessPoolExecutor(jobs) as ex:
            futs = {ex.submit(analyse_case, d, **kw): d for d in todo}
            for f in as_completed(futs):
                out[futs[f]] = f.result()
                pr.done += 1
                pr.show(os.path.basename(futs[f]), note="analysed")
    pr.finish()
    return out


def sweep_report(sweep_dir, reanalyse=False, figures=True, progress=None, jobs=None, **kw) -> dict:
    """Analyse (if needed) every case directory under ``sweep_dir`` and write report/replicas.csv (one row per
    run), report/table.{csv,json} (one row per case: replica means and 95 % intervals) and the sweep figures.
    The analyses run ``jobs`` at a time (default: one per core) and show a progress bar with an ETA on
    ``progress`` (default stderr).
    Returns {'rows', 'replica_rows', 'fits', 'figures'}."""
    cases = sorted(d for d in glob.glob(os.path.join(sweep_dir, "*")) if os.path.exists(os.path.join(d, "case.json")))
    if not cases:
        raise FileNotFoundError(f"{sweep_dir}: no case directories (with case.json)")
    reps, chords = [], {}
    stale = {d for d in cases if _stale(d, reanalyse)}
    todo = [d for d in cases if d in stale and case_files(d, "dump.cells")]
    done = _analyse_all(todo, jobs, progress, figures=figures, **kw)
    for d in cases:
        aj = os.path.join(d, "analysis", "analysis.json")
        if d in stale:
            if d not in done:
                continue                                    # nothing to analyse yet
            a = done[d]
        else:
            with open(aj) as fh:
                a = json.load(fh)
        r = _row(os.path.basename(d), a)
        reps.append(r)
        cp = os.path.join(d, "analysis", "chords.csv")
        if os.path.exists(cp):
            with open(cp) as fh:
                lengths = np.array([float(x["length"]) for x in csv.DictReader(fh) if x.get("spanning", "0") != "1"])
            key = (r["group"], r["eps"])
            chords[key] = np.concatenate([chords[key], lengths]) if key in chords else lengths
    rep = os.path.join(sweep_dir, "report")
    os.makedirs(rep, exist_ok=True)
    reps.sort(key=lambda r: (r["group"], r["eps"], r["replica"]))
    rows = combine_replicas(reps)
    rows.sort(key=lambda r: (r["group"], r["eps"]))
    _write_csv(os.path.join(rep, "replicas.csv"), reps, REPLICA_COLUMNS)
    _write_csv(os.path.join(rep, "table.csv"), rows, TABLE_COLUMNS)
    fits = fit_groups(rows)
    trends = paired_trends(reps)
    _write_csv(os.path.join(rep, "trends.csv"), trends, TREND_COLUMNS)
    from .claims import evaluate_claims, write_claims
    name = os.path.basename(os.path.abspath(sweep_dir))
    write_claims(evaluate_claims(reps), rep, title=f"The paper's claims on {name}")
    _dump_json({"rows": rows, "replicas": reps, "fits_k_A_plus_B_l2": fits, "trends_paired_by_replica": trends,
                "notes": {"intervals": "<name>_ci95: 95 % Student-t half-width over independent replicas",
                          "errors": "sem_l, k_err, p_phi_sem: error of the replica mean (sd/sqrt(N)), or for one "
                                    "replica its within-run error (gel.stats.series_error)"}},
               os.path.join(rep, "table.json"))
    made = {}
    if figures:
        from . import plots
        made = plots.sweep_plots(rows, rep, fits=fits)
        for g in sorted({k[0] for k in chords}):
            series = {f"eps = {e:g}": v for (gg, e), v in sorted(chords.items()) if gg == g}
            name = "pores_" + "".join(ch if ch.isalnum() else "_" for ch in g) + ".png"
            made[name] = plots.pore_distributions(series, os.path.join(rep, name), title=f"pore sizes, {g}")
    return {"rows": rows, "replica_rows": reps, "fits": fits, "trends": trends, "figures": made}


def _newest_output(d):
    ts = [os.path.getmtime(p) for p in case_files(d, "dump.cells") + case_files(d, "sed.dat")]
    return max(ts) if ts else 0.0
