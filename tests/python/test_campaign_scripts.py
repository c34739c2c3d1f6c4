"""The campaign's shell drivers: run_campaign.sh and scripts/cluster/campaign_slurm.sh share the case lists of
examples/trends/campaign_args.sh; the Slurm driver submits its chain of jobs (a stand-in sbatch records them)."""
import os
import subprocess

from _pyenv import PYTHON, ROOT, env

SLURM = os.path.join(ROOT, "scripts", "cluster", "campaign_slurm.sh")
ARGS = os.path.join(ROOT, "examples", "trends", "campaign_args.sh")

FAKE_SBATCH = """#!/bin/bash
n=$(( $(wc -l < "$SBATCH_LOG" 2>/dev/null || echo 0) + 101 ))
echo "$n $*" >> "$SBATCH_LOG"
echo "$n"
"""


def _args(extra_env, var):
    out = subprocess.run(["bash", "-c", f'source "{ARGS}"; printf "%s\\n" "${{{var}[@]}}"'],
                         env=env(**extra_env), capture_output=True, text=True, check=True).stdout
    return out.split("\n")[:-1]


def test_campaign_args_defaults_and_settings():
    gel = _args({}, "GEL_ARGS")
    assert gel[:4] == ["--protocol", "implicit", "--out", "runs/trends/gel"]
    assert gel[gel.index("--phi") + 1] == "0.2,0.25,0.35" and gel[gel.index("--extras") + 1] == "rigid,sphere"
    assert gel[gel.index("--nsteps") + 1] == "21400" and gel[gel.index("--ndump") + 1] == "2140"
    flow = _args({"OUT": "x", "BOX": "50", "FLOW_STEPS": "8"}, "FLOW_ARGS")
    assert flow[:4] == ["--from-gel", "x/gel", "--out", "x/flow"]
    assert flow[flow.index("--box") + 1] == "50" and flow[flow.index("--ndump") + 1] == "1"
    assert _args({"OUT": "x"}, "CLAIMS_ARGS") == ["x/flow/report", "--static", "x/gel/report", "--also",
                                                   "x/gel/report", "-o", "x"]


