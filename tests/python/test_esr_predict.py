"""Fibrinogen -> eps -> structure -> gamma -> h(t) and the 1 h reading."""

import numpy as np
import pytest

from userrbc.esr import ESRError
from userrbc.esr.model import CollapseModel, GelParams, PhysicalParams, PAPER_SETS
from userrbc.esr.predict import (FibrinogenEpsilonMap, Predictor, read_structure_table, campaign_table,
                                 illustrative_table, structure_table_from_reports, default_t0, BRUST_2014,
                                 CAMPAIGN_TABLE)


def test_brust_linear_map_and_calibration():
    fm = FibrinogenEpsilonMap()
    c = np.array([p[0] for p in BRUST_2014])
    e = np.array([p[1] for p in BRUST_2014])
    assert fm.slope == pytest.approx((c * e).sum() / (c * c).sum()) and fm.slope == pytest.approx(0.8068, abs=1e-4)
    assert float(fm.energy(0.0)) == 0.0
    # physiological range 180-450 mg/dl -> 2-5 kBT, linear in fibrinogen
    assert float(fm.eps(180.0)) == pytest.approx(2.0)
    assert float(fm.eps(450.0)) == pytest.approx(5.0)
    assert float(fm.eps(295.0)) == pytest.approx(295.0 / 90.0)
    # the interpolating variant goes through the Brust points
    fi = FibrinogenEpsilonMap(mode="interp")
    assert np.allclose(fi.energy(100 * c), e)
    assert float(fi.eps(450.0)) == pytest.approx(5.0)
    # overrides
    assert float(FibrinogenEpsilonMap(eps_per_mgdl=0.02).eps(150.0)) == pytest.approx(3.0)
    assert float(FibrinogenEpsilonMap(ref_fibrinogen_mgdl=300, ref_eps_kbt=4).eps(150.0)) == pytest.approx(2.0)
    with pytest.raises(ESRError):
        fm.eps(-1.0)
    with pytest.raises(ESRError):
        FibrinogenEpsilonMap(mode="cubic")


def test_default_calibration_is_a_log_fit_to_the_paper():
    p = Predictor(table=illustrative_table())
    logres = [np.log(float(p.gamma(f)) / PAPER_SETS[f].gamma) for f in PAPER_SETS]
    assert abs(sum(logres)) < 1e-10
    # gamma decreases with fibrinogen (pore size rises with eps)
    g = [float(p.gamma(f)) for f in (74, 147, 295, 450)]
    assert all(a > b for a, b in zip(g, g[1:]))


def test_tables_anchor_and_absolute(tmp_path):
    (tmp_path / "l.csv").write_text("# sweep\neps,l\n0,2\n2,3\n4,4\n6,5\n")
    (tmp_path / "k.csv").write_text("eps,k,extra\n0,1.0,a\n3,4.0,b\n6,9.0,c\n")
    tl = read_structure_table(str(tmp_path / "l.csv"))
    tk = read_structure_table(str(tmp_path / "k.csv"))
    assert tl.kind == "l" and tk.kind == "k"
    fm = FibrinogenEpsilonMap(eps_per_mgdl=0.01)  # eps = fib/100
    pl = Predictor(fib_map=fm, table=tl, gamma_ref=0.5, fib_ref=200.0)
    assert float(pl.gamma(200.0)) == pytest.approx(0.5)
    assert float(pl.gamma(400.0)) == pytest.approx(0.5 * (3 / 4) ** 2)
    pk = Predictor(fib_map=fm, table=tk, gamma_ref=0.5, fib_ref=0.0)
    assert float(pk.gamma(300.0)) == pytest.approx(0.5 / 4.0)
    pa = Predictor(fib_map=fm, table=tl, kappa0=5.0)
    assert float(pa.gamma(400.0)) == pytest.approx(5.0 * (4.0 / 4.0) ** 2)  # l = 4 um = r_RBC
    with pytest.raises(ESRError, match="outside the table"):
        pl.gamma(700.0)
    pe = Predictor(fib_map=fm, table=read_structure_table(str(tmp_path / "l.csv"), extrapolate=True),
                   gamma_ref=0.5, fib_ref=200.0)
    assert float(pe.gamma(800.0)) == pytest.approx(0.5 * (3 / 6) ** 2)
    with pytest.raises(ESRError, match="permeability"):
        Predictor(fib_map=fm, table=tk, kappa0=5.0)


@pytest.mark.parametrize("text,msg", [
    ("eps,x\n0,1\n1,2\n", "'l' \\(pore size\\) or 'k'"),
    ("e,l\n0,1\n", "must contain 'eps'"),
    ("eps,l\n0,1\n", "at least two"),
    ("eps,l\n0,1\n1,-2\n", "positive"),
    ("eps,l\n0,1\n0,2\n", "strictly increase"),
    ("eps,l\n0,1\n1,abc\n", "line 3"),
])
def test_bad_tables(tmp_path, text, msg):
    (tmp_path / "t.csv").write_text(text)
    with pytest.raises(ESRError, match=msg):
        read_structure_table(str(tmp_path / "t.csv"))


