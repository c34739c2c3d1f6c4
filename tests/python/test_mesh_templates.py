"""Tests of the template files in potentials/ and of the `template` subcommand."""

import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

from userrbc import mesh as M
from userrbc import templates as T

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
POT = os.path.join(ROOT, "potentials")
from _pyenv import PYTHON, env as _env  # noqa: E402
ENV = _env()


def run_cli(*args, cwd=None):
    return subprocess.run([PYTHON, "-m", "userrbc", *args], capture_output=True, text=True, env=ENV, cwd=cwd)


def _read(p):
    with open(p, "rb") as fh:
        return fh.read()


@pytest.fixture(scope="module")
def regenerated(tmp_path_factory):
    d = tmp_path_factory.mktemp("regen")
    r = run_cli("template", "--shape", "rbc", "--nv", "500", "--units", "um", "-o", str(d / "rbc_500.mol"))
    assert r.returncode == 0, r.stderr
    r = run_cli("template", "--shape", "sphere", "--nv", "500", "-o", str(d / "sphere_500.mol"))
    assert r.returncode == 0, r.stderr
    return d


@pytest.mark.parametrize("stem", ["rbc_500", "sphere_500"])
@pytest.mark.parametrize("ext", [".mol", ".coeffs", ".faces", ".json"])
def test_regeneration_reproduces_committed(regenerated, stem, ext):
    committed = os.path.join(POT, stem + ext)
    assert os.path.exists(committed), f"{committed} missing: run python -m userrbc template --standard potentials"
    assert _read(regenerated / (stem + ext)) == _read(committed), \
        f"{stem}{ext} differs from the committed file (regenerate with: python -m userrbc template --standard potentials)"


@pytest.mark.parametrize("stem", [s for s, _ in T.STANDARD_TEMPLATES])
def test_committed_sets_exist_and_small(stem):
    for ext in (".mol", ".coeffs", ".faces", ".json"):
        p = os.path.join(POT, stem + ext)
        assert os.path.exists(p)
        assert os.path.getsize(p) < 500_000


def _load(stem):
    mol = T.read_molecule(os.path.join(POT, stem + ".mol"))
    with open(os.path.join(POT, stem + ".json")) as fh:
        meta = json.load(fh)
    coeffs = [ln.split() for ln in open(os.path.join(POT, stem + ".coeffs")) if ln.startswith("bond_coeff")]
    faces = [ln.split() for ln in open(os.path.join(POT, stem + ".faces")) if ln.strip() and ln[0] != "#"]
    return mol, meta, coeffs, faces


@pytest.mark.parametrize("stem,shape,nv", [("rbc_500", "rbc", 500), ("sphere_500", "sphere", 500),
                                           ("rbc_162", "rbc", 162), ("rbc_1000", "rbc", 1000)])
def test_template_conventions(stem, shape, nv):
    mol, meta, coeffs, faces = _load(stem)
    x = mol["coords"]
    assert x.shape == (nv, 3)
    assert np.all(mol["types"][:, 1] == 1) and np.all(mol["molecules"][:, 1] == 1)
    b, a, d = mol["bonds"], mol["angles"], mol["dihedrals"]
    ne, nf = 3 * nv - 6, 2 * nv - 4
    assert b.shape == (ne, 4) and a.shape == (nf, 5) and d.shape == (ne, 6)
    # IDs and types: stress-free, type = index + 1; one dihedral type
    assert np.array_equal(b[:, 0], np.arange(1, ne + 1)) and np.array_equal(b[:, 1], np.arange(1, ne + 1))
    assert np.array_equal(a[:, 0], np.arange(1, nf + 1)) and np.array_equal(a[:, 1], np.arange(1, nf + 1))
    assert np.all(d[:, 1] == 1)
    f = a[:, 2:5] - 1
    e = b[:, 2:4] - 1
    # bonds = the edges of the faces
    assert np.array_equal(M.edges(f), np.sort(e, axis=1)[np.lexsort((e.max(1), e.min(1)))])
    M.check_mesh(x, f)                             # closed, consistent, outward (signed volume > 0)
    # dihedrals: F1 = (i1, i2, i3) and F2 = (i4, i3, i2) are faces with their file orientation
    fs = {tuple(np.roll(t, -int(np.argmin(t)))) for t in f.tolist()}
    for i1, i2, i3, i4 in (d[:, 2:6] - 1).tolist():
        for t in ((i1, i2, i3), (i4, i3, i2)):
            t = list(t)
            r = t.index(min(t))
            assert tuple(t[r:] + t[:r]) in fs
    # shared edges cover every bond once
    assert np.array_equal(np.sort(np.sort(d[:, 3:5] - 1, axis=1), axis=0), np.sort(np.sort(e, axis=1), axis=0))
    # coefficients: l0 of bond type n = its length in the file (10 significant digits)
    assert len(coeffs) == ne
    l_file = np.linalg.norm(x[e[:, 1]] - x[e[:, 0]], axis=1)
    for n, c in enumerate(coeffs):
        assert c[0] == "bond_coeff" and int(c[1]) == n + 1
        assert c[2:] == ["${rbc_kBT}", "${rbc_p}", c[4], "${rbc_x0}", "${rbc_m}"]
    l0 = np.array([float(c[4]) for c in coeffs])
    assert np.allclose(l0, l_file, rtol=1e-8, atol=0)
    # faces file: face_type i j k A0
    assert len(faces) == nf
    fa = np.array([[float(v) for v in r] for r in faces])
    assert np.array_equal(fa[:, 0], np.arange(1, nf + 1))
    assert np.array_equal(fa[:, 1:4].astype(int) - 1, f)
    assert np.allclose(fa[:, 4], M.face_areas(x, f), rtol=1e-8, atol=0)
    # metadata
    assert meta["nv"] == nv and meta["shape"] == shape and meta["n_edges"] == ne and meta["n_faces"] == nf
    assert abs(meta["area"] - 133.0) < 1e-6 and abs(M.area(x, f) - 133.0) < 1e-6
    assert abs(meta["volume"] - M.volume(x, f)) < 1e-6
    assert abs(meta["edge_length_mean"] - l_file.mean()) < 1e-8
    s = math.sqrt(3) * (nv - 2)
    assert abs(meta["cos_theta0"] - (s - 5 * math.pi) / (s - 3 * math.pi)) < 1e-9
    if shape == "rbc":
        assert abs(meta["reduced_volume"] - 0.64) < 0.01
    else:
        assert meta["reduced_volume"] > 0.99


