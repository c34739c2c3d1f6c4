"""``python -m userrbc gel <analysis> ...``: the gel analyses on LAMMPS dumps (doc/gel-analysis.md)."""

from __future__ import annotations

import json
import os
import sys

import numpy as np

from ..argtypes import finite_float, json_clean, fraction, frame_slice, nonneg_float, positive_float, positive_int

__all__ = ["register_cli"]


def _common(p, dump=True):
    if dump:
        p.add_argument("dump", help="LAMMPS dump custom file (id mol type xu yu zu, or x y z [ix iy iz])")
        p.add_argument("--template", required=True, help="cell template .mol (or .faces) giving the faces")
        p.add_argument("--every", type=positive_int, default=1, help="use every N-th frame (default 1)")
        p.add_argument("--frames", type=frame_slice, default=None,
                       help="frame index or slice start:stop[:step] (python style, e.g. -5:)")
    p.add_argument("-o", "--output", default=None, help="write the numbers as JSON here")
    p.add_argument("--quiet", action="store_true", help="do not print the summary")


def _contact_args(p):
    p.add_argument("--eps", type=nonneg_float, default=None,
                   help="adhesion strength of the run (kBT): cells touch inside the attractive well, r < "
                        "(26/7)^(1/6) sigma (0.747 um); 0 = repulsive only, no contacts (doc/gel-analysis.md)")
    p.add_argument("--sigma", type=positive_float, default=0.6, help="LJ sigma of the adhesion (default 0.6 um)")
    p.add_argument("--rc", type=positive_float, default=1.2, help="adhesion cut-off (default 1.2 um)")
    p.add_argument("--cutoff", type=positive_float, default=None,
                   help="a plain vertex contact distance instead of --eps")


def _rule(a):
    """The contact rule of --eps/--sigma/--rc (userrbc.gel.contact), or the plain --cutoff distance."""
    from .contact import contact_rule
    if a.cutoff is not None:
        return a.cutoff
    if a.eps is None:
        raise ValueError("give the run's adhesion strength --eps (kBT), or a plain contact distance --cutoff")
    return contact_rule(a.eps, a.sigma, a.rc)


def _frames(a):
    from . import dumps
    frames, F = dumps.load_cells(a.dump, a.template, every=a.every)
    n_all = len(frames)
    if a.frames is not None:
        frames = frames[a.frames]
    if not frames:
        raise ValueError(f"no frames selected ({n_all} frames in {a.dump}"
                         + (f", --every {a.every}" if a.every != 1 else "") + ")")
    for f in frames:
        bad = ~np.isfinite(np.asarray(f.X, dtype=float))
        if bad.any():
            cell, vert = (np.argwhere(bad.any(axis=-1))[0][:2] if bad.ndim == 3 else (np.argwhere(bad)[0][0], 0))
            mol = int(np.asarray(f.mol)[cell]) if getattr(f, "mol", None) is not None else int(cell) + 1
            raise ValueError(f"{a.dump}: frame at step {f.step} has a non-finite position (NaN or inf) "
                             f"in molecule {mol}, vertex {int(vert) + 1}")
        if not np.all(np.isfinite(np.asarray(f.L, dtype=float))) or not np.all(np.asarray(f.L) > 0):
            raise ValueError(f"{a.dump}: frame at step {f.step} has an invalid box {list(np.asarray(f.L))}")
    return frames, F


def _emit(a, obj):
    from .analyse import _json_default
    obj = json_clean(obj)    # NaN/inf -> null: the output is valid JSON
    text = json.dumps(obj, indent=1, sort_keys=True, default=_json_default, allow_nan=False)
    if a.output:
        with open(a.output, "w") as fh:
            fh.write(text + "\n")
    if not getattr(a, "quiet", False):
        short = {k: v for k, v in obj.items() if not isinstance(v, (list, dict))} if isinstance(obj, dict) else obj
        sys.stdout.write(json.dumps(short, indent=1, sort_keys=True, default=_json_default, allow_nan=False) + "\n")


