"""The ``gel`` subcommands on a small synthetic run directory (dump, template, sed.dat, case.json, frames)."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from userrbc.gel import geometry as G

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
from _pyenv import PYTHON, env as _env  # noqa: E402
ENV = _env()


def run(*args, cwd=None):
    return subprocess.run([PYTHON, "-m", "userrbc", "gel", *args], capture_output=True, text=True, env=ENV,
                          cwd=cwd, timeout=300)


@pytest.fixture(scope="module")
def rundir(tmp_path_factory):
    d = tmp_path_factory.mktemp("run")
    V, F = G.icosphere(2, 1.5)
    L = 14.0
    mol = d / "ball.mol"
    with open(mol, "w") as fh:
        fh.write(f"# ball\n\n{len(V)} atoms\n{len(F)} angles\n\nCoords\n\n")
        fh.write("".join(f"{i + 1} {p[0]} {p[1]} {p[2]}\n" for i, p in enumerate(V)))
        fh.write("\nAngles\n\n" + "".join(f"{i + 1} 1 {a + 1} {b + 1} {c + 1}\n" for i, (a, b, c) in enumerate(F)))
    X = np.array([V + [x, 7.0, 7.0] for x in (1.0, 4.5, 8.0, 11.5)])       # wraps in x
    with open(d / "dump.cells.0", "w") as fh:
        for step in (0, 100, 200):
            flat = X.reshape(-1, 3) + 0.01 * step / 100
            fh.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(flat)}\nITEM: BOX BOUNDS pp pp pp\n"
                     f"0 {L}\n0 {L}\n0 {L}\nITEM: ATOMS id mol type xu yu zu\n")
            fh.write("".join(f"{i + 1} {i // len(V) + 1} 1 {p[0]} {p[1]} {p[2]}\n" for i, p in enumerate(flat)))
    with open(d / "sed.dat.0", "w") as fh:
        fh.write("# Time-averaged data for fix sed\n# TimeStep v_vrbc v_vfl\n")
        for i in range(50):
            fh.write(f"{i * 10} -0.02 0.01\n")
    case = {"kind": "sphere", "phi": 4 * 14.0 / L ** 3, "eps": 2.5, "static": False, "group": "balls",
            "n_vertices": X.size // 3, "n_fluid": 1000, "f_rbc": 0.05, "f_fl": 0.05 * (X.size // 3) / 1000,
            "volume": L ** 3, "eta": 1.0, "contact_cutoff": 1.2, "template_mol": str(mol)}
    json.dump(case, open(d / "case.json", "w"))
    from userrbc.gel.plots import _plt
    plt = _plt()
    for k in range(3):
        fig, ax = plt.subplots(figsize=(2, 2))
        ax.plot([0, k], [0, 1])
        fig.savefig(d / f"img.{k * 100}.png")
        plt.close(fig)
    return d, mol


def test_gel_pores_percolation_shape_structure(rundir):
    d, mol = rundir
    r = run("pores", str(d / "dump.cells.0"), "--template", str(mol), "--slices", "4", "--lines", "30",
            "-o", str(d / "p.json"), "--csv", str(d / "c.csv"), "--png", str(d / "p.png"))
    assert r.returncode == 0, r.stderr
    p = json.load(open(d / "p.json"))
    assert p["n_frames"] == 3 and p["bad_lines"] == 0
    # the slices miss the balls: every line meets no cell, which is no chord (not a box-length pore)
    assert p["n_chords"] == 0 and p["n_spanning"] == p["n_lines"] and p["spanning_fraction"] == 1.0
    assert os.path.getsize(d / "p.png") > 1000 and open(d / "c.csv").readline().startswith("step,direction")
    # oblique lines: per-direction means by lattice direction, the csv names the directions
    r = run("pores", str(d / "dump.cells.0"), "--template", str(mol), "--slices", "5", "--lines", "30",
            "--oblique", "-o", str(d / "po.json"), "--csv", str(d / "co.csv"))
    assert r.returncode == 0, r.stderr
    po = json.load(open(d / "po.json"))
    assert po["n_chords"] > 0 and po["bad_lines"] == 0 and "mean_l_x" not in po
    assert po["mean_l_3,2"] > 0 and po["mean_l_-2,3"] > 0
    import csv
    assert {row["direction"] for row in csv.DictReader(open(d / "co.csv"))} == {"3,2", "-2,3"}
    r = run("percolation", str(d / "dump.cells.0"), "--template", str(mol), "--eps", "2.5",
            "-o", str(d / "q.json"))
    assert r.returncode == 0, r.stderr
    q = json.load(open(d / "q.json"))
    assert q["p_x"] == 1.0 and q["p_y"] == 0.0 and q["p_phi"] == 0.0
    r = run("shape", str(d / "dump.cells.0"), "--template", str(mol), "--eps", "2.5", "--frames=-1")
    assert r.returncode == 0 and '"n_cells": 4' in r.stdout
    r = run("structure", str(d / "dump.cells.0"), "--template", str(mol), "--grid", "28", "--png", str(d / "s.png"))
    assert r.returncode == 0 and os.path.exists(d / "s.png")


def test_gel_pictures_permeability_and_analyse(rundir):
    d, mol = rundir
    for cmd in (("snapshot", "--png", str(d / "snap.png")), ("slice", "--z", "7.3", "--png", str(d / "sl.png"))):
        r = run(cmd[0], str(d / "dump.cells.0"), "--template", str(mol), *cmd[1:])
        assert r.returncode == 0, r.stderr
        assert os.path.getsize(cmd[-1]) > 5000
    r = run("permeability", str(d / "sed.dat.0"), "--case", str(d / "case.json"), "-o", str(d / "k.json"))
    assert r.returncode == 0, r.stderr
    k = json.load(open(d / "k.json"))
    assert k["k"] == pytest.approx((1 - json.load(open(d / "case.json"))["phi"]) * 0.03 / k["dpdz"])
    r = run("analyse", str(d), "--slices", "3", "--lines", "20", "--grid", "24")
    assert r.returncode == 0, r.stderr
    def no_nan(c):
        raise AssertionError(f"bare {c} in the JSON output")
    a = json.loads((d / "analysis" / "analysis.json").read_text(), parse_constant=no_nan)    # valid JSON
    assert a["percolation"]["p_x"] == 1.0 and a["permeability"]["k"] > 0
    for f in ("snapshot.png", "slice_chords.png", "pore_sizes.png", "chords.csv", "chords_oblique.csv", "movie.mp4",
              "k_series.png"):
        assert os.path.exists(d / "analysis" / f), f
    r = run("figures", str(d.parent))
    assert r.returncode == 0, r.stderr
    assert os.path.exists(d.parent / "report" / "table.csv") and os.path.exists(d.parent / "report" / "l_eps.png")
    t = json.loads((d.parent / "report" / "table.json").read_text(), parse_constant=no_nan)
    assert t["rows"][0]["k"] > 0 and t["rows"][0]["k_ci95"] is None      # one replica: no interval (null, not NaN)


def test_gel_errors(tmp_path):
    r = run("pores", str(tmp_path / "nope"), "--template", os.path.join(ROOT, "potentials", "rbc_500.mol"))
    assert r.returncode == 1 and r.stderr.count("\n") == 1 and "no such dump file" in r.stderr
    bad = tmp_path / "bad.dump"
    bad.write_text("hello\n")
    r = run("pores", str(bad), "--template", os.path.join(ROOT, "potentials", "rbc_500.mol"))
    assert r.returncode == 1 and "expected 'ITEM: TIMESTEP'" in r.stderr
