"""Command line ``python -m userrbc.esr``: outputs of every subcommand and one-line errors."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from userrbc.esr.synthetic import cuvette_frame, synthetic_series, write_series_csv

from _pyenv import PYTHON as PY, env as _env  # noqa: E402


def run(*args, cwd=None):
    env = _env(MPLBACKEND="Agg")
    env.pop("USERRBC_ESR_DEBUG", None)
    return subprocess.run([PY, "-m", "userrbc.esr", *map(str, args)], capture_output=True, text=True, env=env,
                          cwd=cwd, timeout=120)


def assert_one_line_error(p, *fragments):
    assert p.returncode != 0, p.stdout
    assert "Traceback" not in p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert lines[0].startswith("userrbc.esr: error: ")
    for f in fragments:
        assert f in lines[0], lines[0]


def test_model_fit_predict_outputs(tmp_path):
    d = tmp_path
    p = run("model", "--fibrinogen", 295, "--noise-mm", 0.1, "--seed", 4, "--csv", d / "m.csv",
            "--json", d / "m.json", "--png", d / "m.png")
    assert p.returncode == 0, p.stderr
    js = json.loads((d / "m.json").read_text())
    assert js["max_rel_diff_closed_vs_ode_h"] < 1e-6 and js["max_rel_diff_closed_vs_ode_dh"] < 1e-6
    assert js["gamma"] == 0.21 and js["h0_mm"] == 40.0
    assert (d / "m.png").stat().st_size > 5000
    p = run("fit", d / "m.csv", "--csv", d / "f.csv", "--json", d / "f.json", "--png", d / "f.png",
            "--table-png", d / "t.png", "--speed-csv", d / "s.csv")
    assert p.returncode == 0, p.stderr
    fit = json.loads((d / "f.json").read_text())["fits"][0]
    assert fit["fibrinogen_mgdl"] == 295.0
    assert abs(fit["gamma"] / 0.21 - 1) < 0.05 and abs(fit["phim"] / 0.85 - 1) < 0.05
    assert abs(fit["t0_s"] / 1600 - 1) < 0.05 and fit["sigma_gamma"] > 0
    assert (d / "f.csv").read_text().startswith("sample,fibrinogen_mgdl,v0_um_s")
    for png in ("f.png", "t.png"):
        assert (d / png).stat().st_size > 5000
    assert len((d / "s.csv").read_text().splitlines()) > 100
    p = run("predict", "--fibrinogen", 150, 300, 450, "--table", "illustrative", "--csv", d / "p.csv",
            "--json", d / "p.json", "--png", d / "p.png")
    assert p.returncode == 0, p.stderr
    pj = json.loads((d / "p.json").read_text())
    assert "Brust" in pj["assumptions"]["fibrinogen_to_eps"]
    esr = [q["westergren_1h_mm"] for q in pj["predictions"]]
    assert esr == sorted(esr) and esr[0] > 0
    assert (d / "p.png").stat().st_size > 5000
    assert "illustrative" in pj["assumptions"]["structure_table"]


def test_table_then_predict_with_paper_curves(tmp_path):
    d = tmp_path
    (d / "rep").mkdir()
    (d / "rep" / "table.csv").write_text(
        "case,n_replicas,group,kind,phi,eps,static,mean_l,mean_l_ci95,k,k_ci95\n"
        "a,3,rbc phi=0.35,rbc,0.35,0,False,5.0,0.1,0.30,0.05\n"
        "b,3,rbc phi=0.35,rbc,0.35,2.5,False,5.5,0.2,0.45,0.08\n"
        "c,3,rbc phi=0.35,rbc,0.35,4.4,False,5.9,0.2,0.60,0.10\n")
    p = run("table", d / "rep", "-o", d / "s.csv", "--note", "test campaign")
    assert p.returncode == 0, p.stderr
    assert (d / "s.csv").read_text().startswith("# test campaign\nphi,eps,l,l_ci95,k,k_ci95,n\n0.35,0,5,")
    p = run("predict", "--fibrinogen", 74, 147, 295, "--table", d / "s.csv", "--paper-curves",
            "--json", d / "p.json", "--png", d / "p.png")
    assert p.returncode == 0, p.stderr
    pj = json.loads((d / "p.json").read_text())
    assert pj["assumptions"]["structure_kind"] == "k"
    g = [q["gamma"] for q in pj["predictions"]]
    # gamma ~ 1/k: k doubles from eps 0 to 4.4
    assert g[0] > g[1] > g[2] and (d / "p.png").stat().st_size > 5000
    p = run("predict", "--fibrinogen", 100, "--table", "illustrative", "--use", "k")
    assert p.returncode == 2 and "pore sizes only" in p.stderr


def test_fit_minutes_csv_and_several_samples(tmp_path):
    files = []
    for fib, seed in ((147, 1), (295, 2)):
        t, h = synthetic_series(fib, seed=seed)
        f = tmp_path / f"s{fib}.csv"
        write_series_csv(str(f), t, h, time_unit="min", meta={"fibrinogen_mgdl": fib})
        files.append(f)
    from userrbc.esr.cli import main  # in-process (same code path) to keep the file fast
    assert main(["fit", *map(str, files), "--json", str(tmp_path / "f.json")]) == 0
    fits = json.loads((tmp_path / "f.json").read_text())["fits"]
    assert [f["fibrinogen_mgdl"] for f in fits] == [147.0, 295.0]
    assert abs(fits[0]["gamma"] / 0.69 - 1) < 0.05 and abs(fits[1]["gamma"] / 0.21 - 1) < 0.05


def test_cuvette_and_network_outputs(tmp_path):
    frames = tmp_path / "frames"
    frames.mkdir()
    for i, hs in enumerate([(36.0, 30.0), (33.0, 27.0), (30.0, 25.0)]):
        Image.fromarray(cuvette_frame(hs, fill_mm=36.0, seed=i)).save(frames / f"img{i + 1}.png")
    p = run("cuvette", frames, "--px-per-mm", 10, "--csv", tmp_path / "h.csv", "--json", tmp_path / "h.json",
            "--png", tmp_path / "ov.png", "--plot", tmp_path / "ht.png", "--fibrinogen", 200, 300)
    assert p.returncode == 0, p.stderr
    h = json.loads((tmp_path / "h.json").read_text())
    got = np.array([c["h_mm"] for c in h["cuvettes"]]).T
    assert np.allclose(got, [(36, 30), (33, 27), (30, 25)], atol=0.2)
    assert h["t_s"] == [0.0, 60.0, 120.0]
    text = (tmp_path / "h.csv").read_text()
    assert "time_s,h_mm_1,h_mm_2" in text and "# fibrinogen_mgdl: 200, 300" in text
    assert (tmp_path / "ov.png").stat().st_size > 5000
    # network: one bright-void image with 4 known square pores
    img = np.full((80, 80), 60, np.uint8)
    for r, c, s in ((10, 10, 6), (10, 40, 10), (40, 10, 8), (50, 50, 12)):
        img[r:r + s, c:c + s] = 210
    Image.fromarray(img).save(tmp_path / "net_fib300.png")
    p = run("network", tmp_path / "net_fib300.png", "--um-per-px", 0.5, "--smooth-px", 0, "--csv", tmp_path / "n.csv",
            "--summary-csv", tmp_path / "ns.csv", "--json", tmp_path / "n.json", "--png", tmp_path / "n.png",
            "--overlay-dir", tmp_path)
    assert p.returncode == 0, p.stderr
    nj = json.loads((tmp_path / "n.json").read_text())
    assert nj["images"][0]["n_pores"] == 4 and nj["by_fibrinogen"][0]["fibrinogen_mgdl"] == 300.0
    assert nj["images"][0]["mean_size_um"] == pytest.approx(0.5 * np.mean([6, 10, 8, 12]))
    assert (tmp_path / "net_fib300_pores.png").exists() and (tmp_path / "n.png").exists()


# ---------------------------------------------------------------- errors: one line, non-zero, no traceback
def in_process(args, capsys):
    from userrbc.esr.cli import main
    code = main([str(a) for a in args])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and err[0].startswith("userrbc.esr: error: "), err
    return err[0]


def test_error_malformed_csv(tmp_path, capsys):
    f = tmp_path / "bad.csv"
    f.write_text("time_s,h_mm\n0,40\n60,39.x\n")
    assert_one_line_error(run("fit", f), "line 3", "39.x")
    g = tmp_path / "nohead.csv"
    g.write_text("0,40\n60,39\n")
    assert "missing header" in in_process(["fit", g], capsys)
    assert "no such file" in in_process(["fit", tmp_path / "missing.csv"], capsys)
    h = tmp_path / "ragged.csv"
    h.write_text("time_min,h_mm\n0,40\n1,39,7\n")
    assert "expected 2 fields" in in_process(["fit", h], capsys)


def test_error_non_monotonic_heights(tmp_path):
    t, h = synthetic_series(147, seed=0)
    f = tmp_path / "rise.csv"
    write_series_csv(str(f), t, 40.0 - h + 10.0, time_unit="s")
    assert_one_line_error(run("fit", f), "not monotonic")


def test_error_image_without_interface(tmp_path, capsys):
    Image.fromarray(np.full((200, 150, 3), 235, np.uint8)).save(tmp_path / "blank.png")
    assert_one_line_error(run("cuvette", tmp_path / "blank.png", "--mm-per-px", 0.1), "no interface")
    plasma_only = cuvette_frame([0.0], fill_mm=36.0)
    Image.fromarray(plasma_only).save(tmp_path / "plasma.png")
    assert "no interface" in in_process(["cuvette", tmp_path / "plasma.png", "--mm-per-px", 0.1], capsys)
    (tmp_path / "notimage.png").write_text("hello")
    assert "cannot read image" in in_process(["cuvette", tmp_path / "notimage.png"], capsys)


def test_error_non_physical_parameters_subprocess():
    assert_one_line_error(run("model", "--gamma", 0.5, "--phim", 0.40), "must exceed phi0")
    assert_one_line_error(run("model", "--fibrinogen", 147, "--eta-mpas", -1.2), "viscosity eta must be > 0")


@pytest.mark.parametrize("args,msg", [
    (("model", "--gamma", 0.5, "--phim", 0.45), "must exceed phi0"),
    (("model", "--fibrinogen", 147, "--phi0", 1.5), "phi0 must lie in"),
    (("model", "--gamma", -1, "--phim", 0.8), "gamma must be > 0"),
    (("model", "--fibrinogen", 147, "--drho", -80), "density difference"),
    (("model", "--fibrinogen", 100), "no paper set"),
    (("predict", "--fibrinogen", 200, "--phim", 0.3), "phi_m"),
    (("predict", "--fibrinogen", -5), "fibrinogen"),
    (("cuvette", "x.png", "--mm-per-px", -1), "scale must be > 0"),
    (("model", "--no-such-option"), "unrecognized arguments"),
    ((), None),
])
def test_error_lines_in_process(args, msg, capsys):
    """Same main() as the subprocess runs, in-process to keep the file fast."""
    from userrbc.esr.cli import main
    code = main([str(a) for a in args])
    err = capsys.readouterr().err.strip().splitlines()
    if msg is None:  # no subcommand: help, non-zero
        assert code == 1
        return
    assert code == 2 and len(err) == 1 and err[0].startswith("userrbc.esr: error: ") and msg in err[0], err


def test_fit_with_non_physical_phi0(tmp_path, capsys):
    t, h = synthetic_series(147, seed=0)
    f = tmp_path / "ok.csv"
    write_series_csv(str(f), t, h)
    assert "phi0 must lie in" in in_process(["fit", f, "--phi0", 0], capsys)