def register_cli(subparsers) -> None:
    g = subparsers.add_parser("gel", help="gel-structure analysis of suspension dumps: pores, percolation, ...",
                              description="Analyses of RBC suspensions from LAMMPS dumps (doc/gel-analysis.md).")
    from ..cli import OneLineParser
    sub = g.add_subparsers(dest="gel_command", metavar="<analysis>", parser_class=OneLineParser)

    p = sub.add_parser("pores", help="chord lengths outside the cells on xy slices (pore sizes)")
    _common(p)
    p.add_argument("--slices", type=positive_int, default=10, help="xy slices per frame (default 10)")
    p.add_argument("--lines", type=positive_int, default=100,
                   help="lines along x and along y per slice (default 100)")
    p.add_argument("--with-spanning", action="store_true",
                   help="count lines that meet no cell as chords of the box length (old convention)")
    p.add_argument("--gap", type=nonneg_float, default=None,
                   help="contact-gap distance: space between two cells closer than this is not a pore "
                        "(default (26/7)^(1/6) sigma = 0.747 um; 0 = off)")
    p.add_argument("--oblique", action="store_true",
                   help="lines along the lattice directions (3,2) and (-2,3) instead of x and y: closed lines "
                        "3.6 box lengths long, whose chords the box does not cut (gel.pores, 'Oblique lines')")
    p.add_argument("--csv", default=None, help="write every chord (step, direction, z, position, start, length)")
    p.add_argument("--png", default=None, help="draw the pore-size distribution")
    p.set_defaults(func=_pores)

    p = sub.add_parser("percolation", help="contact clusters and their periodic wrapping; p_phi")
    _common(p)
    _contact_args(p)
    p.set_defaults(func=_perc)

    p = sub.add_parser("shape", help="gyration tensors, asphericity, rouleau stacking and nematic order")
    _common(p)
    _contact_args(p)
    p.add_argument("--max-angle", type=nonneg_float, default=30.0, help="face-to-face tolerance in degrees (default 30)")
    p.set_defaults(func=_shape)

    p = sub.add_parser("structure", help="void structure factor S(q) and correlation length (FFT)")
    _common(p)
    p.add_argument("--grid", type=positive_int, default=128, help="grid points per box edge (default 128)")
    p.add_argument("--png", default=None, help="plot S(q) and C(r)")
    p.set_defaults(func=_structure)

    p = sub.add_parser("permeability", help="k from a fix ave/time file of the sedimentation velocities")
    p.add_argument("sed", help="fix ave/time file (# TimeStep v_vrbc v_vfl)")
    p.add_argument("--case", default=None, help="case.json with phi, eta, n_vertices, n_fluid, f_rbc, f_fl, volume")
    for k in ("phi", "eta", "n_vertices", "n_fluid", "f_rbc", "f_fl", "volume"):
        p.add_argument("--" + k.replace("_", "-"), type=nonneg_float if k == "phi" else positive_float, default=None)
    p.add_argument("--discard", type=fraction, default=0.2, help="transient fraction to drop (default 0.2)")
    p.add_argument("--blocks", type=positive_int, default=10, help="blocks for the error bar (default 10)")
    p.add_argument("--gradient", choices=("seed", "drag"), default="seed")
    _common(p, dump=False)
    p.set_defaults(func=_perm)

    p = sub.add_parser("snapshot", help="PNG of a slab of cells seen along z (Fig. 4a-c)")
    _common(p)
    p.add_argument("--z0", type=finite_float, default=None, help="slab bottom (default: centred)")
    p.add_argument("--thickness", type=positive_float, default=10.0, help="slab thickness in um (default 10)")
    p.add_argument("--colour", choices=("cell", "cluster", "largest"), default="cell",
                   help="colour by cell, by contact cluster, or the largest cluster red and the rest grey")
    _contact_args(p)
    p.add_argument("--png", required=True)
    p.set_defaults(func=_snapshot)

    p = sub.add_parser("slice", help="PNG of a z slice with its chords drawn (Supp. Fig. 1)")
    _common(p)
    p.add_argument("--z", type=finite_float, default=None, help="slice height (default: box centre)")
    p.add_argument("--lines", type=positive_int, default=40)
    p.add_argument("--png", required=True)
    p.set_defaults(func=_slice)

    p = sub.add_parser("movie", help="join image frames (dump image) into an MP4 with ffmpeg")
    p.add_argument("frames", help="glob pattern of the frames, e.g. 'run/img.*.png'")
    p.add_argument("-o", "--output", required=True)
    p.add_argument("--fps", type=positive_int, default=10)
    p.set_defaults(func=_movie)

    p = sub.add_parser("analyse", help="all analyses and pictures of one run directory (case.json, dumps)")
    p.add_argument("case_dir")
    p.add_argument("--discard", type=fraction, default=0.5, help="transient fraction of frames to drop (default 0.5)")
    p.add_argument("--every", type=positive_int, default=1)
    p.add_argument("--slices", type=positive_int, default=10)
    p.add_argument("--lines", type=positive_int, default=100)
    p.add_argument("--grid", type=positive_int, default=96)
    p.add_argument("--no-figures", action="store_true")
    p.set_defaults(func=_analyse)

    p = sub.add_parser("figures", help="tables and figures over a finished sweep directory")
    p.add_argument("sweep_dir")
    p.add_argument("--reanalyse", action="store_true", help="redo every case's analysis")
    p.add_argument("--discard", type=fraction, default=0.5)
    p.add_argument("--no-figures", action="store_true")
    p.set_defaults(func=_figures)

    p = sub.add_parser("claims", help="the paper's claims tested on a sweep report: claims.md, claims.csv")
    p.add_argument("report_dir", help="a sweep's report/ directory (with replicas.csv)")
    p.add_argument("--static", default=None, metavar="REPORT_DIR",
                   help="report/ of a static sweep (e.g. the gel stage of the two-stage protocol): its groups "
                        "count as '<group> static'")
    p.add_argument("--also", action="append", default=[], metavar="REPORT_DIR",
                   help="report/ whose groups are used where report_dir has none of that name (repeatable)")
    p.add_argument("-o", "--output", default=None, help="output directory (default: report_dir)")
    p.set_defaults(func=_claims)
    g.set_defaults(func=lambda a: (g.print_help(sys.stderr), 2)[1])


