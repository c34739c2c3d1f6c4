"""Errors that hold (issue 17, item 3): correlated-series errors, the transient and the drift test, replica
intervals, fits that refuse, replicas in the sweep and the case table."""

import csv
import json
import os

import numpy as np
import pytest

from userrbc import sweep as W
from userrbc.gel import analyse as AN, permeability as K, stats as ST


def ar1(n, rho, rng, sigma=1.0):
    e = rng.standard_normal(n) * sigma * np.sqrt(1 - rho ** 2)
    x = np.empty(n)
    x[0] = rng.standard_normal() * sigma
    for i in range(1, n):
        x[i] = rho * x[i - 1] + e[i]
    return x


def test_correlated_series_error_matches_the_autocorrelation_time():
    rng = np.random.default_rng(4)
    rho, n = 0.9, 2 ** 15
    tau = (1 + rho) / (2 * (1 - rho))                    # 9.5 samples
    x = 3.0 + ar1(n, rho, rng)
    r = ST.series_error(x, detect_transient=False)
    true_sem = np.sqrt(2 * tau / n)
    assert r["tau_int"] == pytest.approx(tau, rel=0.2)
    assert r["sem_blocking"] == pytest.approx(true_sem, rel=0.25)
    assert r["sem"] == pytest.approx(true_sem, rel=0.25)
    assert r["sem"] > 3 * np.std(x) / np.sqrt(n)          # the naive error is ~4.4 times too small
    assert r["reliable"] and not r["drifting"] and r["n_eff"] == pytest.approx(n / (2 * tau), rel=0.2)
    # many independent series: the quoted error covers the true mean about 68 % of the time
    hits = 0
    for k in range(60):
        y = ar1(4096, rho, np.random.default_rng(100 + k))
        e = ST.series_error(y, detect_transient=False)
        hits += abs(e["mean"]) < e["sem"]
    assert 0.5 < hits / 60 < 0.9
    # white noise: tau = 1/2, both estimates agree with sigma/sqrt(n)
    w = rng.standard_normal(4096)
    r = ST.series_error(w, detect_transient=False)
    assert r["tau_int"] == pytest.approx(0.5, abs=0.15) and r["sem"] == pytest.approx(1 / 64, rel=0.2)
    # a constant series has no error; a short series is not reliable
    assert ST.series_error(np.full(100, 2.0))["sem"] == 0.0
    assert not ST.series_error(rng.standard_normal(5), detect_transient=False)["reliable"]


def test_transient_is_detected_and_drift_is_reported():
    rng = np.random.default_rng(7)
    n = 2000
    t = np.arange(n)
    x = 1.0 + 4.0 * np.exp(-t / 80.0) + 0.1 * ar1(n, 0.5, rng)
    r = ST.series_error(x)
    assert 150 < r["t0"] < 1000                          # the decay (4 e^{-t/80}) is gone by ~ 5 decay times
    assert r["mean"] == pytest.approx(1.0, abs=3 * r["sem"] + 1e-3)
    assert not r["drifting"]
    naive = x[int(0.05 * n):].mean()                     # a fixed 5 % discard keeps the transient's bias
    assert abs(naive - 1.0) > 5 * r["sem"]
    # a series that keeps drifting is flagged
    d = 1.0 + 0.0005 * t + 0.1 * ar1(n, 0.5, rng)
    rd = ST.series_error(d)
    assert rd["drifting"] and rd["drift_p"] < 1e-3 and rd["drift_slope"] > 0
    # permeability: k over the stationary part, with the transient reported
    assert ST.transient(np.ones(10)) == 0


def test_permeability_reports_the_stationary_part(tmp_path):
    rng = np.random.default_rng(2)
    n = 600
    t = np.arange(n)
    vr = -0.02 - 0.02 * np.exp(-t / 30.0) + 0.001 * ar1(n, 0.8, rng)
    p = tmp_path / "sed.dat"
    with open(p, "w") as fh:
        fh.write("# TimeStep v_vrbc v_vfl\n")
        for i in range(n):
            fh.write(f"{i * 50} {vr[i]:.8g} 0.01\n")
    r = K.permeability_from_file(str(p), phi=0.3, eta=1.0, n_vertices=1000, n_fluid=5000, f_rbc=0.5, f_fl=0.1,
                                 volume=1000.0, discard=0.0)
    dp = 1000 * 0.5 / 1000 + 5000 * 0.1 / 1000
    assert r["k"] == pytest.approx(0.7 * 0.03 / dp, rel=0.01)
    assert r["k_stats"]["t0"] > 60 and r["k_transient_step"] == 50 * r["k_stats"]["t0"]
    assert r["k_err"] > 0 and r["k_drifting"] is False and r["k_tau_int"] > 1


