"""The claim table (userrbc.gel.claims): verdicts from constructed replica tables — a claim that holds, one
that is contradicted, one the intervals cannot decide, and one the sweep did not measure — and the CLI."""

import csv
import os
import subprocess
import sys

import pytest

from userrbc.gel.claims import CLAIMS, evaluate_claims

sys.path.insert(0, os.path.dirname(__file__))
from _pyenv import PYTHON, env as _env  # noqa: E402

EPS = (0.0, 1.25, 2.5, 4.4)


def rows_for(group, base, slope, pphi, rouleaux=0.0, kslope=None, noise=0.0):
    """Three replicas; replica r adds the packing offset base[r] at every ε (paired), noise alternates sign."""
    out = []
    for r, b in enumerate(base):
        for j, e in enumerate(EPS):
            l = b + slope * e + noise * (-1) ** (r + j)
            k = 0.2 + 0.02 * l ** 2 + (kslope if kslope is not None else 0.0) * e
            out.append({"group": group, "eps": e, "replica": r, "mean_l": l, "k": k, "k_err": 0.01,
                        "p_phi": pphi[j] if isinstance(pphi[j], (int, float)) else pphi[j][r],
                        "fraction_in_rouleaux": rouleaux if e == 4.4 else 0.0,
                        "mean_rouleau_size": 3.0 if (rouleaux and e == 4.4) else 0.0})
    return out


def paper_like():
    base = [6.5, 7.3, 6.9]                      # packing-to-packing scatter larger than the trend
    rows = rows_for("rbc phi=0.25", base, 0.2, [0, 1, 1, 1], rouleaux=0.3)
    rows += rows_for("rbc phi=0.35", [5.0, 5.6, 5.3], 0.15, [0, 1, 1, 1], rouleaux=0.4)
    rows += rows_for("rbc phi=0.20", base, 0.1, [0, (0, 0, 1), (0, 1, 1), 1])
    rows += rows_for("rigid phi=0.25", base, 0.0, [0, 1, 1, 1], noise=0.05)
    sph = rows_for("sphere phi=0.25", [b + 1.0 for b in base], 0.0, [0, 1, 1, 1], noise=0.05)
    rows += sph
    static = rows_for("rbc phi=0.25", base, 0.2, [0, 1, 1, 1], rouleaux=0.3)
    for r in static:                                   # static = flowing, except at the largest eps
        r["mean_l"] += 0.4 if r["eps"] == 4.4 else 0.001 * (-1) ** r["replica"]
    return rows, static


def test_claims_reproduced_on_a_paper_like_table():
    rows, static = paper_like()
    v = {c["id"]: c["verdict"] for c in evaluate_claims(rows, static)}
    assert [c[0] for c in CLAIMS] == list(v)
    assert v["k_rises_0.25"] == v["k_rises_0.35"] == v["l_rises_0.25"] == v["l_rises_0.35"] == "yes"
    assert v["carman_kozeny"] == "yes"
    assert v["no_aggregation_no_percolation"] == "yes"
    assert v["pphi_0.35_from_1.25"] == "yes" and v["pphi_0.2_gradual"] == "yes"
    assert v["static_vs_flowing"] == "yes"
    assert v["rigid_flattens"] == "yes" and v["spheres_above_then_saturate"] == "yes"
    assert v["rouleaux_at_4.4"] == "yes"


def test_claims_contradicted_undecided_and_missing():
    rows, static = paper_like()
    for r in rows:
        if r["group"] == "rbc phi=0.25":
            r["mean_l"] -= 0.2 * r["eps"] + 0.1 * r["eps"]        # <l> falls with eps: contradicted
            r["k"] = 0.5 + 0.3 * (-1) ** r["replica"] * r["eps"]  # k: +/- by replica, undecided
            r["fraction_in_rouleaux"] = 0.0
        if r["group"] == "rbc phi=0.35" and r["eps"] == 0.0 and r["replica"] == 1:
            r["p_phi"] = 1.0                                        # a repulsive case percolates
        if r["group"] == "rigid phi=0.25":
            r["mean_l"] += 0.3 * r["eps"]                           # rigid keeps rising
    rows = [r for r in rows if r["group"] != "sphere phi=0.25"]
    cl = {c["id"]: c for c in evaluate_claims(rows, None)}
    assert cl["l_rises_0.25"]["verdict"] == "no" and "paired" in cl["l_rises_0.25"]["evidence"]
    assert cl["k_rises_0.25"]["verdict"] == "not resolved"
    assert cl["no_aggregation_no_percolation"]["verdict"] == "no"
    assert cl["rigid_flattens"]["verdict"] == "no"
    assert cl["spheres_above_then_saturate"]["verdict"] == "not measured"
    assert cl["static_vs_flowing"]["verdict"] == "not measured"
    assert cl["rouleaux_at_4.4"]["verdict"] == "no"                 # phi=0.25 has none


def test_claims_cli(tmp_path):
    rows, _ = paper_like()
    rep = tmp_path / "report"
    rep.mkdir()
    cols = list(rows[0].keys())
    with open(rep / "replicas.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, cols)
        w.writeheader()
        w.writerows(rows)
    r = subprocess.run([PYTHON, "-m", "userrbc", "gel", "claims", str(rep)], capture_output=True, text=True,
                       env=_env())
    assert r.returncode == 0, r.stderr
    md = (rep / "claims.md").read_text()
    assert "| k rises with ε at φ = 0.25 | yes |" in md
    assert "not measured" in md                                    # no static sweep given
    r = subprocess.run([PYTHON, "-m", "userrbc", "gel", "claims", str(tmp_path / "nothing")], capture_output=True,
                       text=True, env=_env())
    assert r.returncode != 0 and "replicas.csv not found" in r.stderr and "Traceback" not in r.stderr


def test_extra_rows_fill_missing_groups_only():
    rows, static = paper_like()
    flowing = [r for r in rows if r["group"] in ("rbc phi=0.25", "rbc phi=0.35")]
    gel = [dict(r, mean_l=r["mean_l"] + 5.0) if r["group"] == "rbc phi=0.25" else r for r in rows]
    cl = {c["id"]: c for c in evaluate_claims(flowing, None, gel)}
    assert cl["rigid_flattens"]["verdict"] == "yes" and cl["spheres_above_then_saturate"]["verdict"] == "yes"
    assert cl["l_rises_0.25"]["evidence"] == {c["id"]: c for c in evaluate_claims(rows)}["l_rises_0.25"]["evidence"]


def test_oblique_l_is_evidence_beside_the_papers_l_not_the_verdict():
    """The ⟨l⟩-rise claims report the oblique lines' paired change too; the verdict stays the paper's ⟨l⟩."""
    rows, static = paper_like()
    for r in rows:
        if r["group"] == "rbc phi=0.25":
            r["mean_l_oblique"] = r["mean_l"] * 1.2 - 0.5 * r["eps"]     # falls where the paper's rises
    c = {x["id"]: x for x in evaluate_claims(rows, static)}
    assert c["l_rises_0.25"]["verdict"] == "yes"
    assert "mean_l_oblique(4.4) − mean_l_oblique(0) paired = -1.14" in c["l_rises_0.25"]["evidence"]
    assert "oblique" not in c["l_rises_0.35"]["evidence"]
