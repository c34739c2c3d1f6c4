"""The paper's sweep: build every case, run LAMMPS, analyse, tabulate and plot (doc/suspension.md,
doc/gel-analysis.md).

``python -m userrbc sweep run --out runs/sweep --lmp build/lmp_rbc --np 2`` runs the default sweep: φ ∈ {0.2, 0.25,
0.35} × ε ∈ {0, 1.25, 2.5, 3.5, 4.4} kBT with deformable RBCs under sedimentation forcing, plus rigid RBCs,
spheres and the static (no-flow) case at φ = 0.25.  ``--reduced`` gives the README's quick sweep (one φ, a few ε,
a small box, short runs).  Every case lives in ``<out>/<case>/`` (case.json, data.suspension, case.vars,
log.lammps, dumps); a case with a ``done`` file is skipped, an interrupted case resumes from its last restart file,
so re-running the same command continues the sweep.  Progress is a one-line text bar on stderr.  At the end the
analysis runs on every case and ``<out>/report/`` receives table.csv, replicas.csv, table.json and the figures.
``--replicas N`` adds independent replicas ``<case>_r<r>`` (:func:`replicate`); the table gives their means and
95 % intervals.

The deck is the plain LAMMPS input file ``examples/sweep/in.suspension`` (:data:`DECK`): every case runs it in its
own directory with the case's variables (:func:`case_vars`: data file, template, φ, ε, run options) given as
``-var NAME VALUE``; the same values are in the case's ``case.vars`` (:func:`vars_text`).  It uses the USER-RBC styles (bond wlc/pow,
dihedral rbc/bend, fix rbc/areavolume, compute rbc/cell, pair sdpd/fluid + rbc/adhesion + rbc/coupling under
hybrid/overlay, fix rbc/sediment) and stock LAMMPS for the rest; :func:`missing_styles` compares what the deck
needs with the style macros in src/USER-RBC/*.h.  At set-up the deck prints one ``SUSPENSION_NUMBERS`` line
(forces, Re, Ma, Sc, Pe, physical time step); the runner copies it into case.json (``numbers``).

``--protocol implicit`` runs examples/trends/in.gel instead (the cells alone under fix rbc/langevin, no fluid:
the gel-formation stage of the two-stage protocol, :data:`DECKS`), and ``--from-gel DIR`` builds every case
from the last frame of a finished implicit sweep with fresh fluid (its second stage; doc/suspension.md).
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import re
import subprocess
import sys
import time
from dataclasses import dataclass, field, asdict

import numpy as np

from .argtypes import json_clean, float_list, nonempty_str, nonneg_float, nonneg_int, open_fraction, positive_float, positive_int
from .paths import data_root, default_lmp
from .progress import Progress

__all__ = ["REQUIRED_STYLES", "DECK", "available_styles", "missing_styles", "deck_defaults", "case_vars",
           "vars_text", "read_numbers", "Case", "paper_cases",
           "reduced_cases", "replicate", "prepare_case", "run_case", "run_sweep", "register_cli"]

ROOT = data_root()   # checkout, installed share/user-rbc or $USER_RBC_ROOT (userrbc.paths)

#: styles the suspension deck uses: (LAMMPS kind, name)
REQUIRED_STYLES = (("bond", "wlc/pow"), ("dihedral", "rbc/bend"), ("fix", "rbc/areavolume"),
                   ("compute", "rbc/cell"), ("pair", "sdpd/fluid"), ("pair", "rbc/adhesion"), ("fix", "rbc/bounce"))

def available_styles(root: str = ROOT) -> dict:
    """{kind: {name: class}} from the ``XxxStyle(name,Class)`` macros in src/USER-RBC/*.h."""
    out = {}
    for h in sorted(glob.glob(os.path.join(root, "src", "USER-RBC", "*.h"))):
        with open(h, errors="replace") as fh:
            for kind, name, cls in re.findall(r"^\s*(\w+)Style\(\s*([^,\s]+)\s*,\s*(\w+)\s*\)", fh.read(), re.M):
                out.setdefault(kind.lower(), {})[name] = cls
    return out


def missing_styles(root: str = ROOT) -> list:
    """The (kind, name) of :data:`REQUIRED_STYLES` not (yet) in src/USER-RBC, plus a sedimentation fix note."""
    av = available_styles(root)
    return [(k, n) for k, n in REQUIRED_STYLES if n not in av.get(k, {})]


def sedimentation_fix(root: str = ROOT):
    """Name of a USER-RBC sedimentation fix if one exists (FixStyle with 'sed' in its name), else None."""
    for n in available_styles(root).get("fix", {}):
        if "sed" in n:
            return n
    return None


def _g(x):
    return f"{x:.10g}"


#: the suspension deck the sweep runs: a plain LAMMPS input file
DECK = os.path.join(ROOT, "examples", "sweep", "in.suspension")
#: the deck of each protocol: ``full`` = cells in SDPD plasma and cytosol under the sedimentation counter-force
#: (in.suspension); ``implicit`` = the cells alone under Stokes-matched Langevin friction, no fluid, no flow
#: (examples/trends/in.gel, the gel-formation stage of the two-stage protocol, examples/trends/README.md)
DECKS = {"full": DECK, "implicit": os.path.join(ROOT, "examples", "trends", "in.gel")}
#: what the decks print when they finish (the runner writes ``done`` only then)
_COMPLETE = re.compile(r"^USER-RBC (suspension|gel) run complete", re.M)


def deck_defaults(path: str = DECK) -> dict:
    """The ``variable NAME index VALUE`` defaults of the deck, read from the deck itself (one source)."""
    out = {}
    with open(path) as fh:
        for ln in fh:
            m = re.match(r"^variable\s+(\w+)\s+index\s+(\S+)", ln)
            if m:
                out.setdefault(m.group(1), m.group(2))
    return out


def case_vars(susp, data_name: str = "data.suspension", deck: str = DECK, **opts) -> dict:
    """The deck variables of a built :class:`~userrbc.suspension.Suspension`: what the data file needs (template,
    parameter file, cytosol, fluid density, φ, ε, the sphere's own A0 and V0) plus the given run options
    (``nsteps=...``, ``dt=...``; any deck variable).  A static case gets ``sed_scale 0``.  ``deck``: the deck
    file (:data:`DECKS`); of the data file's values only those the deck declares are kept, a run option it does
    not declare is an error."""
    T = susp.template
    v = {"data": data_name, "template": T.stem, "params": susp.params.get("params_file", "rbc_params.in"),
         "phi": f"{susp.phi:.6f}", "eps": _g(float(susp.params.get("eps", 0.0))),
         "cytosol": 1 if len(susp.cytosol) else 0, "sdpd_d0": _g(float(susp.params.get("fluid_density", 3.0)))}
    if susp.kind == "sphere":                 # the sphere's own area and volume (stress-free)
        v.update({"rbc_A0": _g(T.area), "rbc_V0": _g(T.volume)})
    if bool(susp.params.get("static", False)):
        v["sed_scale"] = 0
    if sedimentation_fix() != "rbc/sediment":
        v["sedstyle"] = "addforce"
    if "rbc/coupling" not in available_styles().get("pair", {}):
        v["coupling"] = "sdpd"
    known = deck_defaults(deck)
    v = {k: x for k, x in v.items() if k in known or k.startswith("rbc_")}
    for k, x in opts.items():
        if x is None:
            continue
        if k not in known and not k.startswith("rbc_"):      # rbc_*: the parameter file's variables
            raise ValueError(f"unknown deck variable '{k}' (the variables of {os.path.relpath(deck, ROOT)}: "
                             f"{', '.join(sorted(known))})")
        v[k] = _g(x) if isinstance(x, float) else x
    return v


def vars_text(v: dict, header: str = "") -> str:
    """A LAMMPS include file that defines the case's variables (index style: ``-var`` still wins)."""
    out = [f"# {ln}" for ln in header.splitlines()] + \
        [f"variable {k:<12s} index {x}" for k, x in v.items()]
    return "\n".join(out) + "\n"


#: the range in which k was shown converged (doc/suspension.md, "Stokes regime"): Re up to 8.7, the largest deck Re
#: at which a frozen gel's k did not change when Re was divided by 4 (-2.6 +- 5.7 % and -0.7 +- 2.6 % for two
#: gels, Ma 0.092); Ma <= 0.1 for a nearly incompressible fluid.  A case outside it is flagged.
REGIME_LIMITS = {"Re": 8.7, "Ma": 0.1}


def regime_warnings(numbers: dict) -> list:
    """Which of the deck's dimensionless numbers lie outside :data:`REGIME_LIMITS` (one text per number)."""
    out = []
    for k, lim in REGIME_LIMITS.items():
        v = numbers.get(k)
        if v is not None and v == v and v > lim:
            out.append(f"{k} = {v:.3g} > {lim:g}")
    return out


def read_numbers(log_path: str) -> dict:
    """The ``SUSPENSION_NUMBERS`` line in.suspension prints at set-up (forces, Re, Ma, Sc, Pe, dt in s), or the
    ``GEL_NUMBERS`` line of in.gel (friction, damping time, inertia ratio, dt in s), as a dict."""
    try:
        with open(log_path, errors="replace") as fh:
            for ln in fh:
                if ln.startswith(("SUSPENSION_NUMBERS", "GEL_NUMBERS")):
                    w = ln.split()[1:]
                    return {w[i]: float(w[i + 1]) for i in range(0, len(w) - 1, 2)}
    except OSError:
        pass
    return {}


# ----------------------------------------------------------------------------------------------------------------
# cases
# ----------------------------------------------------------------------------------------------------------------
@dataclass
class Case:
    name: str
    kind: str = "rbc"
    phi: float = 0.25
    eps: float = 0.0
    static: bool = False
    box: float = 25.0
    group: str = ""
    seed: int = 1
    build: dict = field(default_factory=dict)
    deck: dict = field(default_factory=dict)
    replica: int = 0
    case_base: str = ""

    def as_dict(self):
        d = asdict(self)
        d["case_base"] = self.case_base or self.name
        return d


#: seed offsets of replica r: packing seed + r·REPLICA_SEED_STEP, deck (thermal noise) seed + r·REPLICA_SEED_STEP
REPLICA_SEED_STEP = 7919


def replicate(cases, n: int) -> list:
    """``n`` independent replicas of every case: replica 0 is the case itself (name and seeds unchanged, so
    existing runs count as replica 0), replica r ≥ 1 is ``<name>_r<r>`` with its own packing (builder seed) and
    thermal noise (deck seed), both offset by r·:data:`REPLICA_SEED_STEP`.  Within one replica the cases of a
    sweep share the packing and the noise (a paired comparison across ε); the intervals of the case table are over
    replicas (doc/gel-analysis.md)."""
    if n < 1:
        raise ValueError(f"--replicas must be >= 1, got {n}")
    out = []
    for c in cases:
        for r in range(n):
            if r == 0:
                out.append(c)
                continue
            deck = dict(c.deck)
            deck["seed"] = int(deck.get("seed", deck_defaults()["seed"])) + r * REPLICA_SEED_STEP
            out.append(Case(f"{c.name}_r{r}", c.kind, c.phi, c.eps, c.static, c.box, c.group,
                            c.seed + r * REPLICA_SEED_STEP, dict(c.build), deck, r, c.case_base or c.name))
    return out


def _name(kind, phi, eps, static=False):
    return f"{kind}_phi{phi:.2f}_eps{eps:g}" + ("_static" if static else "")


def paper_cases(phis=(0.2, 0.25, 0.35), epss=(0.0, 1.25, 2.5, 3.5, 4.4), extra_phi=0.25, box=25.0,
                extras=("rigid", "sphere", "static")) -> list:
    """φ × ε with deformable RBCs, plus rigid RBCs, spheres and the static case at ``extra_phi`` (seed Fig. 4g)."""
    cases = []
    for phi in phis:
        for e in epss:
            cases.append(Case(_name("rbc", phi, e), "rbc", phi, e, False, box, f"rbc phi={phi:.2f}"))
    for x in extras:
        for e in epss:
            if x == "static":
                cases.append(Case(_name("rbc", extra_phi, e, True), "rbc", extra_phi, e, True, box,
                                  f"rbc phi={extra_phi:.2f} static"))
            else:
                cases.append(Case(_name(x, extra_phi, e), x, extra_phi, e, False, box, f"{x} phi={extra_phi:.2f}"))
    return cases


def reduced_cases(phi=0.25, epss=(0.0, 2.5, 4.4), box=16.0) -> list:
    """The README's quick sweep: deformable RBCs at one φ, a few ε, a small box."""
    return [Case(_name("rbc", phi, e), "rbc", phi, e, False, box, f"rbc phi={phi:.2f}") for e in epss]


REDUCED_DECK = dict(nsteps=4000, nrelax=300, ndump=400, nave=50, nthermo=200, nrestart=2000)
#: the quick sweep's run options for the implicit protocol: the same steps and dump times as REDUCED_DECK
REDUCED_IMPLICIT_DECK = dict(nsteps=4300, ndump=430, nthermo=200, nrestart=2000)


def prepare_case(case: Case, out: str, fluid_density=3.0, cytosol=True, gap=0.6, deck_opts=None,
                 build_opts=None, protocol: str = "full", from_gel=None) -> dict:
    """Build the suspension of ``case`` into ``out/<name>/`` (if not there yet): data.suspension, case.vars (the
    deck's variables) and case.json.  ``protocol`` (:data:`DECKS`): ``implicit`` builds the cells alone (no
    fluid) for examples/trends/in.gel.  ``from_gel``: a sweep directory of the implicit protocol; the case's
    cells are then those of the last frame of ``from_gel/<name>/dump.cells.0`` (a finished run), with fresh
    fluid around them (stage 2 of the two-stage protocol, :func:`userrbc.suspension.refill_suspension`)."""
    from . import suspension as S

    if protocol not in DECKS:
        raise ValueError(f"unknown protocol '{protocol}': choose one of {', '.join(DECKS)}")
    deck = DECKS[protocol]
    if protocol == "implicit":
        fluid_density, cytosol = 0.0, False
    d = os.path.join(out, case.name)
    os.makedirs(d, exist_ok=True)
    cj = os.path.join(d, "case.json")
    if all(os.path.exists(os.path.join(d, f)) for f in ("case.json", "data.suspension", "case.vars")):
        with open(cj) as fh:
            return json.load(fh)
    bo = dict(build_opts or {})
    bo.update(case.build)
    # bounce-back membranes take fluid up to FLUID_GAP; the WCA wall (-var wall=wca) needs its sigma free of fluid
    fluid_gap = bo.pop("fluid_gap", S.FLUID_GAP if str((deck_opts or {}).get("wall", "bounce")) == "bounce"
                       else S.FLUID_GAP_WCA)
    if from_gel is not None:
        if protocol != "full":
            raise ValueError("from_gel (stage 2 of the two-stage protocol) needs the full protocol")
        g = os.path.join(from_gel, case.name)
        if not os.path.exists(os.path.join(g, "done")):
            raise ValueError(f"{g}: no finished gel run of case {case.name} (run the implicit protocol first)")
        susp = S.refill_suspension(os.path.join(g, "dump.cells.0"), kind=case.kind, fluid_density=fluid_density,
                                   eps=case.eps, cytosol=cytosol, seed=case.seed, static=case.static,
                                   fluid_gap=fluid_gap, gel_case=os.path.abspath(g))
    else:
        susp = S.build_suspension(box=case.box, phi=case.phi, kind=case.kind, fluid_density=fluid_density,
                                  eps=case.eps, seed=case.seed, gap=gap, cytosol=cytosol, static=case.static,
                                  fluid_gap=fluid_gap, **bo)
    dopts = dict(deck_opts or {})
    dopts.update(case.deck)                    # per-case deck settings (a replica's noise seed)
    S.write_suspension(susp, d, deck=deck, **dopts)
    v = case_vars(susp, deck=deck, **dopts)
    o = deck_defaults(deck)
    o.update({k: str(x) for k, x in v.items()})
    # adhesive contact (percolation, clusters) from the deck's pair potential; eps = 0 runs WCA: no contact
    from .gel.contact import contact_rule
    rule = contact_rule(case.eps, float(o["sigma"]), float(o["rc"]) if case.eps > 0 else "wca")
    nv = susp.n_cells * susp.template.nv
    nf = len(susp.fluid)                       # the plasma: the fluid that carries the counter force
    info = case.as_dict()
    # forces and viscosity as the deck computes them: filled in from its SUSPENSION_NUMBERS line by run_case
    info.update({"f_rbc": None, "f_fl": None, "eta": None})
    info.update({"phi_built": susp.phi, "n_cells": susp.n_cells, "n_vertices": nv, "n_fluid": nf,
                 "n_cytosol": len(susp.cytosol), "volume": float(np.prod(susp.L)),
                 "box_um": susp.L.tolist(), "contact": rule.as_dict(), "contact_cutoff": rule.distance,
                 "template_mol": susp.template.path, "total_steps": int(o.get("nrelax", 0)) + int(o["nsteps"]),
                 "nrelax": int(o.get("nrelax", 0)), "vars": v, "deck": o, "deck_file": os.path.relpath(deck, ROOT),
                 "protocol": protocol,
                 "builder": {k: x for k, x in susp.info.items() if k != "overlap_check"}})
    with open(cj, "w") as fh:
        json.dump(json_clean(info), fh, indent=1, sort_keys=True, default=S._json_default, allow_nan=False)
    return info


def _env():
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    return env


def _last_restart(d):
    rs = [p for p in (os.path.join(d, "restart.a"), os.path.join(d, "restart.b")) if os.path.exists(p)]
    return max(rs, key=os.path.getmtime) if rs else None


def _next_segment(d):
    segs = [int(p.rsplit(".", 1)[1]) for p in glob.glob(os.path.join(d, "log.lammps.*"))
            if p.rsplit(".", 1)[1].isdigit()]
    return max(segs) + 1 if segs else 0


def _log_step(path):
    """Last thermo step printed in a LAMMPS log (first integer column after a 'Step' header)."""
    try:
        with open(path, "rb") as fh:
            fh.seek(0, 2)
            size = fh.tell()
            fh.seek(max(0, size - 8192))
            tail = fh.read().decode(errors="replace").splitlines()
    except OSError:
        return None
    for line in reversed(tail):
        w = line.split()
        if w and w[0].isdigit() and len(w) > 3 and all(_is_number(x) for x in w[1:]):
            return int(w[0])       # a thermo line: numbers only (not e.g. "236000 atoms in group memb")
    return None


def _is_number(x):
    try:
        float(x)
    except ValueError:
        return False
    return True


def run_case(case_dir, lmp, np_=2, mpirun="mpirun", progress=None, name="", extra_vars=None, timeout=None) -> bool:
    """Run (or resume) the LAMMPS job of one case directory; True when it completed (``done`` written)."""
    done = os.path.join(case_dir, "done")
    if os.path.exists(done):
        return True
    with open(os.path.join(case_dir, "case.json")) as fh:
        case = json.load(fh)
    seg = _next_segment(case_dir)
    rs = _last_restart(case_dir)
    var = ["-var", "rbc_root", ROOT, "-var", "segment", str(seg)]
    if rs is not None and seg > 0:
        var += ["-var", "resume", "1", "-var", "restart_from", os.path.basename(rs)]
    for k, v in (extra_vars or {}).items():
        var += ["-var", k, str(v)]
    log = os.path.join(case_dir, f"log.lammps.{seg}")
    launcher = []
    if np_ and np_ > 0 and mpirun:
        launcher = [mpirun, "-n" if os.path.basename(mpirun) == "srun" else "-np", str(np_)]
    cv = []
    for k, x in case.get("vars", {}).items():
        cv += ["-var", k, str(x)]
    deck = os.path.join(ROOT, case.get("deck_file", os.path.relpath(DECK, ROOT)))
    cmd = launcher + [os.path.abspath(lmp), "-in", deck, "-log", os.path.basename(log), "-screen", "none"] + cv + var
    with open(os.path.join(case_dir, f"screen.{seg}.txt"), "w") as scr:
        p = subprocess.Popen(cmd, cwd=case_dir, stdout=scr, stderr=subprocess.STDOUT, env=_env())
        t0 = time.time()
        while p.poll() is None:
            time.sleep(1.0)
            if progress is not None:
                progress.show(name, _log_step(log), case.get("total_steps"))
            if timeout and time.time() - t0 > timeout:
                p.kill()
                p.wait()
                return False
    ok = p.returncode == 0
    if ok:
        try:
            with open(log) as fh:
                ok = _COMPLETE.search(fh.read()) is not None
        except OSError:
            ok = False
    numbers = read_numbers(log)
    if numbers:                                 # forces and dimensionless numbers as the deck computed them
        case.update({"numbers": numbers, "f_rbc": numbers.get("f_rbc", 0.0), "f_fl": numbers.get("f_fl", 0.0),
                     "eta": numbers.get("eta", case.get("eta", 1.0))})
        warn = regime_warnings(numbers)
        case["regime_warnings"] = warn
        if warn and not case.get("_regime_warned"):
            stream = progress.stream if progress is not None else sys.stderr
            stream.write(f"\nsweep: warning: case {name or os.path.basename(case_dir)} runs at {', '.join(warn)}: "
                         f"outside the range in which k was shown converged in Re and Ma (Re <= "
                         f"{REGIME_LIMITS['Re']:g}, Ma <= {REGIME_LIMITS['Ma']:g}; doc/suspension.md, Stokes regime)\n")
            case["_regime_warned"] = True
        with open(os.path.join(case_dir, "case.json"), "w") as fh:
            json.dump(json_clean(case), fh, indent=1, sort_keys=True, allow_nan=False)
    if ok:
        with open(done, "w") as fh:
            fh.write(time.strftime("%Y-%m-%d %H:%M:%S\n"))
    return ok


def run_sweep(cases, out, lmp, np_=2, mpirun="mpirun", fluid_density=3.0, deck_opts=None, build_opts=None,
              analyse=True, stream=None, keep_going=True, dry_run=False, protocol="full", from_gel=None) -> dict:
    """Build, run and analyse ``cases`` under ``out`` (module docstring)."""
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "sweep.json"), "w") as fh:
        json.dump({"cases": [c.as_dict() for c in cases], "lmp": lmp, "np": np_, "deck": deck_opts or {},
                   "fluid_density": fluid_density, "protocol": protocol,
                   "from_gel": os.path.abspath(from_gel) if from_gel else None}, fh, indent=1)
    pr = Progress(len(cases), stream)
    status = {}
    for c in cases:
        d = os.path.join(out, c.name)
        if os.path.exists(os.path.join(d, "done")):
            status[c.name] = "done (skipped)"
            pr.done += 1
            pr.show(c.name, note="done")
            continue
        pr.show(c.name, note="building")
        prepare_case(c, out, fluid_density=fluid_density, deck_opts=deck_opts, build_opts=build_opts,
                     protocol=protocol, from_gel=from_gel)
        if dry_run:
            status[c.name] = "built"
            pr.done += 1
            continue
        ok = run_case(d, lmp, np_, mpirun, progress=pr, name=c.name)
        status[c.name] = "ran" if ok else "FAILED"
        pr.done += 1
        pr.show(c.name, note="ok" if ok else "FAILED")
        if not ok and not keep_going:
            break
    pr.finish()
    result = {"status": status}
    if analyse and not dry_run:
        from .gel.analyse import sweep_report
        try:
            rep = sweep_report(out, progress=stream)
            result["report"] = {"rows": len(rep["rows"]), "figures": rep["figures"]}
        except FileNotFoundError as e:
            result["report_error"] = str(e)
    return result


# ----------------------------------------------------------------------------------------------------------------
# command line
# ----------------------------------------------------------------------------------------------------------------
def _var_item(text):
    """argparse type of --var: NAME=VALUE, NAME a LAMMPS variable name, VALUE one word."""
    name, sep, value = text.partition("=")
    if not sep or not re.fullmatch(r"[A-Za-z_]\w*", name) or not value or any(c.isspace() for c in value):
        raise argparse.ArgumentTypeError(f"'{text}': expected NAME=VALUE (a deck variable and one value)")
    return name, value


def _floats(item):
    """argparse type: a non-empty comma-separated tuple of numbers, each checked by ``item``."""
    conv = float_list(item)
    return lambda text: tuple(conv(text))


_EXTRAS = ("rigid", "sphere", "static")


def _extras(text):
    """argparse type: comma-separated extra sets (rigid, sphere, static) or 'none'."""
    parts = [x.strip() for x in (text or "").split(",")]
    bad = [x for x in parts if x not in _EXTRAS + ("none",)]
    if not text or bad:
        raise argparse.ArgumentTypeError(f"must be a comma-separated list of {', '.join(_EXTRAS)} (or none), "
                                         f"got {text!r}")
    return text


def _failure_tail(case_dir, n=8):
    """The last ``n`` lines of the newest LAMMPS log (or screen output) of a failed case, as one indented block."""
    for pattern in ("log.lammps.*", "screen.*.txt"):
        logs = sorted(glob.glob(os.path.join(case_dir, pattern)), key=os.path.getmtime)
        for path in reversed(logs):
            try:
                with open(path, errors="replace") as fh:
                    lines = [ln.rstrip() for ln in fh if ln.strip()]
            except OSError:
                continue
            if lines:
                return f"  last lines of {path}:\n" + "\n".join("    " + ln for ln in lines[-n:])
    return f"  no LAMMPS log or screen output in {case_dir}: is --lmp a LAMMPS executable with USER-RBC?"


def register_cli(subparsers) -> None:
    p = subparsers.add_parser("sweep", help="build, run and analyse the paper's phi x eps sweep",
                              description="Sweep over hematocrit and aggregation strength (doc/suspension.md).")
    from .cli import OneLineParser
    sub = p.add_subparsers(dest="sweep_command", metavar="<action>", parser_class=OneLineParser)

    def common(q):
        q.add_argument("--out", type=nonempty_str, default="runs/sweep", help="sweep directory (default runs/sweep)")
        q.add_argument("--reduced", action="store_true",
                       help="the quick sweep: rbc, phi 0.25, eps 0, 2.5, 4.4, 16-um box, short runs")
        q.add_argument("--phi", type=_floats(open_fraction), default=None, help="comma-separated hematocrits")
        q.add_argument("--eps", type=_floats(nonneg_float), default=None, help="comma-separated eps (kBT)")
        q.add_argument("--extras", type=_extras, default=None,
                       help="comma-separated extra sets: rigid,sphere,static (or none)")
        q.add_argument("--box", type=positive_float, default=None, help="box edge in um (paper: 50)")
        q.add_argument("--fluid-density", type=positive_float, default=3.0)
        q.add_argument("--nsteps", type=positive_int, default=None)
        q.add_argument("--nrelax", type=nonneg_int, default=None)
        q.add_argument("--dt", type=positive_float, default=None)
        q.add_argument("--fsed", type=nonneg_float, default=None,
                       help="sedimentation force per vertex in kBT/um (default: sed_scale x the real buoyant weight)")
        q.add_argument("--sed-scale", type=nonneg_float, default=None, dest="sed_scale",
                       help="multiple of the real buoyant weight drho g V0 of a cell (deck default 1)")
        q.add_argument("--ndump", type=positive_int, default=None)
        q.add_argument("--nimage", type=nonneg_int, default=None, help="dump image interval (movie frames; 0 = none)")
        q.add_argument("--only", type=nonempty_str, default=None, help="comma-separated case names to run")
        q.add_argument("--protocol", choices=sorted(DECKS), default="full",
                       help="full: cells in SDPD fluid under the sedimentation counter-force (in.suspension, "
                            "default); implicit: the cells alone under Stokes-matched Langevin friction "
                            "(examples/trends/in.gel; no fluid, no flow, no k)")
        q.add_argument("--from-gel", default=None, metavar="DIR", dest="from_gel",
                       help="stage 2 of the two-stage protocol: take every case's cells from the last frame of "
                            "DIR/<case>/dump.cells.0 (a finished --protocol implicit sweep) and insert fresh fluid")
        q.add_argument("--var", action="append", default=[], type=_var_item, metavar="NAME=VALUE",
                       help="set any variable of the protocol's deck (repeatable), e.g. --var fscale=3")
        q.add_argument("--replicas", type=positive_int, default=1,
                       help="independent replicas per case (own packing and noise seed; the table gives mean "
                            "and 95%% interval over them; default 1)")

    q = sub.add_parser("run", help="build and run every case (skips finished ones, resumes), then analyse")
    common(q)
    q.add_argument("--lmp", type=nonempty_str, default=default_lmp(ROOT),
                   help="LAMMPS executable with USER-RBC")
    q.add_argument("--np", type=nonneg_int, default=2, help="MPI ranks (default 2; 0 = no mpirun)")
    q.add_argument("--mpirun", type=nonempty_str, default="mpirun")
    q.add_argument("--no-analysis", action="store_true")
    q.add_argument("--dry-run", action="store_true", help="only build the cases")
    q.set_defaults(func=_cli_run)

    q = sub.add_parser("list", help="list the cases and their state")
    common(q)
    q.set_defaults(func=_cli_list)

    q = sub.add_parser("report", help="analyse finished cases and write report/ (tables, figures)")
    q.add_argument("--out", type=nonempty_str, default="runs/sweep")
    q.add_argument("--reanalyse", action="store_true")
    q.add_argument("--jobs", type=positive_int, default=None, help="analyses at a time (default: one per core)")
    q.set_defaults(func=_cli_report)

    q = sub.add_parser("styles", help="which USER-RBC styles the deck needs and which exist")
    q.set_defaults(func=_cli_styles)
    p.set_defaults(func=lambda a: (p.print_help(sys.stderr), 2)[1])


def _cases_from_args(a):
    if a.reduced:
        cases = reduced_cases(phi=(a.phi or (0.25,))[0], epss=a.eps or (0.0, 2.5, 4.4), box=a.box or 16.0)
    else:
        extras = ("rigid", "sphere", "static") if a.extras is None else \
            tuple(x for x in a.extras.split(",") if x and x != "none")
        cases = paper_cases(phis=a.phi or (0.2, 0.25, 0.35), epss=a.eps or (0.0, 1.25, 2.5, 3.5, 4.4),
                            box=a.box or 25.0, extras=extras)
    cases = replicate(cases, a.replicas)
    if a.only:
        want = set(a.only.split(","))
        unknown = want - {c.name for c in cases}
        if unknown:
            raise ValueError(f"unknown case(s): {', '.join(sorted(unknown))}")
        cases = [c for c in cases if c.name in want]
    implicit = getattr(a, "protocol", "full") == "implicit"
    deck = (dict(REDUCED_IMPLICIT_DECK) if implicit else dict(REDUCED_DECK)) if a.reduced else {}
    for k in ("nsteps", "nrelax", "dt", "fsed", "sed_scale", "ndump", "nimage"):
        v = getattr(a, k)
        if v is not None:
            if implicit and k in ("nrelax", "fsed", "sed_scale", "nimage"):
                raise ValueError(f"--{k.replace('_', '-')} has no meaning in the implicit protocol "
                                 "(no fluid, no sedimentation force: examples/trends/in.gel)")
            deck[k] = v
    known = deck_defaults(DECKS[getattr(a, "protocol", "full")])
    for k, v in getattr(a, "var", []):
        if k not in known and not k.startswith("rbc_"):
            raise ValueError(f"--var {k}: not a variable of {os.path.relpath(DECKS[a.protocol], ROOT)} "
                             f"(its variables: {', '.join(sorted(known))})")
        deck[k] = v
    return cases, deck


def _cli_run(a):
    miss = missing_styles()
    if miss and not a.dry_run:
        raise ValueError("USER-RBC styles missing from src/USER-RBC: " + ", ".join(f"{k} {n}" for k, n in miss))
    if not a.dry_run and not os.path.exists(a.lmp):
        raise ValueError(f"LAMMPS executable {a.lmp} not found (build it: scripts/build.sh, or give --lmp)")
    if not a.dry_run and not (os.path.isfile(a.lmp) and os.access(a.lmp, os.X_OK)):
        raise ValueError(f"--lmp {a.lmp} is not an executable file")
    cases, deck = _cases_from_args(a)
    if a.from_gel and a.protocol != "full":
        raise ValueError("--from-gel inserts the fluid into a formed gel: it needs --protocol full")
    if a.from_gel and not os.path.isdir(a.from_gel):
        raise ValueError(f"--from-gel {a.from_gel}: no such sweep directory")
    r = run_sweep(cases, a.out, a.lmp, a.np, a.mpirun, a.fluid_density, deck_opts=deck,
                  analyse=not a.no_analysis, dry_run=a.dry_run, protocol=a.protocol, from_gel=a.from_gel)
    for k, v in r["status"].items():
        sys.stdout.write(f"{k}: {v}\n")
        if v == "FAILED":
            sys.stdout.write(_failure_tail(os.path.join(a.out, k)) + "\n")
    if "report" in r:
        sys.stdout.write(f"report: {os.path.join(a.out, 'report')} ({r['report']['rows']} cases)\n")
    return 0 if all(v != "FAILED" for v in r["status"].values()) else 1


def _cli_list(a):
    cases, deck = _cases_from_args(a)
    for c in cases:
        d = os.path.join(a.out, c.name)
        st = "done" if os.path.exists(os.path.join(d, "done")) else \
            ("started" if glob.glob(os.path.join(d, "log.lammps.*")) else
             ("built" if os.path.exists(os.path.join(d, "data.suspension")) else "-"))
        sys.stdout.write(f"{c.name:32s} {c.kind:7s} phi={c.phi:<5g} eps={c.eps:<5g} "
                         f"{'static ' if c.static else ''}box={c.box:g}  {st}\n")
    return 0


def _cli_report(a):
    from .gel.analyse import sweep_report
    r = sweep_report(a.out, reanalyse=a.reanalyse, jobs=a.jobs)
    sys.stdout.write(f"{len(r['rows'])} cases; wrote {os.path.join(a.out, 'report')}\n")
    return 0


def _cli_styles(a):
    av = available_styles()
    for k, n in REQUIRED_STYLES:
        ok = n in av.get(k, {})
        sys.stdout.write(f"{k:9s} {n:16s} {'present (' + av[k][n] + ')' if ok else 'MISSING'}\n")
    sf = sedimentation_fix()
    note = "present: " + sf if sf else "none (the deck uses two fix addforce)"
    sys.stdout.write(f"fix       sedimentation    {note}\n")
    return 0
