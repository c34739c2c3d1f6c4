"""Tests of userrbc.units: unit system, WLC-POW mapping, moduli, LAMMPS include files, `units` subcommand."""

import json
import math
import os
import subprocess
import sys

import pytest

from userrbc import units as U

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
POT = os.path.join(ROOT, "potentials")
from _pyenv import PYTHON, env as _env  # noqa: E402
ENV = _env()


def run_cli(*args, cwd=None):
    return subprocess.run([PYTHON, "-m", "userrbc", *args], capture_output=True, text=True, env=ENV, cwd=cwd)


@pytest.fixture(scope="module")
def l0():
    with open(os.path.join(POT, "rbc_500.json")) as fh:
        return json.load(fh)["edge_length_mean"]


@pytest.fixture(scope="module")
def params(l0):
    return U.membrane_parameters(U.Physical(), l0_mean_um=l0, nv=500)


def test_temperature_from_seed():
    # seed: kappa = 70 kBT = 3e-19 J  =>  T ~ 310 K (body temperature), not 296 K
    T = 3e-19 / (70 * U.KB)
    assert abs(T - 310) < 1.0
    assert abs(U.Physical().kappa - 3e-19) / 3e-19 < 0.002
    assert U.T_BODY == 310.0


def test_unit_system_definition():
    u = U.UnitSystem.from_physics(T=310, eta=1.2e-3)
    assert u.length_m == 1e-6
    assert abs(u.energy_J - U.KB * 310) < 1e-30
    assert abs(u.time_s - 1.2e-3 * 1e-18 / (U.KB * 310)) / u.time_s < 1e-14
    assert abs(u.mass_kg - u.energy_J * u.time_s ** 2 / 1e-12) / u.mass_kg < 1e-14
    assert abs(u.to_sim(U.KB * 310, "energy") - 1.0) < 1e-14
    assert abs(u.to_sim(1.2e-3, "viscosity") - 1.0) < 1e-12          # eta_sim = 1 by construction
    u2 = U.UnitSystem.from_physics(T=310, eta=1.2e-3, length_um=0.5, kBT_sim=0.2, eta_sim=50)
    assert abs(u2.to_sim(U.KB * 310, "energy") - 0.2) < 1e-14
    assert abs(u2.to_sim(1.2e-3, "viscosity") - 50) < 1e-10
    assert abs(u2.to_sim(1e-6, "length") - 2.0) < 1e-14


@pytest.mark.parametrize("dim", sorted(U.DIMENSIONS))
def test_round_trip(dim):
    for u in (U.UnitSystem.from_physics(), U.UnitSystem.from_physics(T=296, eta=1.0e-3, length_um=0.37,
                                                                       kBT_sim=0.0945, eta_sim=23.0)):
        for v in (1.0, 4.8e-6, 3.3e-19, 123.456):
            assert abs(u.to_si(u.to_sim(v, dim), dim) - v) <= 1e-14 * abs(v)
            assert abs(u.to_sim(u.to_si(v, dim), dim) - v) <= 1e-14 * abs(v)


def test_dimension_consistency():
    u = U.UnitSystem.from_physics()
    # force = energy/length, stress modulus = force/length, viscosity = pressure*time, mass = force*time^2/length
    assert math.isclose(u.factor("force"), u.factor("energy") / u.factor("length"), rel_tol=1e-14)
    assert math.isclose(u.factor("modulus2d"), u.factor("force") / u.factor("length"), rel_tol=1e-14)
    assert math.isclose(u.factor("viscosity"), u.factor("pressure") * u.factor("time"), rel_tol=1e-14)
    assert math.isclose(u.factor("mass"), u.factor("force") * u.factor("time") ** 2 / u.factor("length"),
                        rel_tol=1e-14)
    assert math.isclose(u.factor("mass"), u.mass_kg, rel_tol=1e-14)


def test_mu0_reproduced(params):
    u = U.UnitSystem.from_physics()
    p, kp, l0 = params["rbc_p"], params["rbc_kp"], params["rbc_l0"]
    mu0 = U.wlc_pow_mu0(p, kp, l0, params["rbc_kBT"], params["rbc_x0"], params["rbc_m"])
    assert abs(u.to_si(mu0, "modulus2d") - 4.8e-6) / 4.8e-6 < 1e-9
    assert abs(mu0 - params["rbc_mu0"]) / mu0 < 1e-12