def test_replica_interval_and_fits_that_refuse():
    ti = ST.t_interval([1.0, 2.0, 3.0])
    assert ti["mean"] == 2.0 and ti["sd"] == 1.0 and ti["half_width"] == pytest.approx(4.302653 / np.sqrt(3))
    assert np.isnan(ST.t_interval([1.0])["half_width"])
    l = np.array([2.0, 2.5, 3.0])
    with pytest.raises(ST.FitRefused, match="3 usable point.*at least 4"):
        ST.fit_k_l2(l, 0.1 + 0.05 * l ** 2, np.full(3, 0.01))
    l = np.array([2.0, 2.5, 3.0, 3.5, 4.0])
    with pytest.raises(ST.FitRefused, match="B = .* < 0"):
        ST.fit_k_l2(l, 1.0 - 0.05 * l ** 2, np.full(5, 0.01))
    rng = np.random.default_rng(3)
    e = np.full(5, 0.01)
    k = 0.1 + 0.05 * l ** 2 + e * rng.standard_normal(5)
    f = ST.fit_k_l2(l, k, e)
    assert f["A_err"] > 0 and f["B_err"] > 0 and f["dof"] == 3
    assert abs(f["B"] - 0.05) < 4 * f["B_err"] and abs(f["A"] - 0.1) < 4 * f["A_err"]
    # the scatter larger than the error bars: the errors are scaled up by sqrt(chi2/dof)
    g = ST.fit_k_l2(l, k + np.array([0.05, -0.05, 0.05, -0.05, 0.05]), e)
    assert g["error_scale"] > 1 and g["B_err"] > f["B_err"]
    assert K.fit_k_l2(l, k, e)["B"] == f["B"]


def test_replicas_have_their_own_packing_and_seed(tmp_path):
    cases = W.replicate(W.reduced_cases(epss=(0.0, 2.5)), 3)
    names = [c.name for c in cases]
    assert names == ["rbc_phi0.25_eps0", "rbc_phi0.25_eps0_r1", "rbc_phi0.25_eps0_r2",
                     "rbc_phi0.25_eps2.5", "rbc_phi0.25_eps2.5_r1", "rbc_phi0.25_eps2.5_r2"]
    assert len({(c.seed, c.deck.get("seed")) for c in cases if c.eps == 0}) == 3
    assert all(c.case_base == "rbc_phi0.25_eps0" for c in cases[1:3]) and cases[0].as_dict()["case_base"] == \
        "rbc_phi0.25_eps0"
    with pytest.raises(ValueError, match="replicas"):
        W.replicate(cases, 0)
    small = [W.Case(c.name, c.kind, 0.1, c.eps, True, 16.0, c.group, c.seed, c.build, c.deck, c.replica,
                    c.case_base) for c in cases[:2]]
    info = [W.prepare_case(c, str(tmp_path), fluid_density=0.5) for c in small]
    assert info[0]["deck"]["seed"] != info[1]["deck"]["seed"]
    assert info[1]["replica"] == 1 and info[1]["case_base"] == "rbc_phi0.25_eps0"
    d0 = open(tmp_path / small[0].name / "data.suspension").read()
    d1 = open(tmp_path / small[1].name / "data.suspension").read()
    assert d0 != d1                                                  # another packing
    assert str(info[1]["vars"]["seed"]) == str(info[1]["deck"]["seed"])   # the runner passes it to the deck
    assert f"variable seed         index {info[1]['deck']['seed']}" in open(tmp_path / small[1].name / "case.vars").read()


def _fake_case(root, name, base, replica, eps, mean_l, k, p_phi):
    d = root / name
    (d / "analysis").mkdir(parents=True)
    case = {"kind": "rbc", "phi": 0.25, "eps": eps, "group": "rbc phi=0.25", "replica": replica,
            "case_base": base}
    json.dump(case, open(d / "case.json", "w"))
    a = {"case": case, "pores": {"n_frames": 5, "mean_l": mean_l, "sem_l": 0.01},
         "pores_oblique": {"mean_l": 1.1 * mean_l, "sem_l": 0.01, "spanning_fraction": 0.0},
         "percolation": {"p_phi": p_phi, "p_phi_sem": 0.1},
         "percolation_frames": [{"contact_rule": {"distance": 0.7467 if eps else 0.0}}],
         "permeability": {"k": k, "k_err": 0.005, "k_drifting": False}}
    json.dump(a, open(d / "analysis" / "analysis.json", "w"))


