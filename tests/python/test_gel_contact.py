"""Adhesive contact (issue 17, item 2): the rule from the pair potential, used by percolation, the case analysis
and the sweep's case.json; repulsive (ε = 0) cells never percolate; chains that wrap x only, y only, both."""

import json
import math
import os

import numpy as np
import pytest

from userrbc import suspension as S
from userrbc.gel import contact as C, geometry as G, percolation as P

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def test_rule_from_the_pair_potential():
    r = C.contact_rule(2.5, 0.6, 1.2)
    assert r.adhesive and r.distance == pytest.approx((26 / 7) ** (1 / 6) * 0.6) == pytest.approx(0.7467, abs=1e-4)
    # the distance is where the attractive LJ force is largest: dF/dr = 0 (U'' = 0)
    h = 1e-5
    U = lambda x: C.lj(x, 2.5, 0.6)
    assert (U(r.distance + h) - 2 * U(r.distance) + U(r.distance - h)) / h ** 2 == pytest.approx(0, abs=1e-3)
    assert U(r.distance) == pytest.approx(-0.787 * 2.5, rel=1e-3)
    # no well, no contact: eps = 0, or the WCA potential rc = 2^(1/6) sigma
    for rule in (C.contact_rule(0.0), C.contact_rule(2.5, 0.6, "wca"), C.contact_rule(4.4, 0.6, 2 ** (1 / 6) * 0.6)):
        assert rule.distance == 0.0 and not rule.adhesive and not rule.active
    assert C.contact_rule(2.5, 0.6, 0.7).distance == 0.7           # a well cut before r*: the well ends at rc
    assert C.contact_rule(1.0, 0.6, 1.2, min_depth=1.25).distance == 0.0
    # the sweep's cases: eps = 0 is run as WCA whatever rc is
    assert C.rule_from_case({"eps": 0.0, "deck": {"sigma": 0.6, "rc": 1.2}}).distance == 0.0
    assert C.rule_from_case({"eps": 4.4, "deck": {"sigma": 0.5, "rc": 1.0}}).distance == pytest.approx(
        (26 / 7) ** (1 / 6) * 0.5)
    with pytest.raises(ValueError, match="eps must be"):
        C.contact_rule(-1.0)


@pytest.fixture(scope="module")
def ball():
    return G.icosphere(2, 1.5)


def spacing_for_gap(V, axis, gap):
    """Centre spacing along ``axis`` at which the closest vertex pair of two copies of V is ``gap`` apart."""
    from scipy.spatial import cKDTree
    t = cKDTree(V)
    e = np.eye(3)[axis]
    lo, hi = 0.0, 10.0
    for _ in range(60):
        s = 0.5 * (lo + hi)
        d = t.query(V + s * e)[0].min()
        lo, hi = (s, hi) if d < gap else (lo, s)
    return 0.5 * (lo + hi)


def chain(V, axis, n, spacing, origin):
    return np.array([V + np.asarray(origin, float) + k * spacing * np.eye(3)[axis] for k in range(n)])


@pytest.mark.parametrize("axes,expected", [((0,), (True, False, False)), ((1,), (False, True, False)),
                                           ((0, 1), (True, True, False)), ((2,), (False, False, True))])
def test_chains_wrap_x_only_y_only_both(ball, axes, expected):
    V, F = ball
    rule = C.contact_rule(2.5)
    n = 4
    s_in = spacing_for_gap(V, 0, 0.65)            # adhered: vertex gap 0.65 um < r* = 0.747 um
    L = n * s_in                                   # the chain closes on its own image through the boundary
    x_chain = chain(V, 0, n, s_in, [1.0, 2.0, 2.0])
    y_chain = chain(V, 1, n, s_in, [1.0 + s_in, 2.0, 2.0])[1:]     # shares the x chain's second cell
    z_chain = chain(V, 2, n, s_in, [2.0, 2.0, 1.0])
    X = {(0,): x_chain, (1,): chain(V, 1, n, s_in, [2.0, 1.0, 2.0]), (0, 1): np.concatenate([x_chain, y_chain]),
         (2,): z_chain}[axes]
    r = P.percolation(X, L, rule)
    assert r.percolates(0) == expected, (r.percolates(0), r.sizes)
    assert r.percolates_xy == (expected[0] and expected[1])
    pp = P.percolation_probability([r])
    assert pp["p_phi"] == float(expected[0] and expected[1])      # p_phi needs x and y, not z
    assert r.rule["distance"] == pytest.approx(rule.distance)
    # the same chain with gaps of 0.9 um (inside rc = 1.2 um, outside the well's bound part): not in contact
    s_out = spacing_for_gap(V, 0, 0.9)
    Y = chain(V, 0, n, s_out, [1.0, 2.0, 2.0])
    far = P.percolation(Y, n * s_out, rule)
    assert far.n_contacts == 0 and far.percolates(0) == (False, False, False)
    # ... and without adhesion nothing touches, at any gap
    assert P.percolation(X, L, C.contact_rule(0.0)).n_contacts == 0


