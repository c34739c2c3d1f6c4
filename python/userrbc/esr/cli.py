"""Command line: ``python -m userrbc.esr <model|fit|cuvette|network|predict> ...``.

Every subcommand prints a short summary on stdout and can write its numbers
(``--csv``, ``--json``) and its picture (``--png``).  Anticipated failures
print one line ``userrbc.esr: error: ...`` on stderr and exit with status 2
(``USERRBC_ESR_DEBUG=1`` shows tracebacks of unexpected errors).
"""

import argparse
import csv
import json
import math
import os
import sys

import numpy as np

from ..argtypes import finite_float, nonneg_float, nonneg_int, positive_float, positive_int
from .errors import ESRError

PROG = "userrbc.esr"


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage dump
        raise ESRError(f"{message} (see '{self.prog} --help')")


def _jsonable(o):
    if isinstance(o, dict):
        return {str(k): _jsonable(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_jsonable(v) for v in o]
    if isinstance(o, np.ndarray):
        return _jsonable(o.tolist())
    if isinstance(o, (np.floating, float)):
        return None if not math.isfinite(float(o)) else float(o)
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, (np.bool_,)):
        return bool(o)
    return o


def _write_json(path, obj):
    with open(path, "w") as fh:
        json.dump(_jsonable(obj), fh, indent=2)
        fh.write("\n")


def _write_rows(path, rows, columns=None):
    columns = columns or list(rows[0].keys())
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        for r in rows:
            out = []
            for c in columns:
                v = r.get(c)
                if v is None or (isinstance(v, float) and not math.isfinite(v)):
                    out.append("")
                elif isinstance(v, (float, np.floating)):
                    out.append(f"{float(v):.8g}")
                else:
                    out.append(v)
            w.writerow(out)


def _outdir_ok(*paths):
    for p in paths:
        if p:
            d = os.path.dirname(os.path.abspath(p))
            if not os.path.isdir(d):
                raise ESRError(f"output directory {d} does not exist")


# ---------------------------------------------------------------- physics options
def _add_phys(p, h0=True):
    g = p.add_argument_group("physical inputs (defaults: paper / SPEC §6)")
    g.add_argument("--drho", type=finite_float, default=80.0, help="density difference, kg/m^3 (80)")
    g.add_argument("--g", type=finite_float, default=9.81, help="gravity, m/s^2 (9.81)")
    g.add_argument("--r-rbc-um", type=finite_float, default=4.0, help="RBC radius, um (4)")
    g.add_argument("--eta-mpas", type=finite_float, default=1.2, help="plasma viscosity, mPa s (1.2; not given in the paper)")
    g.add_argument("--phi0", type=finite_float, default=None,
                   help="initial volume fraction (0.45; fit: a '# phi0:' line of the file if not given)")
    if h0:
        g.add_argument("--h0-mm", type=finite_float, default=None, help="initial height, mm (model/predict: 40)")


def _phys(a, h0_mm=40.0):
    from .model import PhysicalParams
    h0 = getattr(a, "h0_mm", None)
    h0 = h0_mm if h0 is None else h0
    return PhysicalParams(drho=a.drho, g=a.g, r_rbc=1e-6 * a.r_rbc_um, eta=1e-3 * a.eta_mpas,
                          phi0=0.45 if a.phi0 is None else a.phi0,
                          h0=1e-3 * h0 if h0 is not None else 0.04).validate()


