#!/usr/bin/env python3
"""The in-situ gel analysis (compute rbc/shape, rbc/clusters, rbc/structure, rbc/pores) equals the Python
analysis (userrbc.gel.shape, .percolation, .structure, .pores) on the same frame: a suspension built by the
sweep's builder (16 um box, phi = 0.25, cells 0.6 um apart, so they touch and form clusters), run 0 under
mpirun -np N, and a constructed rouleau (insitu_stack.in).  Shape, S(q) and the chord lengths (means, void
and gap fractions) to 1e-10, cluster, contact, chord, spanning-line and histogram counts identical.

    check_insitu.py <lmp> <np> [mpirun]
"""
import os
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))

from userrbc.gel import contact as C          # noqa: E402
from userrbc.gel import dumps as D            # noqa: E402
from userrbc.gel import percolation as P      # noqa: E402
from userrbc.gel import pores as PO           # noqa: E402
from userrbc.gel import shape as SH           # noqa: E402
from userrbc.gel import structure as ST       # noqa: E402

lmp, nproc = os.path.abspath(sys.argv[1]), int(sys.argv[2])
mpirun = sys.argv[3] if len(sys.argv) > 3 else "mpirun"
EPS, SIGMA, RC, GRID = 2.5, 0.6, 1.2, 32
NSLICES, NLINES, PBINS, PHMAX = 10, 100, 40, 20.0
failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures.append(what)


def read_ave(path):
    """The single block of a fix ave/time mode-vector file: array (rows, columns) without the row index."""
    rows = [ln.split() for ln in open(path) if ln.strip() and not ln.startswith("#")]
    n = int(rows[0][1])
    return np.array([[float(v) for v in r[1:]] for r in rows[1:1 + n]])


def close(a, b, tol=1e-10):
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = max(1.0, float(np.max(np.abs(b))) if b.size else 1.0)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= tol * scale))