def test_slurm_submit_chains_build_gels_and_stage2(tmp_path):
    sb = tmp_path / "sbatch"
    sb.write_text(FAKE_SBATCH)
    sb.chmod(0o755)
    log = tmp_path / "sbatch.log"
    e = {"SBATCH": str(sb), "SBATCH_LOG": str(log), "OUT": str(tmp_path / "camp"), "BOX": "12", "REPLICAS": "2",
         "EPS": "0,4.4", "GEL_STEPS": "40", "SBATCH_ARGS": "--account=me"}
    p = subprocess.run(["bash", SLURM, "submit"], env=env(**e), capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    calls = log.read_text().splitlines()
    assert len(calls) == 3, calls
    assert calls[0].startswith("101 --parsable --account=me --ntasks=1") and f"bash {SLURM} build gel" in calls[0]
    # 3 phi x 2 eps RBC gels, rigid and sphere at 2 eps; 2 replicas each: 20 gels
    assert "--dependency=afterok:101 --array=0-19" in calls[1] and calls[1].endswith(f"{SLURM} case gel")
    assert "--dependency=afterany:102" in calls[2] and f"bash {SLURM} stage2" in calls[2]
    assert "20 gels as array 102" in p.stdout
    assert not (tmp_path / "camp").exists()  # submit builds nothing itself: the build job does


def test_slurm_usage_and_bad_stage(tmp_path):
    p = subprocess.run(["bash", SLURM], env=env(OUT=str(tmp_path)), capture_output=True, text=True)
    assert p.returncode == 2 and "usage:" in p.stderr
    p = subprocess.run(["bash", SLURM, "case", "fluid"], env=env(OUT=str(tmp_path)), capture_output=True, text=True)
    assert p.returncode == 2 and "unknown stage 'fluid'" in p.stderr


def test_collect_copies_and_draws_the_committed_campaign(tmp_path):
    """collect.py on a campaign directory rebuilt from the committed reports: it copies, draws trends.png and
    esr.png, and writes the manifest with the wall time and the esr predictions."""
    import shutil
    camp = os.path.join(ROOT, "examples", "trends", "campaign")
    out = tmp_path / "out"
    for stage in ("gel", "flow"):
        shutil.copytree(os.path.join(camp, stage), out / stage / "report")
    for f in ("claims.md", "claims.csv", "structure.csv"):
        shutil.copy(os.path.join(camp, f), out / f)
    (out / "campaign.log").write_text("run_campaign: finished in 3000 s: ...\n")
    dest = tmp_path / "dest"
    p = subprocess.run([PYTHON, os.path.join(ROOT, "examples", "trends", "collect.py"), str(out), str(dest),
                        "--log", str(out / "campaign.log")], env=env(), capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    for png in ("trends.png", "esr.png"):
        assert (dest / png).stat().st_size > 20000
    man = (dest / "MANIFEST.md").read_text()
    assert "Wall time 3000 s (0.83 h) on 2 ranks: 1.67 core-hours" in man and "295 mg/dl" in man
    # which points have settled by issue 18's criterion, from the reports' <q>_settled columns
    assert "- stage 1, mean_l: settled in 20 of 20 points" in man
    assert "- stage 2, k: settled in 6 of 8 points; not in rbc phi=0.25 ε 1.25 (-0.308 against ±0.081)" in man
    assert (dest / "flow" / "table.csv").read_text() == open(os.path.join(camp, "flow", "table.csv")).read()


def _replicas(d, rows):
    os.makedirs(os.path.join(d, "report"), exist_ok=True)
    with open(os.path.join(d, "report", "replicas.csv"), "w") as fh:
        fh.write("case,replica,group,eps,mean_l,p_phi,k,k_err\n")
        for r in rows:
            fh.write(",".join(str(x) for x in r) + "\n")


def test_compare_with_one_replica_per_protocol(tmp_path):
    """run_checks.sh regime compares sweeps of one replica each: no interval, but the table and the figure
    (before, the figure's error bars of NaN only stopped compare.py)."""
    a, b = str(tmp_path / "a"), str(tmp_path / "b")
    _replicas(a, [("c0", 0, "rbc phi=0.25", 0, 7.3, 0, 0.304, 0.003), ("c4", 0, "rbc phi=0.25", 4.4, 8.1, 1, 0.737, 0.004)])
    _replicas(b, [("c0", 0, "rbc phi=0.25", 0, 7.2, 0, 0.304, 0.017), ("c4", 0, "rbc phi=0.25", 4.4, 8.0, 1, 0.736, 0.019)])
    out = tmp_path / "cmp"
    r = subprocess.run([PYTHON, os.path.join(ROOT, "examples", "trends", "compare.py"), "--out", str(out),
                        "--group", "rbc phi=0.25", f"Re8.7={a}", f"Re2.2={b}"],
                       env=env(MPLBACKEND="Agg"), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (out / "compare.png").stat().st_size > 0
    rows = (out / "compare.csv").read_text().splitlines()
    assert len(rows) == 1 + 3 * 2 * 2
    assert "k       eps=4.4  Re2.2        n=1 0.736 ± nan" in r.stdout
    assert "(run's own SE 0.019)" in r.stdout          # the single run's error, which the figure draws


def test_run_checks_refuses_unknown_checks_and_box36_without_box(tmp_path):
    """run_checks.sh names what it needs: box36 compares with the 24 um gels of box, and an unknown check is
    a usage error (neither starts a run)."""
    checks = os.path.join(ROOT, "examples", "trends", "run_checks.sh")
    camp = tmp_path / "camp"
    _replicas(str(camp / "gel"), [("c0", 0, "rbc phi=0.25", 0, 7.3, 0, "", "")])
    e = env(CAMPAIGN=str(camp), LMP="/nonexistent/lmp")
    p = subprocess.run(["bash", checks, "box36"], env=e, capture_output=True, text=True)
    assert p.returncode == 1 and "box36 needs box first" in p.stderr
    p = subprocess.run(["bash", checks, "box48"], env=e, capture_output=True, text=True)
    assert p.returncode == 2 and "unknown check 'box48' (box, boxk, box36, validate, validate14, ageing, replicas, regime)" in p.stderr
    assert not (camp / "checks").exists()
    # replicas runs its own cases: without a campaign report it starts (and fails here at the missing LAMMPS),
    # while a check that needs the report names it before any run
    p = subprocess.run(["bash", checks, "replicas", "ageing"], env=env(CAMPAIGN=str(tmp_path / "none"),
                       LMP="/nonexistent/lmp"), capture_output=True, text=True)
    assert p.returncode == 1 and "(check 'ageing' needs it)" in p.stderr
    p = subprocess.run(["bash", checks, "replicas"], env=env(CAMPAIGN=str(tmp_path / "none"), LMP="/nonexistent/lmp"),
                       capture_output=True, text=True)
    assert "no campaign report" not in p.stderr


def _part(camp, out, groups, stages):
    """A campaign directory holding only ``groups`` of the committed reports of ``camp``, as one part."""
    import csv
    import json
    for stage in stages:
        src, d = os.path.join(camp, stage), out / stage / "report"
        os.makedirs(d)
        for f in ("table.csv", "replicas.csv", "trends.csv"):
            with open(os.path.join(src, f), newline="") as fh:
                rd = csv.DictReader(fh)
                rows = [r for r in rd if r["group"].split(" static")[0] in groups]
                names = rd.fieldnames
            with open(d / f, "w", newline="") as fh:
                w = csv.DictWriter(fh, fieldnames=names)
                w.writeheader()
                w.writerows(rows)
        t = json.load(open(os.path.join(src, "table.json")))
        for k in ("rows", "replicas", "trends_paired_by_replica"):
            t[k] = [r for r in t[k] if r["group"].split(" static")[0] in groups]
        t["fits_k_A_plus_B_l2"] = {g: v for g, v in t["fits_k_A_plus_B_l2"].items() if g in groups}
        json.dump(t, open(d / "table.json", "w"))
        os.makedirs(out / stage / "case0")
        (out / stage / "case0" / "case.json").write_text("{}")


def test_collect_in_parts_merges_to_the_whole_campaign(tmp_path):
    """A campaign collected in two parts (stage-1 groups only, then the two-stage groups): the merged reports
    hold every row once, and the claim table made from them is the whole campaign's."""
    import csv
    import json
    camp = os.path.join(ROOT, "examples", "trends", "campaign")
    collect = os.path.join(ROOT, "examples", "trends", "collect.py")
    a, b, dest = tmp_path / "a", tmp_path / "b", tmp_path / "dest"
    _part(camp, a, {"rbc phi=0.20", "rigid phi=0.25", "sphere phi=0.25"}, ("gel",))
    _part(camp, b, {"rbc phi=0.25", "rbc phi=0.35"}, ("gel", "flow"))
    (a / "campaign.log").write_text("run_campaign: finished in 1000 s: ...\n")
    (b / "campaign.log").write_text("run_campaign: finished in 2000 s: ...\n")

    def run(out, part):
        p = subprocess.run([PYTHON, collect, str(out), str(dest), "--part", part, "--log", str(out / "campaign.log")],
                           env=env(MPLBACKEND="Agg"), capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
    run(a, "extras")
    assert not (dest / "claims.md").exists() and not (dest / "flow").exists()
    assert "stage 2 not collected yet" in (dest / "MANIFEST.md").read_text()
    run(b, "core")
    run(b, "core")                                     # re-collecting a part replaces its rows
    for stage in ("gel", "flow"):
        for f in ("replicas.csv", "table.csv", "trends.csv"):
            def rows(p):
                with open(p, newline="") as fh:
                    return sorted(tuple(sorted(r.items())) for r in csv.DictReader(fh))
            assert rows(dest / stage / f) == rows(os.path.join(camp, stage, f)), (stage, f)
    table = [ln for ln in (dest / "claims.md").read_text().splitlines() if ln.startswith("| ")]
    assert table == [ln for ln in open(os.path.join(camp, "claims.md")).read().splitlines() if ln.startswith("| ")]
    man = (dest / "MANIFEST.md").read_text()
    assert "Collected in 2 part(s)" in man and "Wall time of all parts 3000 s" in man
    parts = json.load(open(dest / "parts.json"))
    assert parts["extras"]["cases"] == ["gel/case0"] and parts["core"]["cases"] == ["flow/case0", "gel/case0"]
    assert (dest / "trends.png").stat().st_size > 20000 and (dest / "structure.csv").exists()
    assert (dest / "gel" / "l_eps.png").exists()
    p = subprocess.run([PYTHON, collect, str(b), str(dest), "--part", "a/b"], env=env(), capture_output=True,
                       text=True)
    assert p.returncode != 0 and "letters, digits" in p.stderr