# ---------------------------------------------------------------- model
def cmd_model(a):
    from .model import CollapseModel, GelParams, PAPER_SETS
    phys = _phys(a)
    if a.fibrinogen is not None:
        if any(v is not None for v in (a.gamma, a.phim, a.t0)):
            raise ESRError("give either --fibrinogen (a paper set) or --gamma/--phim/--t0, not both")
        if int(a.fibrinogen) not in PAPER_SETS or a.fibrinogen != int(a.fibrinogen):
            raise ESRError(f"no paper set for {a.fibrinogen:g} mg/dl; available: 74, 147, 295")
        gel = PAPER_SETS[int(a.fibrinogen)]
    else:
        if a.gamma is None or a.phim is None:
            raise ESRError("give --fibrinogen 74|147|295 or both --gamma and --phim (and --t0)")
        gel = GelParams(a.gamma, a.phim, 0.0 if a.t0 is None else a.t0)
    m = CollapseModel(gel, phys)
    t_end = a.t_end_s if a.t_end_s is not None else gel.t0 + 10 * m.t_star
    if not (t_end > 0 and a.dt_s > 0):
        raise ESRError("--t-end-s and --dt-s must be > 0")
    t = np.arange(0.0, t_end + 0.5 * a.dt_s, a.dt_s)
    hc = m.height(t)
    ho = m.height_ode(t)
    late = t > gel.t0
    rel_h = float(np.max(np.abs(hc - ho) / ho))
    dh_c, dh_o = phys.h0 - hc, phys.h0 - ho
    sel = late & (dh_o > 1e-9 * phys.h0)
    rel_dh = float(np.max(np.abs(dh_c - dh_o)[sel] / dh_o[sel])) if sel.any() else 0.0
    summary = m.summary()
    summary.update({"max_rel_diff_closed_vs_ode_h": rel_h, "max_rel_diff_closed_vs_ode_dh": rel_dh,
                    "t_end_s": float(t[-1]), "dt_s": a.dt_s})
    h_out = 1e3 * hc
    if a.noise_mm:
        if a.noise_mm < 0:
            raise ESRError("--noise-mm must be >= 0")
        h_out = h_out + np.random.default_rng(a.seed).normal(0.0, a.noise_mm, t.size)
        summary["noise_mm"] = a.noise_mm
    if a.csv:
        with open(a.csv, "w") as fh:
            fh.write(f"# userrbc.esr model: gamma={gel.gamma:g} phim={gel.phim:g} t0={gel.t0:g} s "
                     f"h0={1e3 * phys.h0:g} mm phi0={phys.phi0:g}\n")
            if a.fibrinogen is not None:
                fh.write(f"# fibrinogen_mgdl: {a.fibrinogen:g}\n")
            fh.write(f"# phi0: {phys.phi0:g}\n")
            if a.noise_mm:
                fh.write(f"# noise_mm: {a.noise_mm:g} (column h_mm is noisy; h_closed_mm is exact)\n")
            fh.write("time_s,h_mm,h_closed_mm,h_ode_mm,dh_mm,dh_short_mm,dh_long_mm,phi,v_um_s\n")
            ds = 1e3 * m.dh_short(t)
            dl = 1e3 * m.dh_long(t)
            phi = phys.c / hc
            v = np.where(late, 1e6 * m.velocity(np.minimum(phi, gel.phim)), 0.0)
            for i in range(t.size):
                fh.write(f"{t[i]:.6g},{h_out[i]:.6f},{1e3 * hc[i]:.9f},{1e3 * ho[i]:.9f},{1e3 * dh_c[i]:.9f},"
                         f"{ds[i]:.6f},{(dl[i] if np.isfinite(dl[i]) else float('nan')):.6f},{phi[i]:.6f},{v[i]:.6g}\n")
    if a.json:
        _write_json(a.json, summary)
    if a.png:
        from .plotting import plot_model
        plot_model(m, t, hc, ho, a.png)
    print(f"gamma={gel.gamma:g} phi_m={gel.phim:g} t0={gel.t0:g} s h0={1e3 * phys.h0:g} mm: "
          f"t*={m.t_star:.1f} s, h_m={1e3 * m.h_m:.3f} mm, v0={1e6 * m.v0:.4g} um/s, "
          f"ESR(1 h)={m.westergren_mm():.2f} mm/h; closed form vs ODE max rel. diff {rel_h:.2e} (h), "
          f"{rel_dh:.2e} (dh)")
    return 0