def frame(d, setup):
    """run in.insitu in d with the frame of tests/integration/<setup>; returns the Python-side results"""
    here = os.path.join(ROOT, "tests", "integration")
    cmd = [mpirun, "-np", str(nproc), lmp, "-in", os.path.join(here, "in.insitu"),
           "-var", "setup", os.path.join(here, setup), "-var", "rbc_root", ROOT,
           "-var", "data", "data.suspension", "-var", "grid", str(GRID), "-var", "eps", str(EPS),
           "-var", "sigma", str(SIGMA), "-var", "rc", str(RC), "-var", "nslices", str(NSLICES),
           "-var", "nlines", str(NLINES), "-var", "pbins", str(PBINS), "-var", "phmax", str(PHMAX), "-log", "log.insitu", "-screen", "none"]
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=d, timeout=600)
    if r.returncode:
        log = open(os.path.join(d, "log.insitu")).read() if os.path.exists(os.path.join(d, "log.insitu")) else ""
        sys.exit(f"LAMMPS failed ({r.returncode}):\n{r.stdout[-1000:]}{r.stderr[-1000:]}\n{log[-2000:]}")

    tmpl = os.path.join(ROOT, "potentials", "rbc_500.mol")
    frames, F = D.load_cells(os.path.join(d, "dump.cells"), tmpl)
    fr = frames[0]
    X, L = fr.X, fr.L
    raw = next(D.read_dump(os.path.join(d, "dump.cells")))
    Praw = np.column_stack([raw.columns["x"], raw.columns["y"], raw.columns["z"]])
    nc = len(X)
    print(f"frame {setup}: {nc} cells, box {L.tolist()}, {nproc} rank(s)")

    # ---- compute rbc/shape against userrbc.gel.shape
    cells = read_ave(os.path.join(d, "shape_cells.txt"))
    vec = read_ave(os.path.join(d, "shape_vector.txt"))[:, 0]
    sd = SH.shape_descriptors(X)
    check(cells.shape == (nc, 16), f"rbc/shape array has {nc} rows of 16 columns ({cells.shape})")
    check(np.array_equal(cells[:, 0], fr.mol.astype(float)), "rows are the cells in molecule-ID order")
    check(close(cells[:, 1:4], sd["lambda"]), "gyration eigenvalues lambda1..3 to 1e-10")
    check(close(cells[:, 4], sd["rg"]), "radius of gyration to 1e-10")
    check(close(cells[:, 5], sd["asphericity"]) and close(cells[:, 6], sd["acylindricity"])
          and close(cells[:, 7], sd["kappa2"]), "asphericity, acylindricity, kappa2 to 1e-10")
    dots = np.abs(np.einsum("ij,ij->i", cells[:, 8:11], sd["axis"]))
    check(bool(np.all(np.abs(dots - 1) < 1e-10)), f"disc axes agree (min |n.n'| = {dots.min():.15f})")
    cen = np.mod(sd["centroid"], L)
    dc = cells[:, 11:14] - raw.lo - cen
    dc -= np.round(dc / L) * L
    check(bool(np.all(np.abs(dc) < 1e-10 * L.max())), "centroids (in the box) to 1e-10")
    rule = C.contact_rule(EPS, SIGMA, RC)
    ro = SH.rouleau_order(X, L, cutoff=rule)
    expect = [nc, ro["rg_mean"], ro["asphericity_mean"], ro["acylindricity_mean"], ro["kappa2_mean"],
              ro["nematic_all"], ro["nematic_in_clusters"] if np.isfinite(ro["nematic_in_clusters"]) else 0.0,
              ro["face_to_face_pairs"], ro["face_to_face_per_cell"], ro["fraction_in_rouleaux"], ro["n_rouleaux"],
              ro["mean_rouleau_size"], ro["max_rouleau_size"]]
    check(close(vec, expect), f"rbc/shape vector (means, nematic order, rouleaux) = Python:\n      {vec.tolist()}\n"
                              f"      {expect}")

    # ---- compute rbc/clusters against userrbc.gel.percolation
    res = P.percolation(X, L, rule)
    cv = read_ave(os.path.join(d, "clusters_vector.txt"))[:, 0]
    cc = read_ave(os.path.join(d, "clusters_cells.txt"))
    px, py, pz = res.percolates(0)
    expect = [nc, len(res.sizes), res.largest, res.largest / nc, px, py, pz, px and py, res.wrap_dimension(0),
              res.n_contacts, nc / len(res.sizes)]
    check(np.array_equal(cv, np.array(expect, float)), f"rbc/clusters vector = Python:\n      {cv.tolist()}\n"
                                                        f"      {[float(v) for v in expect]}")
    check(np.array_equal(cc[:, 1], res.labels.astype(float)), "cluster label of every cell identical")
    check(np.array_equal(cc[:, 2], res.sizes[res.labels].astype(float)), "cluster size of every cell identical")
    check(res.n_contacts > 0 and len(res.sizes) < nc, f"the frame has contacts ({res.n_contacts}) and clusters")
    info = {"sizes": res.sizes.tolist(), "percolates": (px, py, pz), "wrap_dimension": res.wrap_dimension(0),
            "face_to_face_pairs": ro["face_to_face_pairs"], "max_rouleau_size": ro["max_rouleau_size"]}

    # ---- compute rbc/structure against userrbc.gel.structure.vertex_structure_factor
    q, S, cnt = ST.vertex_structure_factor(Praw, L, GRID, lo=raw.lo)
    sq = read_ave(os.path.join(d, "structure_sq.txt"))
    sv = read_ave(os.path.join(d, "structure_vector.txt"))[:, 0]
    ok = sq.shape == (len(q), 3)
    check(ok, f"rbc/structure has {len(q)} shells ({sq.shape})")
    if ok:
        check(close(sq[:, 0], q), "shell q to 1e-10")
        check(np.array_equal(sq[:, 2], cnt.astype(float)), "modes per shell identical")
        good = cnt > 0
        check(close(sq[good, 1], S[good]), f"S(q) to 1e-10 (max |S| {np.nanmax(S):.4g})")
        ipk = np.nonzero(good & (q > 0))[0][np.argmax(S[good & (q > 0)])]
        check(abs(sv[0] - q[ipk]) < 1e-12 and sv[2] == len(Praw), f"peak q = {sv[0]:.6g}, {int(sv[2])} vertices")

    # ---- compute rbc/pores against userrbc.gel.pores (with the default contact gaps, and without)
    for tag, gap in (("pores", None), ("pores0", 0.0)):
        smp = PO.pore_chords(X, F, L, n_slices=NSLICES, n_lines=NLINES, gap=gap)
        sm = PO.summarise([smp])
        pv = read_ave(os.path.join(d, f"{tag}_vector.txt"))[:, 0]
        ph = read_ave(os.path.join(d, f"{tag}_hist.txt"))
        fin = smp.length[~smp.spanning]
        edges = np.arange(PBINS + 1) * (PHMAX / PBINS)
        cnt, _ = np.histogram(fin, bins=edges)
        nan0 = lambda v: 0.0 if not np.isfinite(v) else v          # noqa: E731
        counts = [sm["n_chords"], sm["n_spanning"], sm["n_lines"], sm["n_gap_chords"], sm["n_cut_chords"],
                  sm["bad_lines"], int(np.sum(fin > edges[-1]))]
        got = [pv[1], pv[2], pv[3], pv[9], pv[10], pv[15], pv[17]]
        label = f"rbc/pores ({'gap %.4g' % sm['gap_distance'] if sm['gap_distance'] > 0 else 'no gaps'})"
        check(np.array_equal(np.array(got, float), np.array(counts, float)),
              f"{label}: chords, spanning lines, lines, gap and cut chords, bad lines, beyond hmax identical:\n"
              f"      {[int(v) for v in got]}\n      {counts}")
        lengths = [nan0(sm["mean_l"]), sum(s.void_length for s in [smp]), sm["cauchy_l"], sm["spanning_fraction"],
                   sm["void_line_fraction"], sm["gap_line_fraction"], nan0(sm["mean_l_x"]), nan0(sm["mean_l_y"]),
                   nan0(sm["mean_l_with_spanning"]), nan0(sm["std_l"]), sm["gap_distance"]]
        gotl = [pv[0], pv[4], pv[5], pv[6], pv[7], pv[8], pv[11], pv[12], pv[13], pv[14], pv[16]]
        rel = [abs(a - b) / max(abs(b), 1e-300) if b else abs(a) for a, b in zip(gotl, lengths)]
        check(max(rel) <= 1e-10, f"{label}: <l> {pv[0]:.12g} (Python {lengths[0]:.12g}), void length, Cauchy, "
                                 f"fractions, <l>_x, <l>_y, std to 1e-10 relative (max {max(rel):.2g})")
        check(ph.shape == (PBINS, 3) and np.array_equal(ph[:, 2], cnt.astype(float)),
              f"{label}: histogram counts identical ({int(ph[:, 2].sum())} chords in {PBINS} bins)")
        if ph.shape == (PBINS, 3) and cnt.sum():
            e, dens = PO.histogram(fin, bins=edges)
            check(close(ph[:, 1], dens) and close(ph[:, 0], 0.5 * (edges[1:] + edges[:-1])),
                  f"{label}: histogram density and bin centres to 1e-10")
        info[tag] = sm
    return info


