"""Suspension builder: hematocrit 0.35 in a (25 um)^3 box without overlapping cells (exact test, periodic),
fluid only outside the cells, the data file and deck, the fibrinogen map, the command line."""

import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

from userrbc import suspension as S
from userrbc.gel import geometry as G

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
from _pyenv import PYTHON, env as _env  # noqa: E402
ENV = _env()


@pytest.fixture(scope="module")
def susp035():
    return S.build_suspension(box=25.0, phi=0.35, kind="rbc", fluid_density=1.0, seed=3, check=True)


def test_phi035_box25_no_overlaps(susp035):
    s = susp035
    T = s.template
    assert s.n_cells == round(0.35 * 25 ** 3 / T.volume) == 59
    assert s.phi == pytest.approx(0.35, abs=0.5 * T.volume / 25 ** 3)
    ov = s.info["overlap_check"]
    assert ov["n_vertices_inside"] == 0 and ov["n_edge_crossings"] == 0
    assert ov["n_pairs_checked"] > 100                      # the check saw many close pairs
    assert ov["min_vertex_distance"] >= 0.6 - 1e-9           # the gap (= sigma)
    # cells are rigid copies of the template (stress-free shape)
    X = s.cells
    d = X - X.mean(axis=1, keepdims=True)
    G0 = np.einsum("cvi,cvj->cij", d, d)
    assert np.allclose(np.linalg.eigvalsh(G0), np.linalg.eigvalsh(G0[0])[None], rtol=1e-9)
    # independent check on a grid: no point inside two cells, total inside fraction = phi
    L = s.L
    nc, nv, _ = X.shape
    Vf = X.reshape(-1, 3)
    F = (T.faces[None] + (np.arange(nc) * nv)[:, None, None]).reshape(-1, 3)
    n = 80
    g = G.LineGrid.regular(0, L, n, n)
    ln, t, sg = G.line_crossings(Vf, F, L, g)
    xs = (np.arange(n) + 0.5) * L[0] / n
    depth = G.depth_on_lines(ln, t, sg, g.n, L[0], np.repeat(np.arange(g.n), n), np.tile(xs, g.n))
    assert depth.min() == 0 and depth.max() == 1
    assert np.mean(depth) == pytest.approx(s.phi, abs=0.01)
    # orientations: no preferred axis (nematic order of N random axes is ~ N^-1/2)
    assert s.info["nematic_order_of_cell_axes"] < 0.35


def test_fluid_outside_cells(susp035):
    s = susp035
    P = s.fluid
    # the lattice points outside the cells, minus the few within FLUID_GAP = 0.1 um of a vertex: bounce-back
    # membranes keep the plasma at its full density in the whole free volume (the WCA wall's 0.4-um gap left
    # about 70 % of it, below)
    assert 0.97 < len(P) / ((1 - s.phi) * 25 ** 3) < 1.01
    assert np.all((P >= 0) & (P < s.L))
    rng = np.random.default_rng(0)
    sub = P[rng.choice(len(P), 300, replace=False)]
    T = s.template
    inside = np.zeros(len(sub), bool)
    for X in s.cells:
        c = X.mean(axis=0)
        d = G.min_image(sub - c, s.L)
        near = np.linalg.norm(d, axis=1) < T.bounding_radius + 0.1
        if near.any():
            inside[near] |= G.points_in_mesh(c + d[near], X, T.faces) > 0.5
    assert not inside.any()
    from scipy.spatial import cKDTree
    w = s.cells.reshape(-1, 3) % s.L
    dist, _ = cKDTree(w, boxsize=s.L).query(P % s.L)
    assert dist.min() >= S.FLUID_GAP
    # the gap of the WCA wall (-var wall wca): nothing inside its sigma, about 30 % of the free volume empty
    out, _ = S.place_fluid(s.cells, T.faces, s.L, 1.0, rng, gap=S.FLUID_GAP_WCA)
    assert 0.6 < len(out) / ((1 - s.phi) * 25 ** 3) < 0.8
    assert cKDTree(w, boxsize=s.L).query(out % s.L)[0].min() >= 0.4