# ---------------------------------------------------------------- fit
def cmd_fit(a):
    from .fit import read_height_csv, fit_height_series, speed_curve, parameter_table, write_table_csv
    _outdir_ok(a.csv, a.json, a.png, a.table_png, a.speed_csv)
    phys = _phys(a)
    series = []
    for path in a.files:
        series += read_height_csv(path, time_unit=a.time_unit, height_unit=a.height_unit, columns=a.column)
    if a.fibrinogen:
        if len(a.fibrinogen) != len(series):
            raise ESRError(f"{len(a.fibrinogen)} --fibrinogen values for {len(series)} series")
        for s, f in zip(series, a.fibrinogen):
            s.meta["fibrinogen_mgdl"] = f
    fits, speeds = [], []
    for s in series:
        r = fit_height_series(s, phys=phys, h0_mm=a.h0_mm, phi0_from_file=a.phi0 is None)
        fits.append(r)
        try:
            speeds.append(speed_curve(s.t_s, 1e-3 * s.h_mm, r))
        except ESRError:
            speeds.append(None)
    rows = parameter_table(fits)
    if a.csv:
        write_table_csv(rows, a.csv)
    if a.speed_csv:
        out = []
        for s, sp in zip(series, speeds):
            if sp is None:
                continue
            for i in range(sp["t"].size):
                out.append({"sample": s.name, "t_s": sp["t"][i], "phi": sp["phi"][i],
                            "v_spline_um_s": 1e6 * sp["v_spline"][i], "v_model_um_s": 1e6 * sp["v_model"][i]})
        if out:
            _write_rows(a.speed_csv, out)
    if a.json:
        _write_json(a.json, {"fits": rows})
    if a.png:
        from .plotting import plot_fits
        plot_fits(series, fits, speeds, a.png)
    if a.table_png:
        from .plotting import plot_parameter_table
        plot_parameter_table(rows, a.table_png)
    for r in rows:
        fib = "" if r["fibrinogen_mgdl"] is None else f" [{r['fibrinogen_mgdl']:g} mg/dl]"
        print(f"{r['sample']}{fib}: gamma={r['gamma']:.4g}+-{r['sigma_gamma']:.2g} "
              f"phi_m={r['phim']:.4g}+-{r['sigma_phim']:.2g} t0={r['t0_s']:.4g}+-{r['sigma_t0_s']:.2g} s "
              f"h0={r['h0_mm']:.3f} mm v0={r['v0_um_s']:.3g}+-{r['sigma_v0_um_s']:.2g} um/s "
              f"rms={r['rms_mm']:.3f} mm{'' if r['success'] else ' (WARNING: ' + r['message'] + ')'}")
    return 0


# ---------------------------------------------------------------- cuvette
def cmd_cuvette(a):
    from .images import expand_paths, analyse_sequence, write_heights_csv, save_overlay, load_image
    _outdir_ok(a.csv, a.json, a.png, a.plot)
    if a.mm_per_px is not None and a.px_per_mm is not None:
        raise ESRError("give --mm-per-px or --px-per-mm, not both")
    scale = a.mm_per_px if a.px_per_mm is None else (1.0 / a.px_per_mm if a.px_per_mm > 0 else -1.0)
    if scale is not None and scale <= 0:
        raise ESRError("the pixel scale must be > 0")
    paths = expand_paths(a.images)
    seq = analyse_sequence(paths, frame_interval_s=a.frame_interval_s, t_first_s=a.t_first_s,
                           mm_per_px=scale, cuvette_height_mm=a.cuvette_height_mm)
    meta = {}
    if a.fibrinogen:
        if len(a.fibrinogen) != len(seq.cuvettes):
            raise ESRError(f"{len(a.fibrinogen)} --fibrinogen values for {len(seq.cuvettes)} cuvettes found")
        meta["fibrinogen_mgdl"] = ", ".join(f"{f:g}" for f in a.fibrinogen)
    if a.csv:
        write_heights_csv(a.csv, seq, meta)
    if a.json:
        _write_json(a.json, seq.as_dict())
    if a.png:
        save_overlay(a.png, load_image(paths[-1]), seq.cuvettes, seq.frames[-1],
                     title=f"{os.path.basename(paths[-1])}: detected interfaces (green)")
    if a.plot:
        from .plotting import plot_cuvette_heights
        plot_cuvette_heights(seq, a.plot)
    print(f"{len(paths)} frame(s), {len(seq.cuvettes)} cuvette(s); last frame heights: "
          + ", ".join(f"{h:.2f} mm" for h in seq.h_mm[-1]))
    return 0