with tempfile.TemporaryDirectory() as d:
    # a frame of the sweep: the builder's packing at phi = 0.25, cells 0.6 um apart
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "python"))
    r = subprocess.run([sys.executable, "-m", "userrbc", "suspension", "-o", d, "--box", "16", "--phi", "0.25",
                        "--eps", str(EPS), "--seed", "11", "--quiet"], capture_output=True, text=True, env=env)
    if r.returncode:
        sys.exit("builder failed: " + r.stderr[-2000:])
    frame(d, "insitu_data.in")
with tempfile.TemporaryDirectory() as d:
    # constructed: a rouleau of 4 wrapping z, a rim-to-rim pair, a lone cell (insitu_stack.in)
    info = frame(d, "insitu_stack.in")
    check(info["sizes"] == [4, 2, 1] and info["percolates"] == (False, False, True) and info["wrap_dimension"] == 1,
          f"constructed frame: clusters 4, 2, 1, the rouleau wraps z only "
          f"({ {k: v for k, v in info.items() if not k.startswith('pores')} })")
    check(info["face_to_face_pairs"] == 4 and info["max_rouleau_size"] == 4,
          "constructed frame: 4 face-to-face pairs (the periodic one included), one rouleau of 4")
    # the discs of the rouleau and the rim-to-rim pair are 0.6 um apart, below the gap distance 0.747 um: the
    # space between their rims is a contact gap, not a pore
    g, g0 = info["pores"], info["pores0"]
    check(g["n_gap_chords"] > 0 and g["gap_line_fraction"] > 0 and g["void_line_fraction"] < g0["void_line_fraction"],
          f"constructed frame: the rim gaps are not pores ({g['n_gap_chords']} chords entirely in gaps, "
          f"{g['n_cut_chords']} cut, gap line fraction {g['gap_line_fraction']:.4g})")

if failures:
    sys.exit(f"{len(failures)} check(s) failed: " + "; ".join(f.splitlines()[0] for f in failures))
print(f"in-situ analysis = Python analysis on {nproc} rank(s)")