def test_random_rotations_are_uniform():
    R = S.random_rotations(20000, np.random.default_rng(1))
    assert np.allclose(np.einsum("nij,nkj->nik", R, R), np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(R), 1.0)
    z = R[:, :, 2]
    assert np.allclose(z.mean(axis=0), 0.0, atol=0.02)
    assert np.allclose(np.einsum("ni,nj->ij", z, z) / len(z), np.eye(3) / 3, atol=0.01)


def test_fibrinogen_map_is_the_shared_one():
    from userrbc.esr.predict import FibrinogenEpsilonMap
    m = FibrinogenEpsilonMap()
    for c in (0.0, 180.0, 300.0, 450.0):
        assert S.fibrinogen_to_eps(c) == pytest.approx(float(m.eps(c)))
    assert S.fibrinogen_to_eps(450.0) == pytest.approx(5.0)
    assert S.fibrinogen_to_eps(180.0) == pytest.approx(2.0)
    assert S.fibrinogen_to_eps(300.0, eps_per_mgdl=0.01) == pytest.approx(3.0)
    assert S.fibrinogen_to_eps(200.0, ref_fibrinogen_mgdl=200.0, ref_eps_kbt=2.5) == pytest.approx(2.5)
    with pytest.raises(ValueError):
        S.fibrinogen_to_eps(-1.0)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    d = tmp_path_factory.mktemp("small")
    s = S.build_suspension(box=14.0, phi=0.15, kind="sphere", fluid_density=2.0, seed=5, cytosol=True, eps=2.5)
    files = S.write_suspension(s, str(d))
    return s, files


def test_data_file_layout(small):
    s, files = small
    assert s.n_cells == 3
    text = open(files["data"]).read()
    nv = s.template.nv
    n = s.n_cells
    assert f"{n * nv + len(s.fluid) + len(s.cytosol)} atoms" in text
    assert f"{n * 1494} bonds" in text and f"{n * 996} angles" in text and "3 atom types" in text
    atoms = text.split("Atoms # molecular\n\n")[1].split("\n\nBonds")[0].splitlines()
    A = np.array([[float(v) for v in ln.split()] for ln in atoms])
    assert np.array_equal(A[:, 0], np.arange(1, len(A) + 1))
    memb = A[A[:, 2] == 1]
    assert np.array_equal(memb[:, 1], np.repeat(np.arange(1, n + 1), nv))
    assert set(A[A[:, 2] > 1, 1]) == {0}
    # unwrapped membrane positions (x + i L) reproduce the contiguous cells
    U = memb[:, 3:6] + memb[:, 6:9] * s.L
    assert np.allclose(U.reshape(n, nv, 3), s.cells, atol=2e-8)
    bonds = text.split("\n\nBonds\n\n")[1].split("\n\nAngles")[0].splitlines()
    b = np.array([[int(v) for v in ln.split()] for ln in bonds[:1494 * 2]])
    assert np.array_equal(b[1494:, 1], b[:1494, 1])                   # the same per-edge types in every cell
    assert np.array_equal(b[1494:, 2:] - nv, b[:1494, 2:])
    js = json.load(open(files["json"]))
    assert js["n_cells"] == n and js["overlap_check"]["n_vertices_inside"] == 0


def test_deck_uses_the_styles(small):
    """The builder writes the case's variables; the deck is the plain examples/sweep/in.suspension."""
    from userrbc import sweep as W

    s, files = small
    deck = open(W.DECK).read()
    for word in ("bond_style      wlc/pow", "dihedral_style  rbc/bend", "rbc/areavolume", "rbc/cell",
                 "sdpd/fluid", "rbc/adhesion", "${template}.coeffs", "${template}.faces", "read_data ${data}",
                 "addforce", "ave/time", "dump.cells", "pair_coeff 1 ${fl} sdpd/fluid", "SUSPENSION_NUMBERS"):
        assert word in deck, word
    v = {ln.split()[1]: ln.split()[3] for ln in open(files["vars"]) if ln.startswith("variable")}
    assert v["template"] == "sphere_500" and v["data"] == "data.suspension" and v["cytosol"] == "1"
    assert v["rbc_V0"] == f"{s.template.volume:.10g}"      # sphere: its own volume
    assert v["eps"] == "2.5" and float(v["phi"]) == pytest.approx(s.phi, abs=1e-6)
    assert json.load(open(files["json"]))["vars"]["template"] == "sphere_500"
    # every variable the builder writes is one the deck (or its parameter file, rbc_*) defines
    assert {k for k in v if not k.startswith("rbc_")} <= set(W.deck_defaults())
    with pytest.raises(ValueError, match="unknown deck variable 'nstep'"):
        W.case_vars(s, nstep=10)