# ---------------------------------------------------------------- network
def cmd_network(a):
    from .networks import analyse_network, summarise_by_fibrinogen, fibrinogen_from_name, read_manifest, \
        save_pore_overlay
    from .images import expand_paths
    _outdir_ok(a.csv, a.json, a.png, a.summary_csv)
    if a.manifest:
        if a.images or a.fibrinogen:
            raise ESRError("give images (with --fibrinogen) or --manifest, not both")
        items = read_manifest(a.manifest)
    else:
        paths = expand_paths(a.images)
        if a.fibrinogen:
            if len(a.fibrinogen) not in (1, len(paths)):
                raise ESRError(f"{len(a.fibrinogen)} --fibrinogen values for {len(paths)} images")
            fibs = a.fibrinogen * len(paths) if len(a.fibrinogen) == 1 else a.fibrinogen
        else:
            fibs = [fibrinogen_from_name(p) for p in paths]
        items = list(zip(paths, fibs))
    if a.overlay_dir and not os.path.isdir(a.overlay_dir):
        raise ESRError(f"--overlay-dir {a.overlay_dir} does not exist")
    results = []
    for path, fib in items:
        r = analyse_network(path, um_per_px=a.um_per_px, void=a.void, smooth_px=a.smooth_px,
                            threshold=a.threshold, min_area_px=a.min_area_px, exclude_border=not a.keep_border,
                            fibrinogen_mgdl=fib)
        results.append(r)
        if a.overlay_dir:
            save_pore_overlay(os.path.join(a.overlay_dir, os.path.splitext(r.name)[0] + "_pores.png"), path, r)
    rows = [r.as_dict() for r in results]
    summary = summarise_by_fibrinogen(results)
    if a.csv:
        _write_rows(a.csv, rows)
    if a.summary_csv:
        _write_rows(a.summary_csv, summary)
    if a.json:
        _write_json(a.json, {"images": rows, "by_fibrinogen": summary,
                             "pores": {r.name: r.sizes_um for r in results}})
    if a.png:
        from .plotting import plot_network_summary
        plot_network_summary(summary, results, a.png)
    for r in rows:
        fib = "" if r["fibrinogen_mgdl"] is None else f" [{r['fibrinogen_mgdl']:g} mg/dl]"
        print(f"{r['image']}{fib}: {r['n_pores']} pores, size {r['mean_size_um']:.3g} +- "
              f"{r['std_size_um']:.2g} um (median {r['median_size_um']:.3g}), void fraction {r['void_fraction']:.3f}")
    return 0


# ---------------------------------------------------------------- predict
def cmd_predict(a):
    from .predict import Predictor, FibrinogenEpsilonMap, read_structure_table, campaign_table, illustrative_table
    _outdir_ok(a.csv, a.json, a.png)
    fmap = FibrinogenEpsilonMap(mode=a.map, ref_fibrinogen_mgdl=a.map_ref_fibrinogen, ref_eps_kbt=a.map_ref_eps,
                                eps_per_mgdl=a.eps_per_mgdl)
    phys = _phys(a)
    if a.table == "illustrative":
        if a.use == "k" or a.phi is not None:
            raise ESRError("the illustrative table has pore sizes only, at no phi (drop --use k / --phi)")
        table = illustrative_table()
    elif a.table == "campaign":
        table = campaign_table(kind=a.use or "k", phi=a.phi, phi0=phys.phi0, extrapolate=a.extrapolate)
    else:
        table = read_structure_table(a.table, extrapolate=a.extrapolate, kind=a.use, phi=a.phi)
    pred = Predictor(fib_map=fmap, table=table, phys=phys, phim=a.phim, t0=a.t0, gamma_ref=a.gamma_ref,
                     fib_ref=a.gamma_ref_fibrinogen, kappa0=a.kappa0)
    if a.t_end_s <= 0:
        raise ESRError("--t-end-s must be > 0")
    preds = [pred.predict(f, t_end=a.t_end_s) for f in a.fibrinogen]
    scal = [{k: v for k, v in p.items() if k not in ("t_s", "h_mm")} for p in preds]
    if a.csv:
        _write_rows(a.csv, scal)
    if a.json:
        _write_json(a.json, {"assumptions": pred.describe(), "predictions": preds})
    if a.png:
        from .plotting import plot_predictions
        plot_predictions(preds, a.png, paper=phys if a.paper_curves else None,
                         title=f"structure: {table.source}")
    for p in scal:
        print(f"{p['fibrinogen_mgdl']:g} mg/dl: eps={p['eps_kbt']:.3g} kBT, gamma={p['gamma']:.4g}, "
              f"phi_m={p['phim']:g}, t0={p['t0_s']:.0f} s, v0={p['v0_um_s']:.3g} um/s, "
              f"ESR(1 h)={p['westergren_1h_mm']:.2f} mm/h")
    return 0