def test_force_vanishes_at_l0(params):
    p, kp, l0, x0 = params["rbc_p"], params["rbc_kp"], params["rbc_l0"], params["rbc_x0"]
    F = U.wlc_pow_force(l0, p, kp, l0 / x0, params["rbc_kBT"], params["rbc_m"])
    scale = kp / l0 ** params["rbc_m"]
    assert abs(F) < 1e-12 * scale
    # attractive beyond l0, repulsive below
    assert U.wlc_pow_force(1.1 * l0, p, kp, l0 / x0, 1.0, 2.0) < 0 < U.wlc_pow_force(0.9 * l0, p, kp, l0 / x0, 1, 2)


def test_mu0_formula_by_finite_difference():
    """Cross-check of the closed form for p: a general m and x0 reproduce the requested mu0."""
    for x0, m, l0, mu0 in ((1 / 2.2, 2.0, 0.56, 1121.5), (0.4, 3.0, 0.3, 500.0), (0.5, 2.0, 1.0, 10.0)):
        p = U.wlc_pow_p(mu0, l0, 1.0, x0, m)
        kp = U.wlc_pow_kp(p, l0, 1.0, x0, m)
        assert abs(U.wlc_pow_mu0(p, kp, l0, 1.0, x0, m) - mu0) / mu0 < 1e-12
        assert abs(U.wlc_pow_force(l0, p, kp, l0 / x0, 1.0, m)) < 1e-10 * kp / l0 ** m


def test_si_and_sim_p_agree(params, l0):
    # computing p directly in SI gives the same length
    kBT = U.KB * 310
    p_si = U.wlc_pow_p(4.8e-6, l0 * 1e-6, kBT, 1 / 2.2, 2.0)
    assert abs(p_si / 1e-6 - params["rbc_p"]) / params["rbc_p"] < 1e-12
    assert 1e-9 < p_si < 1e-8          # a few nm, as in FCK2010-type models


def test_bending_and_theta0(params):
    assert abs(params["rbc_kappa"] - 70.0) < 1e-9
    assert abs(params["rbc_kb"] - 2 * 70 / math.sqrt(3)) < 1e-9
    assert abs(params["rbc_theta0"] - 6.958) < 0.001


def test_constraints_and_moduli(params):
    mu0 = params["rbc_mu0"]
    assert abs(params["rbc_ka"] / mu0 - 49) < 1e-12 and abs(params["rbc_kd"] / mu0 - 1) < 1e-12
    assert abs(params["rbc_kv"] / mu0 - 50) < 1e-12        # per um
    K = 2 * mu0 + params["rbc_ka"] + params["rbc_kd"]
    assert abs(params["rbc_K"] - K) < 1e-9 * K
    assert abs(params["rbc_Y"] - 4 * K * mu0 / (K + mu0)) < 1e-9 * K
    # FCK2010 model units: mu0 = 100, ka = 4900, kd = 100 give Y = 392.453
    assert abs(U.youngs_modulus(100, U.area_modulus(100, 4900, 100)) - 392.453) < 1e-3
    assert abs(params["rbc_Y"] / mu0 - 3.92453) < 1e-5
    u = U.UnitSystem.from_physics()
    assert abs(u.to_si(params["rbc_Y"], "modulus2d") * 1e6 - 18.84) < 0.01    # uN/m


def test_targets(params):
    assert params["rbc_A0"] == pytest.approx(133.0, rel=1e-12)
    assert params["rbc_V0"] == pytest.approx(93.0, rel=1e-12)
    assert params["rbc_kBT"] == pytest.approx(1.0, rel=1e-14)
    assert params["rbc_eta"] == pytest.approx(1.0, rel=1e-12)