def test_prediction_and_westergren():
    p = Predictor(table=illustrative_table())
    out = p.predict(295.0)
    m = CollapseModel(GelParams(out["gamma"], 0.84, 1600.0), PhysicalParams())
    assert np.allclose(out["h_mm"], 1e3 * m.height(out["t_s"]))
    assert out["westergren_1h_mm"] == pytest.approx(1e3 * (0.04 - m.height(3600.0)))
    assert out["t0_s"] == 1600.0 and default_t0(74) == 7100.0 and default_t0(110.5) == pytest.approx(4350.0)
    esr = [p.predict(f)["westergren_1h_mm"] for f in (147, 200, 300, 450)]
    assert all(a < b for a, b in zip(esr, esr[1:]))
    assert p.predict(74.0)["westergren_1h_mm"] == 0.0  # onset after 2 h
    fixed = Predictor(t0=0.0, table=illustrative_table()).predict(74.0)
    assert fixed["westergren_1h_mm"] > 0.0
    with pytest.raises(ESRError, match="phi_m"):
        Predictor(phim=0.4)
    with pytest.raises(ESRError, match="both"):
        Predictor(gamma_ref=0.3)


REPORT_HEAD = "case,n_replicas,group,kind,phi,eps,static,mean_l,mean_l_ci95,k,k_ci95\n"


def _report(path, rows):
    path.write_text(REPORT_HEAD + "".join(",".join(map(str, r)) + "\n" for r in rows))
    return path


def test_structure_table_from_sweep_reports(tmp_path):
    flow = _report(tmp_path / "flow.csv", [
        ("a", 3, "rbc phi=0.25", "rbc", 0.25, 0, False, 6.9, 0.1, 0.85, 0.2),
        ("b", 3, "rbc phi=0.25", "rbc", 0.25, 4.4, False, 7.6, 0.3, 1.6, 0.5),
        ("c", 3, "rbc phi=0.35", "rbc", 0.35, 0, False, 5.0, 0.1, 0.3, 0.05),
        ("d", 3, "rbc phi=0.35", "rbc", 0.35, 4.4, False, 5.9, 0.2, 0.6, 0.1),
        ("e", 3, "rbc phi=0.25 static", "rbc", 0.25, 0, True, 99, 1, 99, 1),      # static: not a k row
        ("f", 3, "sphere phi=0.25", "sphere", 0.25, 0, False, 99, 1, 99, 1),      # not rbc
    ])
    gel = _report(tmp_path / "gel.csv", [
        ("g", 3, "rbc phi=0.25", "rbc", 0.25, 0, False, 50, 1, "nan", "nan"),    # no k: skipped
        ("h", 3, "rbc phi=0.25", "rbc", 0.25, 2.5, False, 7.2, 0.4, 1.1, 0.3),    # fills a missing eps
        ("i", 3, "rbc phi=0.25", "rbc", 0.25, 4.4, False, 50, 1, 50, 1),          # flow already has it
    ])
    out = tmp_path / "structure.csv"
    rows = structure_table_from_reports([str(flow), str(gel)], str(out), note="made here\nsecond line")
    assert [(r[0], r[1]) for r in rows] == [(0.25, 0), (0.25, 2.5), (0.25, 4.4), (0.35, 0), (0.35, 4.4)]
    text = out.read_text().splitlines()
    assert text[:3] == ["# made here", "# second line", "phi,eps,l,l_ci95,k,k_ci95,n"]
    with pytest.raises(ESRError, match="choose one"):
        read_structure_table(str(out))
    t = read_structure_table(str(out), phi=0.25)
    assert t.kind == "k" and list(t.eps) == [0, 2.5, 4.4] and list(t.value) == [0.85, 1.1, 1.6]
    tl = read_structure_table(str(out), phi=0.35, kind="l")
    assert list(tl.value) == [5.0, 5.9] and "phi = 0.35" in tl.source
    with pytest.raises(ESRError, match="no rows at phi = 0.3 "):
        read_structure_table(str(out), phi=0.3)
    # a report table read directly: its rbc flowing rows only
    tr = read_structure_table(str(flow), phi=0.25, kind="l")
    assert list(tr.value) == [6.9, 7.6]
    # the campaign loader: phi closest to the cuvette hematocrit
    (tmp_path / CAMPAIGN_TABLE).parent.mkdir(parents=True)
    out.replace(tmp_path / CAMPAIGN_TABLE)
    tc = campaign_table(phi0=0.45, root=str(tmp_path))
    assert tc.kind == "k" and list(tc.value) == [0.3, 0.6] and tc.source.startswith("trend campaign")
    assert list(campaign_table(phi0=0.2, root=str(tmp_path)).value) == [0.85, 1.1, 1.6]
    with pytest.raises(ESRError, match="missing"):
        campaign_table(root=str(tmp_path / "nowhere"))
    with pytest.raises(ESRError, match="no flowing rbc rows"):
        only_static = _report(tmp_path / "s.csv", [("e", 3, "g", "rbc", 0.25, 0, True, 1, 1, 1, 1)])
        structure_table_from_reports([str(only_static)], str(tmp_path / "x.csv"))


def test_default_structure_is_the_committed_campaign():
    p = Predictor()
    assert p.table.source.startswith("trend campaign") and "phi = 0.35" in p.table.source and p.table.kind == "k"
    assert "campaign24" in p.table.source                 # the 24 um box, which passes the box-size test
    # the campaign's eps range covers the paper's three fibrinogen levels under the default map
    for fib in (74, 147, 295):
        assert np.isfinite(p.predict(fib)["westergren_1h_mm"])