def cmd_table(a):
    from .predict import structure_table_from_reports
    _outdir_ok(a.output)
    rows = structure_table_from_reports(a.report, a.output, note=a.note or "")
    print(f"{a.output}: {len(rows)} rows (phi, eps) from {', '.join(a.report)}")
    return 0


# ---------------------------------------------------------------- parser
def build_parser():
    p = _Parser(prog=PROG, description="ESR gel-collapse model, fits, cuvette and network image analysis, "
                                       "prediction (seed paper §II-IV).")
    sub = p.add_subparsers(dest="cmd", metavar="{model,fit,cuvette,network,predict,table}", parser_class=_Parser)

    def outs(q, png_help="picture (PNG)"):
        q.add_argument("--csv", help="numbers as CSV")
        q.add_argument("--json", help="numbers as JSON")
        q.add_argument("--png", help=png_help)

    m = sub.add_parser("model", help="closed-form h(t), ODE check, asymptotes, v(phi)")
    m.add_argument("--fibrinogen", type=finite_float, help="use the paper's fitted set: 74, 147 or 295 mg/dl")
    m.add_argument("--gamma", type=finite_float)
    m.add_argument("--phim", type=finite_float)
    m.add_argument("--t0", type=finite_float, help="delay time, s")
    m.add_argument("--t-end-s", type=positive_float, default=None, help="end time, s (t0 + 10 t*)")
    m.add_argument("--dt-s", type=positive_float, default=60.0, help="sampling interval, s (60)")
    m.add_argument("--noise-mm", type=nonneg_float, default=0.0, help="add Gaussian noise to column h_mm (synthetic data)")
    m.add_argument("--seed", type=nonneg_int, default=0)
    _add_phys(m)
    outs(m, "Delta h/h0(t) and v(phi) (PNG)")
    m.set_defaults(func=cmd_model)

    f = sub.add_parser("fit", help="fit gamma, phi_m, t0 to h(t) CSV files")
    f.add_argument("files", nargs="+", help="CSV: header, time column (s/min/h), height column(s) (mm)")
    f.add_argument("--time-unit", choices=["s", "min", "h"], help="declare the time unit")
    f.add_argument("--height-unit", choices=["mm", "cm", "m", "um"], help="declare the height unit (mm)")
    f.add_argument("--column", action="append", help="height column to fit (repeatable; default all)")
    f.add_argument("--fibrinogen", type=finite_float, nargs="+", help="fibrinogen per series, mg/dl")
    _add_phys(f)
    outs(f, "Fig. 2 analogue: data + fits and speed vs phi (PNG)")
    f.add_argument("--table-png", help="Fig. 3 analogue: v0, gamma, phi_m, t0 vs fibrinogen (PNG)")
    f.add_argument("--speed-csv", help="spline speed and model speed against phi (CSV)")
    f.set_defaults(func=cmd_fit)

    c = sub.add_parser("cuvette", help="interface heights from cuvette images (one frame per minute)")
    c.add_argument("images", nargs="+", help="image files, directories or glob patterns (sorted naturally)")
    c.add_argument("--mm-per-px", type=finite_float, help="pixel scale, mm per pixel")
    c.add_argument("--px-per-mm", type=finite_float, help="pixel scale, pixels per mm")
    c.add_argument("--cuvette-height-mm", type=finite_float, default=None,
                   help="inner cuvette height for calibration from the wall tops (40 mm when no scale given)")
    c.add_argument("--frame-interval-s", type=positive_float, default=60.0, help="time between frames, s (60)")
    c.add_argument("--t-first-s", type=finite_float, default=0.0, help="time of the first frame, s (0)")
    c.add_argument("--fibrinogen", type=finite_float, nargs="+", help="fibrinogen per cuvette (written to the CSV)")
    outs(c, "overlay of the detected interfaces on the last frame (PNG)")
    c.add_argument("--plot", help="h(t) per cuvette (PNG)")
    c.set_defaults(func=cmd_cuvette)

    n = sub.add_parser("network", help="pore sizes of quasi-2D network micrographs")
    n.add_argument("images", nargs="*", help="micrographs (files, directories, globs)")
    n.add_argument("--manifest", help="CSV image,fibrinogen_mgdl")
    n.add_argument("--fibrinogen", type=finite_float, nargs="+", help="fibrinogen per image (or one for all), mg/dl")
    n.add_argument("--um-per-px", type=positive_float, default=1.0, help="pixel size, um (1)")
    n.add_argument("--void", choices=["bright", "dark"], default="bright", help="appearance of the voids")
    n.add_argument("--smooth-px", type=nonneg_float, default=1.0, help="Gaussian smoothing before Otsu, px (1)")
    n.add_argument("--threshold", type=finite_float, help="fixed grey threshold instead of Otsu")
    n.add_argument("--min-area-px", type=positive_int, default=4, help="smallest pore, px (4)")
    n.add_argument("--keep-border", action="store_true", help="keep pores touching the image border")
    outs(n, "Fig. 5 analogue: mean pore size vs fibrinogen, size histograms (PNG)")
    n.add_argument("--summary-csv", help="per-fibrinogen summary (CSV)")
    n.add_argument("--overlay-dir", help="write <image>_pores.png overlays here")
    n.set_defaults(func=cmd_network)

    r = sub.add_parser("predict", help="fibrinogen -> eps -> pore size/permeability -> gamma -> h(t), ESR")
    r.add_argument("--fibrinogen", type=finite_float, nargs="+", required=True, help="fibrinogen, mg/dl")
    r.add_argument("--table", default="campaign",
                   help="structure table: 'campaign' (default: examples/trends/campaign24/structure.csv), "
                        "'illustrative' (hand-drawn, not data), or a CSV with eps and l (um) and/or k, "
                        "or a sweep report's table.csv")
    r.add_argument("--use", choices=["l", "k"], help="structure quantity: k (default where present) or l")
    r.add_argument("--phi", type=finite_float,
                   help="the table's phi to use (default for the campaign: closest to --phi0)")
    r.add_argument("--paper-curves", action="store_true",
                   help="draw the paper's fitted h(t) (74, 147, 295 mg/dl) beside the predictions")
    r.add_argument("--extrapolate", action="store_true", help="allow eps outside the table (linear)")
    r.add_argument("--map", choices=["linear", "interp"], default="linear", help="fibrinogen->energy law")
    r.add_argument("--map-ref-fibrinogen", type=finite_float, default=450.0, help="fibrinogen mapped to --map-ref-eps")
    r.add_argument("--map-ref-eps", type=finite_float, default=5.0, help="eps (kBT) at --map-ref-fibrinogen")
    r.add_argument("--eps-per-mgdl", type=finite_float, help="override: eps = this x fibrinogen")
    r.add_argument("--gamma-ref", type=finite_float, help="anchor gamma at --gamma-ref-fibrinogen")
    r.add_argument("--gamma-ref-fibrinogen", type=finite_float)
    r.add_argument("--kappa0", type=finite_float, help="absolute Carman-Kozeny constant (pore-size table)")
    r.add_argument("--phim", type=finite_float, default=0.84, help="final volume fraction (0.84)")
    r.add_argument("--t0", type=finite_float, help="delay time, s (default from the paper's fits)")
    r.add_argument("--t-end-s", type=positive_float, default=3 * 3600.0)
    _add_phys(r)
    outs(r, "predicted plasma layer vs t (PNG)")
    r.set_defaults(func=cmd_predict)

    t = sub.add_parser("table", help="compact structure table (phi, eps, l, k with 95%% intervals) from sweep "
                                     "reports, for predict --table")
    t.add_argument("report", nargs="+", help="sweep report directories (or their table.csv); first one wins")
    t.add_argument("-o", "--output", required=True, help="CSV to write")
    t.add_argument("--note", help="provenance written as # comment lines")
    t.set_defaults(func=cmd_table)
    return p


def main(argv=None):
    parser = build_parser()
    try:
        a = parser.parse_args(argv)
        if not getattr(a, "cmd", None):
            parser.print_help()
            return 1
        return a.func(a)
    except ESRError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG}: error: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # never a traceback for users
        if os.environ.get("USERRBC_ESR_DEBUG"):
            raise
        msg = " ".join(str(exc).split())
        print(f"{PROG}: error: internal error ({exc.__class__.__name__}: {msg}); "
              "set USERRBC_ESR_DEBUG=1 for a traceback", file=sys.stderr)
        return 3