def write_xu_dump(path, frames, L):
    with open(path, "w") as fh:
        for step, X in frames:
            flat = X.reshape(-1, 3)
            nv = X.shape[1]
            fh.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(flat)}\nITEM: BOX BOUNDS pp pp pp\n"
                     f"0 {L[0]}\n0 {L[1]}\n0 {L[2]}\nITEM: ATOMS id mol type xu yu zu\n")
            fh.write("".join(f"{i + 1} {i // nv + 1} 1 {p[0]:.6f} {p[1]:.6f} {p[2]:.6f}\n"
                             for i, p in enumerate(flat)))


@pytest.mark.parametrize("phi", [0.1, 0.25])
def test_repulsive_suspension_does_not_percolate(tmp_path, phi):
    """Cells of the builder (0.6 um apart) without adhesion: p_phi = 0, dilute or packed; the case analysis takes
    the rule from case.json (eps, and sigma, rc of the deck)."""
    from userrbc.gel.analyse import analyse_case

    s = S.build_suspension(box=16.0, phi=phi, kind="rbc", fluid_density=0.0, eps=0.0, seed=2)
    X = np.asarray(s.cells)
    rng = np.random.default_rng(1)
    frames = [(100 * k, X + 0.02 * rng.standard_normal(X.shape)) for k in range(4)]
    d = tmp_path / f"rbc_phi{phi}_eps0"
    d.mkdir()
    write_xu_dump(d / "dump.cells.0", frames, s.L)
    for eps in (0.0, 2.5):
        case = {"kind": "rbc", "phi": phi, "eps": eps, "static": True, "group": "g", "n_cells": s.n_cells,
                "template_mol": os.path.join(ROOT, "potentials", "rbc_500.mol"), "contact_cutoff": 1.2,
                "deck": {"sigma": 0.6, "rc": 1.2}}
        json.dump(case, open(d / "case.json", "w"))
        a = analyse_case(str(d), discard=0.0, n_slices=2, n_lines=10, grid=16, figures=False)
        if eps == 0.0:
            assert a["percolation"]["p_phi"] == 0.0 and a["percolation"]["p_x"] == 0.0
            assert all(f["n_contacts"] == 0 and f["largest"] == 1 for f in a["percolation_frames"])
            assert a["shape"]["face_to_face_pairs"] == 0
        else:      # the same packing with adhesion: the cells 0.6 um apart are inside the well
            assert sum(f["n_contacts"] for f in a["percolation_frames"]) > 0
            assert a["percolation_frames"][0]["contact_rule"]["distance"] == pytest.approx(0.7467, abs=1e-4)


def test_sweep_case_records_the_rule(tmp_path):
    from userrbc import sweep as W

    for eps, dist in ((0.0, 0.0), (2.5, (26 / 7) ** (1 / 6) * 0.6)):
        c = W.Case(f"c{eps:g}", "rbc", 0.1, eps, True, 16.0, "g")
        info = W.prepare_case(c, str(tmp_path), fluid_density=0.5)
        assert info["contact"]["distance"] == pytest.approx(dist)
        assert info["contact_cutoff"] == pytest.approx(dist)
        assert info["contact"]["adhesive"] == (eps > 0)
        assert C.rule_from_case(info).distance == pytest.approx(dist)


def test_sweep_report_in_parallel_equals_serial(tmp_path):
    """sweep_report(jobs=2) analyses the cases in two processes and writes the same replica table as jobs=1."""
    from userrbc.gel.analyse import sweep_report

    s = S.build_suspension(box=16.0, phi=0.1, kind="rbc", fluid_density=0.0, eps=0.0, seed=2)
    X = np.asarray(s.cells)
    tables = []
    for jobs in (1, 2):
        root = tmp_path / f"jobs{jobs}"
        for n, eps in enumerate((0.0, 2.5, 4.4)):
            d = root / f"rbc_phi0.10_eps{eps:g}"
            d.mkdir(parents=True)
            frames = [(100 * k, X + 0.02 * np.random.default_rng(10 * n + k).standard_normal(X.shape))
                      for k in range(3)]
            write_xu_dump(d / "dump.cells.0", frames, s.L)
            json.dump({"kind": "rbc", "phi": 0.1, "eps": eps, "static": True, "group": "g", "n_cells": s.n_cells,
                       "template_mol": os.path.join(ROOT, "potentials", "rbc_500.mol"), "contact_cutoff": 1.2,
                       "deck": {"sigma": 0.6, "rc": 1.2}}, open(d / "case.json", "w"))
        rep = sweep_report(str(root), figures=False, jobs=jobs, discard=0.0, n_slices=2, n_lines=10, grid=16)
        assert len(rep["replica_rows"]) == 3
        tables.append((root / "report" / "replicas.csv").read_text())
    assert tables[0] == tables[1]