def test_case_table_reports_replica_means_and_intervals(tmp_path):
    vals = {0.0: ([7.0, 7.2, 7.1], [0.40, 0.44, 0.42], [0, 0, 0]), 2.5: ([8.0, 8.4, 8.2], [0.5, 0.56, 0.53],
                                                                        [1, 0, 1])}
    for eps, (ls, ks, ps) in vals.items():
        base = f"rbc_phi0.25_eps{eps:g}"
        for r in range(3):
            _fake_case(tmp_path, base + (f"_r{r}" if r else ""), base, r, eps, ls[r], ks[r], ps[r])
    rep = AN.sweep_report(str(tmp_path), figures=True)
    rows = {r["case"]: r for r in rep["rows"]}
    assert len(rows) == 2 and len(rep["replica_rows"]) == 6
    r = rows["rbc_phi0.25_eps2.5"]
    assert r["n_replicas"] == 3 and r["mean_l"] == pytest.approx(8.2)
    assert r["mean_l_ci95"] == pytest.approx(ST.t_interval([8.0, 8.4, 8.2])["half_width"])
    assert r["k_ci95"] == pytest.approx(ST.t_interval([0.5, 0.56, 0.53])["half_width"])
    assert r["p_phi"] == pytest.approx(2 / 3) and r["contact_distance"] == pytest.approx(0.7467)
    assert rows["rbc_phi0.25_eps0"]["p_phi"] == 0.0
    with open(tmp_path / "report" / "table.csv") as fh:
        t = list(csv.DictReader(fh))
    assert len(t) == 2 and {"n_replicas", "mean_l_ci95", "k_ci95", "p_phi_ci95", "mean_l_oblique_ci95"} <= set(t[0])
    for row in t:                                       # the oblique lines' <l> is reported beside the paper's
        assert float(row["mean_l_oblique"]) == pytest.approx(1.1 * float(row["mean_l"]))
    with open(tmp_path / "report" / "replicas.csv") as fh:
        assert len(list(csv.DictReader(fh))) == 6
    # two points per group: the fit is refused with its reason, the figure still drawn
    f = json.load(open(tmp_path / "report" / "table.json"))["fits_k_A_plus_B_l2"]["rbc phi=0.25"]
    assert "refused" in f and "at least 4" in f["refused"]
    for png in ("k_l.png", "l_eps.png", "l_oblique_eps.png", "pphi_eps.png", "k_eps.png"):
        assert os.path.getsize(tmp_path / "report" / png) > 5000