@pytest.mark.skipif(shutil.which("lmp") is None, reason="LAMMPS binary lmp not installed")
def test_stock_lammps_reads_the_data_file(small, tmp_path):
    s, files = small
    inp = tmp_path / "in.read"
    inp.write_text(f"""units lj
atom_style molecular
boundary p p p
read_data {files['data']}
bond_style zero
bond_coeff *
angle_style zero
angle_coeff *
dihedral_style zero
dihedral_coeff *
pair_style zero 1.0
pair_coeff * *
group memb type 1
compute cm memb com
variable nm equal count(memb)
thermo_style custom step atoms v_nm c_cm[1] c_cm[2] c_cm[3]
run 0
""")
    r = subprocess.run(["lmp", "-in", str(inp), "-log", "none", "-echo", "none"], capture_output=True, text=True,
                       cwd=tmp_path, timeout=300)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    line = [ln for ln in r.stdout.splitlines() if ln.strip().startswith("0 ")][0].split()
    assert int(line[1]) == s.n_cells * 500 + len(s.fluid) + len(s.cytosol)
    assert int(float(line[2])) == s.n_cells * 500
    com = s.cells.reshape(-1, 3).mean(axis=0)
    assert np.allclose([float(v) for v in line[3:6]], com, atol=1e-5)   # LAMMPS unwraps with the image flags


def test_cli(tmp_path):
    out = tmp_path / "cli"
    r = subprocess.run([PYTHON, "-m", "userrbc", "suspension", "--box", "12", "--phi", "0.1", "--fibrinogen", "360",
                        "--fluid-density", "1", "-o", str(out), "--quiet"], capture_output=True, text=True, env=ENV)
    assert r.returncode == 0, r.stderr
    js = json.load(open(out / "suspension.json"))
    assert js["params"]["eps"] == pytest.approx(4.0) and js["params"]["fibrinogen_mgdl"] == 360
    assert (out / "data.suspension").exists() and (out / "case.vars").exists()
    r = subprocess.run([PYTHON, "-m", "userrbc", "suspension", "--phi", "0.9", "-o", str(tmp_path / "x")],
                       capture_output=True, text=True, env=ENV)
    assert r.returncode == 1 and r.stderr.count("\n") == 1 and "phi must be in" in r.stderr
    r = subprocess.run([PYTHON, "-m", "userrbc", "suspension", "--box", "5", "-o", str(tmp_path / "x")],
                       capture_output=True, text=True, env=ENV)
    assert r.returncode == 1 and "smaller than a cell diameter" in r.stderr


def test_jammed_packing_reports_phi_reached():
    T = S.load_template("rbc_500")
    with pytest.raises(S.PackingError, match="jammed"):
        S.pack_cells(T, 6, 10.0, seed=1, gap=0.6, max_iter=10)        # phi = 0.56 in a 10-um box
    pk = S.pack_cells(T, 6, 10.0, seed=1, gap=0.6, max_iter=10, allow_partial=True)
    assert pk.info["jammed"] and 0.3 < pk.info["phi_fraction_reached"] < 1.0


