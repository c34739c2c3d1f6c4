"""Sweep runner: the case list, the style check, skipping finished runs and resuming interrupted ones (with a
stand-in LAMMPS executable), and — when an lmp_rbc is available — a short real run analysed end to end."""

import glob
import io
import json
import os
import stat

import pytest

from userrbc import sweep as W

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))

FAKE_LMP = r'''#!/usr/bin/python3
import os, sys
a = sys.argv[1:]
v = {a[i + 1]: a[i + 2] for i in range(len(a) - 2) if a[i] == "-var"}
log = a[a.index("-log") + 1]
with open("calls.txt", "a") as fh:
    fh.write(f"segment={v.get('segment')} restart_from={v.get('restart_from', 'none')}\n")
with open("deck.txt", "w") as fh:
    fh.write(a[a.index("-in") + 1] + " " + v.get("template", "?") + " " + v.get("eps", "?") + "\n")
with open(log, "w") as fh:
    fh.write("SUSPENSION_NUMBERS n_vertices 1000 n_plasma 10 f_rbc 0.03 f_fl 3.0 eta 1 Re 9.5 Ma 0.01\n")
    fh.write("Step Temp PotEng\n     100 1.0 2.0 3.0\n")
    if os.path.exists("fail_once") and v.get("segment") == "0":
        open("restart.a", "w").write("x")
        sys.exit(1)
    fh.write("USER-RBC suspension run complete\n")
'''


def test_paper_cases():
    cs = W.paper_cases()
    assert len(cs) == 3 * 5 + 3 * 5
    assert len({c.name for c in cs}) == len(cs)
    assert {c.kind for c in cs} == {"rbc", "rigid", "sphere"}
    st = [c for c in cs if c.static]
    assert len(st) == 5 and all(c.phi == 0.25 and c.kind == "rbc" for c in st)
    assert sorted({c.eps for c in cs}) == [0.0, 1.25, 2.5, 3.5, 4.4]
    assert len(W.reduced_cases()) == 3


def test_regime_warnings():
    # the deck's default (16 um, sed_scale 1) is inside the range shown converged; sed_scale 16 is its edge
    assert W.regime_warnings({"Re": 0.5428, "Ma": 0.0058}) == []
    assert W.regime_warnings({"Re": 8.685, "Ma": 0.0921}) == []
    assert W.regime_warnings({"Re": 34.7, "Ma": 0.368}) == ["Re = 34.7 > 8.7", "Ma = 0.368 > 0.1"]
    assert W.regime_warnings({"Re": 0.05, "Ma": 0.2}) == ["Ma = 0.2 > 0.1"]
    assert W.regime_warnings({"Re": 8.7, "Ma": 0.1}) == [] and W.regime_warnings({}) == []


def test_style_check(tmp_path):
    d = tmp_path / "src" / "USER-RBC"
    d.mkdir(parents=True)
    (d / "a.h").write_text("#ifdef PAIR_CLASS\nPairStyle(rbc/adhesion,PairRBCAdhesion);\n#endif\n"
                           "FixStyle(rbc/sediment,FixSed);\n")
    miss = W.missing_styles(str(tmp_path))
    assert ("pair", "rbc/adhesion") not in miss and ("bond", "wlc/pow") in miss
    assert W.sedimentation_fix(str(tmp_path)) == "rbc/sediment"
    assert W.available_styles(str(tmp_path))["fix"] == {"rbc/sediment": "FixSed"}


def test_skip_and_resume_with_a_stand_in_lammps(tmp_path):
    lmp = tmp_path / "fake_lmp"
    lmp.write_text(FAKE_LMP)
    lmp.chmod(lmp.stat().st_mode | stat.S_IEXEC)
    out = tmp_path / "sw"
    case = W.Case("tiny", "rbc", 0.1, 2.5, False, 12.0, "tiny")
    W.prepare_case(case, str(out), fluid_density=0.5)
    (out / "tiny" / "fail_once").write_text("")
    err = io.StringIO()
    r = W.run_sweep([case], str(out), str(lmp), np_=0, fluid_density=0.5, analyse=False, stream=err)
    assert r["status"] == {"tiny": "FAILED"}
    assert not (out / "tiny" / "done").exists()
    r = W.run_sweep([case], str(out), str(lmp), np_=0, fluid_density=0.5, analyse=False, stream=err)
    assert r["status"] == {"tiny": "ran"} and (out / "tiny" / "done").exists()
    calls = (out / "tiny" / "calls.txt").read_text().splitlines()
    assert calls == ["segment=0 restart_from=none", "segment=1 restart_from=restart.a"]
    r = W.run_sweep([case], str(out), str(lmp), np_=0, fluid_density=0.5, analyse=False, stream=err)
    assert r["status"] == {"tiny": "done (skipped)"}
    assert len((out / "tiny" / "calls.txt").read_text().splitlines()) == 2
    assert "[" in err.getvalue() and "1/1" in err.getvalue()
    cj = json.load(open(out / "tiny" / "case.json"))
    assert cj["n_cells"] == 2 and cj["n_vertices"] == 1000
    # the forces and numbers are those the deck printed; the deck is the plain file, with the case's variables
    assert cj["f_rbc"] == 0.03 and cj["f_fl"] == 3.0 and cj["numbers"]["Re"] == 9.5
    # Re = 9.5 is outside the range shown converged: said once (the case ran in two segments), kept in case.json
    assert err.getvalue().count("sweep: warning: case tiny runs at Re = 9.5 > 8.7: outside the range in which k "
                                "was shown converged") == 1
    assert cj["regime_warnings"] == ["Re = 9.5 > 8.7"]
    assert (out / "tiny" / "deck.txt").read_text().split() == [W.DECK, "rbc_500", "2.5"]
    assert not (out / "tiny" / "in.suspension").exists()