def test_rigid(l0, params):
    r = U.membrane_parameters(U.Physical(), l0_mean_um=l0, nv=500, rigid=True)
    assert r["rbc_mu0"] == pytest.approx(10 * params["rbc_mu0"], rel=1e-12)
    assert r["rbc_p"] == pytest.approx(params["rbc_p"] / 10, rel=1e-12)
    assert r["rbc_kp"] == pytest.approx(params["rbc_kp"] * 10, rel=1e-12)
    assert r["rbc_kb"] == pytest.approx(params["rbc_kb"] * 10, rel=1e-12)
    assert r["rbc_theta0"] == params["rbc_theta0"]
    for k in ("rbc_ka", "rbc_kd", "rbc_kv"):
        assert r[k] == params[k]
    rc = U.membrane_parameters(U.Physical(), l0_mean_um=l0, nv=500, rigid=True, rigid_constraints=True)
    for k in ("rbc_ka", "rbc_kd", "rbc_kv"):
        assert rc[k] == pytest.approx(10 * params[k], rel=1e-12)
    u = U.UnitSystem.from_physics()
    mu = U.wlc_pow_mu0(r["rbc_p"], r["rbc_kp"], r["rbc_l0"], 1.0, r["rbc_x0"], r["rbc_m"])
    assert abs(u.to_si(mu, "modulus2d") - 48e-6) / 48e-6 < 1e-9


def test_membrane_viscosity(l0):
    r = U.membrane_parameters(U.Physical(eta_m=2.2e-8), l0_mean_um=l0, nv=500)
    gT, gC = r["rbc_gammaT"], r["rbc_gammaC"]
    assert 3 * gC >= gT
    assert abs(math.sqrt(3) * gT + math.sqrt(3) * gC / 4 - r["rbc_eta_m"]) < 1e-12 * r["rbc_eta_m"]


def test_include_files_match_committed(tmp_path):
    for extra, name, tpl in (([], "rbc_params.in", "rbc_500"), (["--rigid"], "rbc_params_rigid.in", "rbc_500"),
                             ([], "rbc_params_sf95.in", "rbc_500_sf95")):
        out = tmp_path / name
        r = run_cli("units", "--template", f"potentials/{tpl}.json", *extra, "--quiet", "-o", str(out), cwd=ROOT)
        assert r.returncode == 0, r.stderr
        with open(os.path.join(POT, name)) as fh:
            committed = fh.read()
        assert out.read_text() == committed


def test_include_file_content():
    vals = {}
    for ln in open(os.path.join(POT, "rbc_params.in")):
        if ln.startswith("variable"):
            w = ln.split()
            assert w[2] == "index"
            vals[w[1]] = float(w[3])
    for k in ("rbc_kBT", "rbc_p", "rbc_x0", "rbc_m", "rbc_kb", "rbc_theta0", "rbc_ka", "rbc_kd", "rbc_kv",
              "rbc_A0", "rbc_V0"):
        assert k in vals
    assert vals["rbc_kBT"] == 1.0 and vals["rbc_m"] == 2.0 and abs(vals["rbc_x0"] - 1 / 2.2) < 1e-10
    # values written with 10 significant digits still reproduce mu0 to 1e-9
    kp = U.wlc_pow_kp(vals["rbc_p"], vals["rbc_l0"], 1.0, vals["rbc_x0"], vals["rbc_m"])
    mu0 = U.wlc_pow_mu0(vals["rbc_p"], kp, vals["rbc_l0"], 1.0, vals["rbc_x0"], vals["rbc_m"])
    assert abs(mu0 - vals["rbc_mu0"]) / mu0 < 1e-9


def test_cli_table():
    r = run_cli("units", "--template", "potentials/rbc_500.json", cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert "rbc_p" in r.stdout and "rbc_kb" in r.stdout and "4.8e-06 N/m" in r.stdout
    r = run_cli("units", "--nv", "162", "--quiet", cwd=ROOT)       # generates the mesh itself
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("args,needle", [
    (["--l0", "-1"], "l0"),
    (["--x0", "1.5"], "x0"),
    (["--template", "no/such/file.json"], "cannot read"),
    (["--T", "0"], "T must be positive"),
    (["--nv", "3"], "at least 4"),
    (["--shape", "cube"], "unknown shape"),
    (["--kappa", "70", "--kappa-J", "3e-19"], "not allowed"),
    (["--rigid-factor", "abc"], "invalid float"),
])
def test_cli_bad_input(args, needle):
    r = run_cli("units", *args, "--quiet", cwd=ROOT)
    assert r.returncode != 0
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert "error" in lines[0] and needle in lines[0], lines[0]