def test_case_analysis_uses_frames_after_k_became_stationary(tmp_path):
    from userrbc.gel import geometry as G
    from test_gel_contact import write_xu_dump

    V, F = G.icosphere(1, 1.5)
    mol = tmp_path / "ball.mol"
    with open(mol, "w") as fh:
        fh.write(f"# ball\n\n{len(V)} atoms\n{len(F)} angles\n\nCoords\n\n")
        fh.write("".join(f"{i + 1} {p[0]} {p[1]} {p[2]}\n" for i, p in enumerate(V)))
        fh.write("\nAngles\n\n" + "".join(f"{i + 1} 1 {a + 1} {b + 1} {c + 1}\n" for i, (a, b, c) in enumerate(F)))
    d = tmp_path / "run"
    d.mkdir()
    L = np.array([10.0, 10.0, 10.0])
    X = np.array([V + [3.0, 3.0, 3.0], V + [7.0, 6.0, 6.0]])
    write_xu_dump(d / "dump.cells.0", [(s, X) for s in range(0, 10001, 1000)], L)
    rng = np.random.default_rng(5)
    t = np.arange(400)
    vr = -0.02 - 0.03 * np.exp(-t / 40.0) + 0.001 * ar1(400, 0.5, rng)
    with open(d / "sed.dat.0", "w") as fh:
        fh.write("# TimeStep v_vrbc v_vfl\n" + "".join(f"{25 * i} {vr[i]:.8g} 0.01\n" for i in range(400)))
    json.dump({"kind": "sphere", "phi": 0.1, "eps": 2.5, "group": "g", "n_vertices": X.size // 3, "n_fluid": 1000,
               "f_rbc": 0.05, "f_fl": 0.05 * (X.size // 3) / 1000, "volume": 1000.0, "eta": 1.0,
               "template_mol": str(mol)}, open(d / "case.json", "w"))
    a = AN.analyse_case(str(d), discard=0.0, n_slices=2, n_lines=8, grid=12, figures=True)
    ks = a["permeability"]["k_transient_step"]
    assert 3000 <= ks <= 7000                                   # 4 e-foldings of 40 samples x 25 steps, or so
    assert a["frames_used"][0] >= ks and a["frames_rule"]["first_step_used"] == a["frames_used"][0]
    assert a["frames_used"][0] - ks < 1000 and a["frames_used"][-1] == 10000
    assert {"k_series", "slice", "snapshot"} <= set(a["figures"])


def test_drift_over_the_last_third_of_the_run():
    """Issue 18's criterion: the change over the last third (step >= 2/3 of the run), from its own samples."""
    t = np.arange(0, 4301, 100.0)
    # flat until 2/3 of the run, then a rise of 0.3 over the last third: only that third counts
    x = np.where(t < 2 * 4300 / 3, 1.0, 1.0 + 0.3 * (t - 2 * 4300 / 3) / (4300 / 3))
    assert ST.drift_last_third(t, x) == pytest.approx(0.3, rel=1e-6)
    assert ST.drift_last_third(t, 2.0 - x, last_step=4300) == pytest.approx(-0.3, rel=1e-6)
    # a linear series drifts by a third of its total change; a constant one (p_phi of 1) by exactly 0
    assert ST.drift_last_third(t, 0.01 * t) == pytest.approx(0.01 * 4300 / 3)
    assert ST.drift_last_third([10700, 12840, 14980, 17120, 19260, 21400], [1.0] * 6) == 0.0
    # too few samples in the last third: unknown, not zero
    assert np.isnan(ST.drift_last_third([0, 1000, 4000], [1.0, 2.0, 3.0]))
    with pytest.raises(ValueError, match="3 steps but 2 values"):
        ST.drift_last_third([0, 1, 2], [1.0, 2.0])


def test_case_table_says_whether_a_point_has_settled():
    """<q>_settled: the replica mean of the drifts over the last third against the 95 % replica interval."""
    def rep(r, k, drift):
        return {"case": "c", "replica": r, "run": f"c_r{r}", "group": "rbc phi=0.25", "eps": 0.0, "phi": 0.25,
                "k": k, "k_err": 0.01, "k_drift3": drift, "mean_l": 7.0 + r, "sem_l": 0.1, "mean_l_drift3": 0.1,
                "p_phi": 1.0, "p_phi_sem": 0.0, "p_phi_drift3": 0.0, "k_fix": k, "k_fix_err": 0.01}
    ks = [0.40, 0.44, 0.42]
    h = ST.t_interval(ks)["half_width"]                 # 0.0497
    row = AN.combine_replicas([rep(r, ks[r], d) for r, d in enumerate([0.05, 0.06, 0.04])])[0]
    assert row["k_drift3"] == pytest.approx(0.05) and row["k_settled"] == "no" and 0.05 > h
    row = AN.combine_replicas([rep(r, ks[r], d) for r, d in enumerate([0.03, 0.06, -0.03])])[0]
    assert row["k_settled"] == "yes"
    assert row["mean_l_settled"] == "yes" and row["p_phi_settled"] == "yes"   # 0.1 < ±2.5; 0 <= 0
    row = AN.combine_replicas([rep(0, 0.4, float("nan"))])[0]
    assert row["k_settled"] == ""                        # one replica: no interval, no verdict


def test_case_table_takes_the_drifts_from_the_series():
    """_row reads the per-frame <l>, the frames' spanning and the k series of analysis.json."""
    a = {"case": {"case_base": "c", "total_steps": 4300, "group": "rbc phi=0.25"},
         "pores": {"mean_l": 7.5, "steps": [2400, 2800, 3200, 3600, 4000, 4300],
                   "per_frame_mean_l": [7.0 + s / 4000 for s in (2400, 2800, 3200, 3600, 4000, 4300)]},
         "percolation_frames": [{"step": s, "percolates_x": True, "percolates_y": s < 3600}
                                for s in (2400, 2800, 3200, 3600, 4000, 4300)],
         "permeability": {"k": 0.5, "steps": list(range(400, 4301, 100)),
                          "k_series": [0.5] * 40}}
    r = AN._row("c", a)
    assert r["mean_l_drift3"] == pytest.approx(4300 / 3 / 4000)
    assert r["p_phi_drift3"] < -0.5 and r["k_drift3"] == 0.0
    assert {"mean_l_drift3", "p_phi_drift3", "k_drift3"} <= set(AN.REPLICA_COLUMNS)
    assert {"mean_l_settled", "p_phi_settled", "k_settled"} <= set(AN.TABLE_COLUMNS)