def test_fluid_gap_follows_the_membrane_wall(tmp_path):
    """Bounce-back membranes (the deck's default) get fluid up to FLUID_GAP of the vertices; the WCA wall
    (-var wall=wca) needs its sigma free of fluid, and the sweep builds the data file so."""
    from userrbc import suspension as S
    case = W.Case("g", "rbc", 0.1, 2.5, False, 12.0, "g")
    a = W.prepare_case(case, str(tmp_path / "bounce"), fluid_density=1.0)
    b = W.prepare_case(case, str(tmp_path / "wca"), fluid_density=1.0, deck_opts={"wall": "wca"})
    assert a["builder"]["fluid_gap_um"] == S.FLUID_GAP == 0.1
    assert b["builder"]["fluid_gap_um"] == S.FLUID_GAP_WCA == 0.4
    assert b["n_fluid"] < 0.97 * a["n_fluid"]


def _lmp_rbc():
    for p in [os.environ.get("USERRBC_LMP", ""), os.path.join(ROOT, "build", "lmp_rbc")]:
        if p and os.path.exists(p):
            return p
    return None


@pytest.mark.skipif(_lmp_rbc() is None or W.missing_styles(), reason="no lmp_rbc (set USERRBC_LMP) or styles missing")
def test_short_real_run_and_analysis(tmp_path):
    from userrbc.gel.analyse import analyse_case, sweep_report

    out = tmp_path / "real"
    case = W.Case("one", "rbc", 0.1, 2.5, False, 12.0, "one")
    r = W.run_sweep([case], str(out), _lmp_rbc(), np_=2, fluid_density=2.0, analyse=False,
                    deck_opts=dict(nsteps=30, nrelax=10, ndump=10, nave=10, nthermo=10, nrestart=20),
                    stream=io.StringIO())
    assert r["status"]["one"] == "ran", open(glob.glob(str(out / "one" / "log.lammps.*"))[0]).read()[-3000:]
    # an interrupted case resumes from its newest restart file with the real deck (segment 1)
    os.remove(out / "one" / "done")
    r = W.run_sweep([case], str(out), _lmp_rbc(), np_=2, fluid_density=2.0, analyse=False, stream=io.StringIO())
    log1 = open(out / "one" / "log.lammps.1").read()
    assert r["status"]["one"] == "ran", log1[-3000:]
    assert "read_restart restart." in log1 and "USER-RBC suspension run complete" in log1
    a = analyse_case(str(out / "one"), figures=True, n_slices=4, n_lines=40, grid=48)
    assert a["n_frames_total"] == 4 and a["pores"]["n_chords"] > 0
    assert a["permeability"]["k"] > 0
    assert os.path.exists(out / "one" / "analysis" / "snapshot.png")
    rep = sweep_report(str(out))
    assert len(rep["rows"]) == 1 and os.path.exists(out / "report" / "table.csv")