def test_nv500_key_numbers():
    meta = _load("rbc_500")[1]
    assert abs(meta["edge_length_mean"] - 0.56) < 0.056
    assert abs(meta["volume"] - 93.0) < 0.93
    assert abs(meta["theta0_deg"] - 6.96) < 0.01


def test_uniform_and_dpd_variants(tmp_path):
    r = run_cli("template", "--shape", "sphere", "--nv", "162", "--mode", "uniform", "-o", str(tmp_path / "u.mol"))
    assert r.returncode == 0, r.stderr
    mol = T.read_molecule(str(tmp_path / "u.mol"))
    assert np.all(mol["bonds"][:, 1] == 1) and np.all(mol["angles"][:, 1] == 1)
    coeffs = [ln for ln in open(tmp_path / "u.coeffs") if ln.startswith("bond_coeff")]
    assert len(coeffs) == 1 and coeffs[0].split()[1] == "1"
    faces = [ln.split() for ln in open(tmp_path / "u.faces") if ln[0] != "#"]
    assert len({r[4] for r in faces}) == 1 and all(r[0] == "1" for r in faces)
    r = run_cli("template", "--shape", "sphere", "--nv", "162", "--units", "dpd", "--length-unit", "0.5",
                "-o", str(tmp_path / "d.mol"))
    assert r.returncode == 0, r.stderr
    r = run_cli("template", "--shape", "sphere", "--nv", "162", "-o", str(tmp_path / "m.mol"))
    xd = T.read_molecule(str(tmp_path / "d.mol"))["coords"]
    xm = T.read_molecule(str(tmp_path / "m.mol"))["coords"]
    assert np.allclose(xd, 2 * xm, rtol=1e-9, atol=1e-9)
    meta = json.load(open(tmp_path / "d.json"))
    assert meta["units"] == "dpd" and meta["length_unit_um"] == 0.5 and abs(meta["area"] - 532.0) < 1e-5


@pytest.mark.parametrize("args,needle", [
    (["--nv", "3"], "at least 4"),
    (["--nv", "0"], "at least 4"),
    (["--shape", "cube"], "unknown shape"),
    (["--mode", "weird"], "unknown mode"),
    (["--units", "dpd"], "--length-unit"),
    (["--units", "furlong"], "unknown units"),
    (["--nv", "abc"], "invalid int"),
    (["--area", "-1"], "area must be positive"),
])
def test_cli_bad_input(tmp_path, args, needle):
    r = run_cli("template", *args, "-o", str(tmp_path / "x.mol"))
    assert r.returncode != 0
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert "error" in lines[0] and needle in lines[0], lines[0]
    assert not (tmp_path / "x.mol").exists()


def test_cli_missing_output():
    r = run_cli("template", "--nv", "12")
    assert r.returncode != 0 and len(r.stderr.strip().splitlines()) == 1 and "-o" in r.stderr