@pytest.mark.skipif(not os.environ.get("USERRBC_SLOW"), reason="slow (about a minute): set USERRBC_SLOW=1")
def test_phi045_demo_box():
    """phi = 0.45 without overlaps (the demo; doc/suspension.md): 39 RBCs in (20 um)^3 with a 0.4-um gap."""
    s = S.build_suspension(box=20.0, phi=0.45, gap=0.4, fluid_density=0.0, seed=1, check=True)
    assert s.n_cells == 39 and s.phi == pytest.approx(0.45, abs=0.01)
    ov = s.info["overlap_check"]
    assert ov["n_vertices_inside"] == 0 and ov["n_edge_crossings"] == 0 and ov["min_vertex_distance"] >= 0.4


def _write_xu_dump(path, frames, L):
    """A LAMMPS text dump of ``id mol type xu yu zu`` (unwrapped, unsorted), as in.gel writes it."""
    with open(path, "w") as fh:
        for step, X in frames:
            nc, nv, _ = X.shape
            flat = X.reshape(-1, 3)
            fh.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{nc * nv}\n"
                     f"ITEM: BOX BOUNDS pp pp pp\n0 {L[0]}\n0 {L[1]}\n0 {L[2]}\nITEM: ATOMS id mol type xu yu zu\n")
            for i in np.random.default_rng(step).permutation(nc * nv):
                fh.write(f"{i + 1} {i // nv + 1} 1 {flat[i, 0]:.8f} {flat[i, 1]:.8f} {flat[i, 2]:.8f}\n")


def test_refill_from_dump_keeps_the_deformed_cells(tmp_path):
    """Stage 2 of the two-stage protocol: the cells of a dump frame, as they are, with fluid placed around (and
    inside) them; the frame is chosen by step; a dump of another template is refused."""
    s = S.build_suspension(box=14.0, phi=0.15, kind="rbc", fluid_density=0.0, seed=2, check=False)
    X0 = s.cells.copy()
    X1 = X0.copy()
    X1[0] = X1[0].mean(axis=0) + 0.8 * (X1[0] - X1[0].mean(axis=0))     # one cell shrunk: "deformed"
    X1[1] += np.array([14.0, 0.0, -14.0])                                   # one cell a box image away
    dump = tmp_path / "dump.cells.0"
    _write_xu_dump(dump, [(0, X0), (500, X1)], s.L)
    r = S.refill_suspension(str(dump), fluid_density=1.0, cytosol=True, eps=2.5)
    assert r.n_cells == s.n_cells and r.params["from_step"] == 500 and r.params["eps"] == 2.5
    c = np.array([G.min_image(a.mean(axis=0) - b.mean(axis=0), s.L) for a, b in zip(r.cells, X1)])
    assert np.abs(c).max() < 1e-6                                           # same cells, same shapes
    assert np.allclose(r.cells[0] - r.cells[0].mean(axis=0), X1[0] - X1[0].mean(axis=0), atol=1e-6)
    assert np.allclose(r.L, s.L) and len(r.fluid) > 0 and len(r.cytosol) > 0
    # no plasma inside a cell, cytosol inside one: the shrunk cell holds less cytosol than an intact one
    inside = np.zeros(len(r.fluid), bool)
    per_cell = np.zeros(r.n_cells)
    for k, X in enumerate(r.cells):
        c0 = X.mean(axis=0)
        d = G.min_image(r.fluid - c0, r.L)
        inside |= G.points_in_mesh(c0 + d, X, r.template.faces) > 0.5
        dc = G.min_image(r.cytosol - c0, r.L)
        per_cell[k] = np.sum(G.points_in_mesh(c0 + dc, X, r.template.faces) > 0.5)
    assert not inside.any() and per_cell.sum() == len(r.cytosol)
    assert per_cell[0] < 0.7 * np.median(per_cell[1:])
    first = S.refill_suspension(str(dump), fluid_density=1.0, step=0)
    assert first.params["from_step"] == 0 and np.allclose(first.cells[0], X0[0], atol=1e-6)
    files = S.write_suspension(r, str(tmp_path / "out"))
    assert "variable cytosol index 1" in " ".join(open(files["vars"]).read().split())
    sph = tmp_path / "dump.sphere"
    _write_xu_dump(sph, [(0, X0[:, :400])], s.L)
    with pytest.raises(ValueError):
        S.refill_suspension(str(sph), fluid_density=1.0)