def test_implicit_protocol_cases_and_variables(tmp_path):
    """--protocol implicit: cells alone (no fluid), the gel deck, its own variables; --var checked against it."""
    import argparse
    out = tmp_path / "imp"
    case = W.Case("tiny", "rbc", 0.1, 2.5, False, 12.0, "tiny")
    cj = W.prepare_case(case, str(out), deck_opts={"fscale": "3", "nsteps": 40}, protocol="implicit")
    assert cj["protocol"] == "implicit" and cj["deck_file"] == os.path.join("examples", "trends", "in.gel")
    assert cj["n_fluid"] == 0 and cj["n_cytosol"] == 0 and cj["total_steps"] == 40
    # only the variables in.gel declares: no fluid density, cytosol or phi of the suspension deck
    assert cj["vars"]["fscale"] == "3" and cj["vars"]["eps"] == "2.5"
    assert not {"cytosol", "sdpd_d0", "phi"} & set(cj["vars"])
    assert "examples/trends/in.gel" in (out / "tiny" / "case.vars").read_text()
    with pytest.raises(ValueError, match="unknown deck variable 'nrelax'"):
        W.prepare_case(W.Case("t2", "rbc", 0.1, 0.0, False, 12.0, "t2"), str(out), deck_opts={"nrelax": 5},
                       protocol="implicit")
    with pytest.raises(ValueError, match="unknown protocol"):
        W.prepare_case(case, str(out), protocol="explicit")
    assert W._var_item("fscale=3") == ("fscale", "3")
    for bad in ("fscale", "=3", "f scale=3", "fscale=", "fscale=3 4"):
        with pytest.raises(argparse.ArgumentTypeError):
            W._var_item(bad)
    ns = argparse.Namespace(reduced=True, phi=None, eps=None, box=None, replicas=1, only=None, nsteps=None,
                            nrelax=None, dt=None, fsed=None, sed_scale=None, ndump=None, nimage=None,
                            protocol="implicit", var=[("fscale", "2")])
    cases, deck = W._cases_from_args(ns)
    assert deck == dict(W.REDUCED_IMPLICIT_DECK, fscale="2") and len(cases) == 3
    ns.var = [("nave", "5")]                       # a variable of in.suspension, not of in.gel
    with pytest.raises(ValueError, match="--var nave: not a variable of examples/trends/in.gel"):
        W._cases_from_args(ns)
    ns.var, ns.sed_scale = [], 0.0
    with pytest.raises(ValueError, match="--sed-scale has no meaning in the implicit protocol"):
        W._cases_from_args(ns)


@pytest.mark.skipif(_lmp_rbc() is None or W.missing_styles(), reason="no lmp_rbc (set USERRBC_LMP) or styles missing")
def test_implicit_protocol_real_run_resumes(tmp_path):
    """in.gel runs the cells alone, prints GEL_NUMBERS (friction of the Stokes drag), resumes from a restart."""
    out = tmp_path / "imp"
    case = W.Case("one", "rbc", 0.1, 2.5, False, 12.0, "one")
    opts = dict(nsteps=30, ndump=10, nthermo=10, nrestart=20, fscale=2)
    r = W.run_sweep([case], str(out), _lmp_rbc(), np_=2, analyse=False, deck_opts=opts, stream=io.StringIO(),
                    protocol="implicit")
    assert r["status"]["one"] == "ran", open(glob.glob(str(out / "one" / "log.lammps.*"))[0]).read()[-3000:]
    cj = json.load(open(out / "one" / "case.json"))
    n = cj["numbers"]
    # gamma_v = 6 pi eta R/(Nv fscale), R = sqrt(A0/(4 pi)); one step = dt tau fscale seconds
    R = (133 / (4 * 3.141592653589793)) ** 0.5
    assert n["gamma_v"] == pytest.approx(6 * 3.141592653589793 * R / (500 * 2), rel=1e-5)
    assert n["dt_s"] == pytest.approx(0.002 * 0.2803730522 * 2, rel=1e-4) and n["n_vertices"] == 1000
    assert os.path.exists(out / "one" / "data.gel")
    os.remove(out / "one" / "done")
    r = W.run_sweep([case], str(out), _lmp_rbc(), np_=2, analyse=False, stream=io.StringIO(), protocol="implicit")
    log1 = open(out / "one" / "log.lammps.1").read()
    assert r["status"]["one"] == "ran" and "read_restart restart." in log1 and "USER-RBC gel run complete" in log1
    # stage 2: the formed gel's last frame with fresh fluid, run by the suspension deck
    flow = tmp_path / "flow"
    r = W.run_sweep([case], str(flow), _lmp_rbc(), np_=2, fluid_density=2.0, analyse=False, from_gel=str(out),
                    deck_opts=dict(nsteps=20, nrelax=10, ndump=10, nave=10, nthermo=10, nrestart=20),
                    stream=io.StringIO())
    assert r["status"]["one"] == "ran", open(glob.glob(str(flow / "one" / "log.lammps.*"))[0]).read()[-3000:]
    cf = json.load(open(flow / "one" / "case.json"))
    assert cf["protocol"] == "full" and cf["n_fluid"] > 0 and cf["n_vertices"] == 1000
    assert cf["builder"]["packing"]["step"] == 30 and cf["builder"]["packing"]["from_dump"].endswith("dump.cells.0")
    assert "USER-RBC suspension run complete" in open(flow / "one" / "log.lammps.0").read()
    with pytest.raises(ValueError, match="no finished gel run"):
        W.prepare_case(W.Case("two", "rbc", 0.1, 2.5, False, 12.0, "two"), str(flow), from_gel=str(out))


def test_log_step_reads_thermo_lines_only(tmp_path):
    """The progress bar's step: the last thermo line, not a count such as "236000 atoms in group memb"."""
    log = tmp_path / "log.lammps.0"
    log.write_text("Step Temp E_pair TotEng\n       0   1.0  -2.0  -1.0\n     500   1.1  -2.1  -1.1\n"
                   "Loop time of 8.2 on 2 procs for 500 steps with 236000 atoms\n"
                   "236000 atoms in group memb\n")
    assert W._log_step(str(log)) == 500