def _pores(a):
    from . import pores, plots
    frames, F = _frames(a)
    dirs = pores.OBLIQUE_DIRECTIONS if a.oblique else (0, 1)
    samples = [pores.pore_chords(f.X, F, f.L, n_slices=a.slices, n_lines=a.lines, step=f.step, gap=a.gap,
                                 directions=dirs) for f in frames]
    s = pores.summarise(samples, spanning=a.with_spanning)
    names = samples[0].direction_names() if samples else {}
    for c, v in s.pop("mean_l_by_direction").items():          # mean_l_x, mean_l_y or mean_l_3,2, mean_l_-2,3
        s[f"mean_l_{names[int(c)]}"] = v
    if a.oblique:
        s.pop("mean_l_x"), s.pop("mean_l_y")
    if a.csv:
        pores.write_chords_csv(samples, a.csv)
    if a.png:
        lengths = np.concatenate([x.length[~x.spanning] for x in samples])
        plots.pore_distributions({os.path.basename(a.dump): lengths}, a.png)
    _emit(a, s)
    return 0


def _perc(a):
    from . import percolation as P
    frames, F = _frames(a)
    rule = _rule(a)
    res = [P.percolation(f.X, f.L, rule, step=f.step) for f in frames]
    out = P.percolation_probability(res)
    out["frames"] = [r.as_dict() for r in res]
    _emit(a, out)
    return 0


def _shape(a):
    from . import shape
    frames, F = _frames(a)
    rule = _rule(a)
    out = [dict(step=f.step, **shape.rouleau_order(f.X, f.L, rule, a.max_angle)) for f in frames]
    keys = [k for k, v in out[0].items() if isinstance(v, (int, float)) and k != "step"]
    summ = {k: float(np.nanmean([o[k] for o in out])) for k in keys}
    summ["frames"] = out
    _emit(a, summ)
    return 0


def _structure(a):
    from . import structure as ST
    frames, F = _frames(a)
    f = frames[-1]
    I = ST.void_field(f.X, F, f.L, a.grid)
    s = ST.structure_summary(I, f.L)
    s["step"] = f.step
    if a.png:
        from .plots import _plt
        plt = _plt()
        fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
        q, S = np.array(s["q"]), np.array(s["S"])
        ax[0].plot(q[1:], S[1:], "-o", ms=2)
        ax[0].set_xlabel("q (1/µm)")
        ax[0].set_ylabel("S(q) of the void field")
        ax[1].plot(s["r"], s["C"], "-o", ms=2)
        ax[1].axhline(0, color="k", lw=0.5)
        ax[1].set_xlabel("r (µm)")
        ax[1].set_ylabel("C(r)")
        ax[1].set_title(f"ξ = {s['correlation_length']:.3g} µm")
        fig.tight_layout()
        fig.savefig(a.png, dpi=150)
        plt.close(fig)
    _emit(a, s)
    return 0