@pytest.mark.skipif(shutil.which("lmp") is None, reason="LAMMPS binary lmp not installed")
def test_lammps_reads_template(tmp_path):
    """Stock LAMMPS loads the molecule file with the box sizes given in the JSON (newton_bond on)."""
    meta = json.load(open(os.path.join(POT, "rbc_500.json")))
    L = meta["lammps"]
    inp = f"""units lj
atom_style molecular
region box block -20 20 -20 20 -20 20
create_box 1 box bond/types {meta['n_bond_types']} angle/types {meta['n_angle_types']} dihedral/types 1 &
  extra/bond/per/atom {L['bonds_per_atom']['newton_on']} extra/angle/per/atom {L['angles_per_atom']['newton_on']} &
  extra/dihedral/per/atom {L['dihedrals_per_atom']['newton_on']} extra/special/per/atom {L['special_per_atom']['total']}
mass 1 1.0
molecule rbc {os.path.join(POT, 'rbc_500.mol')}
create_atoms 0 single 0 0 0 mol rbc 1234
bond_style harmonic
bond_coeff * 1.0 0.5
angle_style zero
angle_coeff *
dihedral_style harmonic
dihedral_coeff 1 1.0 1 1
pair_style zero 1.0
pair_coeff * *
compute b all bond/local dist
compute bb all reduce ave c_b
variable lbar equal c_bb
thermo_style custom step atoms bonds angles dihedrals c_bb
run 0
print "MEANEDGE $(v_lbar:%.10f)"
"""
    (tmp_path / "in.t").write_text(inp)
    r = subprocess.run(["lmp", "-in", "in.t", "-log", "none", "-echo", "none"], capture_output=True, text=True,
                       cwd=tmp_path)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    line = [ln for ln in r.stdout.splitlines() if ln.startswith("MEANEDGE")][0]
    assert abs(float(line.split()[1]) - meta["edge_length_mean"]) < 1e-8
    assert "1494 bonds" in r.stdout or "1494" in r.stdout


# ---- stress-free reference (--stress-free-v) ------------------------------------------------------------------
def test_oblate_reference_geometry():
    m = M.cell_mesh("rbc", 500)
    for v in (0.8, 0.95, 0.99):
        Y, q = M.oblate_reference(m, v)
        assert Y.shape == m.vertices.shape and 0 < q < 1
        assert abs(M.area(Y, m.faces) - M.area(m.vertices, m.faces)) < 1e-9
        assert abs(M.reduced_volume(M.area(Y, m.faces), M.volume(Y, m.faces)) - v) < 1e-9
        # an oblate spheroid about z: x^2 + y^2 over a^2 plus z^2 over c^2 is 1 at every vertex
        a = math.sqrt(np.max(Y[:, 0] ** 2 + Y[:, 1] ** 2 + (Y[:, 2] / q) ** 2))
        r = (Y[:, 0] ** 2 + Y[:, 1] ** 2) / a ** 2 + (Y[:, 2] / (q * a)) ** 2
        assert np.max(np.abs(r - 1.0)) < 1e-9
        M.check_mesh(Y, m.faces)
    # the same material points: a vertex keeps its azimuth and its side (z sign) in the reference
    Y, _ = M.oblate_reference(m, 0.95)
    X = m.vertices
    assert np.allclose(np.arctan2(Y[:, 1], Y[:, 0]), np.arctan2(X[:, 1], X[:, 0]), atol=1e-12)
    assert np.all(np.sign(Y[:, 2]) == np.sign(X[:, 2]))


@pytest.mark.parametrize("v,needle", [(1.5, "out of reach"), (0.0, "out of reach"), ("x", "must be a number")])
def test_oblate_reference_bad_values(v, needle):
    m = M.cell_mesh("rbc", 162)
    with pytest.raises(M.MeshError, match=needle):
        M.oblate_reference(m, v)


def test_stress_free_reference_template_matches_committed(tmp_path):
    r = run_cli("template", "--shape", "rbc", "--nv", "500", "--stress-free-v", "0.95", "-o",
                str(tmp_path / "rbc_500_sf95.mol"))
    assert r.returncode == 0, r.stderr
    for ext in (".mol", ".coeffs", ".faces", ".json"):
        assert _read(tmp_path / ("rbc_500_sf95" + ext)) == _read(os.path.join(POT, "rbc_500_sf95" + ext)), ext
    # coordinates and topology are those of rbc_500; rest lengths and face areas are the spheroid's
    a, b = T.read_molecule(os.path.join(POT, "rbc_500.mol")), T.read_molecule(os.path.join(POT, "rbc_500_sf95.mol"))
    for k in a:
        assert np.array_equal(a[k], b[k]), k
    _, meta, coeffs, faces = _load("rbc_500_sf95")
    ref = meta["stress_free_reference"]
    assert ref["shape"] == "oblate" and ref["reduced_volume"] == 0.95
    assert abs(M.reduced_volume(ref["area"], ref["volume"]) - 0.95) < 1e-8
    Y, _ = M.oblate_reference(M.cell_mesh("rbc", 500), 0.95)
    l0 = M.edge_lengths(Y, a["bonds"][:, 2:4] - 1)
    assert np.allclose([float(c[4]) for c in coeffs], l0, rtol=1e-9, atol=0)
    a0 = M.face_areas(Y, a["angles"][:, 2:5] - 1)
    assert np.allclose([float(f[4]) for f in faces], a0, rtol=1e-9, atol=0)
    assert abs(sum(a0) - 133.0) < 1e-9
    assert abs(meta["edge_length_mean"] - float(np.mean(l0))) < 1e-9
    self_ref = json.load(open(os.path.join(POT, "rbc_500.json")))["stress_free_reference"]
    assert self_ref == {"shape": "self"}