def _perm(a):
    from . import permeability as K
    vals = {}
    if a.case:
        with open(a.case) as fh:
            vals.update(json.load(fh))
    for k in ("phi", "eta", "n_vertices", "n_fluid", "f_rbc", "f_fl", "volume"):
        if getattr(a, k) is not None:
            vals[k] = getattr(a, k)
    miss = [k for k in ("phi", "eta", "n_vertices", "n_fluid", "f_rbc", "f_fl", "volume") if k not in vals]
    if miss:
        raise ValueError("missing " + ", ".join("--" + m.replace("_", "-") for m in miss) + " (or --case)")
    r = K.permeability_from_file(a.sed, vals["phi"], vals["eta"], vals["n_vertices"], vals["n_fluid"],
                                 vals["f_rbc"], vals["f_fl"], vals["volume"], n_blocks=a.blocks,
                                 discard=a.discard, gradient=a.gradient)
    _emit(a, r)
    return 0


def _snapshot(a):
    from . import plots
    frames, F = _frames(a)
    f = frames[-1]
    colours, title = None, f"step {f.step}"
    if a.colour != "cell":
        from . import percolation as P
        r = P.percolation(f.X, f.L, _rule(a), step=f.step)
        colours = plots.cluster_colours(r.labels, largest_only=a.colour == "largest")
        px, py, pz = r.percolates(0)
        title += f": largest cluster {r.largest}/{r.n_cells} cells, wraps x {px} y {py} z {pz}"
    plots.slab_snapshot(f.X, F, f.L, a.png, z0=a.z0, thickness=a.thickness, title=title, colours=colours)
    sys.stdout.write(f"wrote {a.png}\n")
    return 0


def _slice(a):
    from . import plots
    frames, F = _frames(a)
    f = frames[-1]
    z = 0.5 * float(f.L[2]) if a.z is None else a.z
    plots.slice_with_chords(f.X, F, f.L, z, a.png, n_lines=a.lines)
    sys.stdout.write(f"wrote {a.png}\n")
    return 0


def _movie(a):
    from . import plots
    plots.movie(a.frames, a.output, fps=a.fps)
    sys.stdout.write(f"wrote {a.output}\n")
    return 0


def _analyse(a):
    from .analyse import analyse_case
    r = analyse_case(a.case_dir, every=a.every, discard=a.discard, n_slices=a.slices, n_lines=a.lines,
                     grid=a.grid, figures=not a.no_figures)
    po, pe, k = r.get("pores", {}), r.get("percolation", {}), r.get("permeability", {})
    sys.stdout.write(f"{a.case_dir}: {r.get('n_frames_total', 0)} frames; <l> = {po.get('mean_l', float('nan')):.4g}"
                     f" +- {po.get('sem_l', float('nan')):.2g} um; p_phi = {pe.get('p_phi', float('nan')):.3g}; "
                     f"k = {k.get('k', float('nan')):.4g} +- {k.get('k_err', float('nan')):.2g}\n"
                     f"wrote {os.path.join(a.case_dir, 'analysis', 'analysis.json')}\n")
    return 0


def _claims(a):
    from .claims import evaluate_claims, read_replicas, write_claims
    rows = read_replicas(a.report_dir)
    static = read_replicas(a.static) if a.static else None
    extra = [r for d in a.also for r in read_replicas(d)]
    cl = evaluate_claims(rows, static, extra)
    files = write_claims(cl, a.output or a.report_dir)
    w = max(len(c["claim"]) for c in cl)
    for c in cl:
        sys.stdout.write(f"{c['claim']:{w}s}  {c['verdict']:13s} {c['evidence']}\n")
    sys.stdout.write(f"wrote {files['md']}, {files['csv']}\n")
    return 0


def _figures(a):
    from .analyse import sweep_report
    r = sweep_report(a.sweep_dir, reanalyse=a.reanalyse, figures=not a.no_figures, discard=a.discard)
    sys.stdout.write(f"{len(r['rows'])} cases; wrote {os.path.join(a.sweep_dir, 'report', 'table.csv')}\n")
    for k, v in r["figures"].items():
        sys.stdout.write(f"wrote {v}\n")
    return 0
