"""The paper's claims about the gel structure (seed §IV.B, Figs. 4–6), tested one by one on a sweep's replica
table (report/replicas.csv of ``python -m userrbc sweep report``).

``python -m userrbc gel claims REPORT_DIR [--static STATIC_REPORT_DIR] [-o OUT]`` writes claims.csv and
claims.md: one row per claim with the numbers it rests on and a verdict:

* ``yes`` — measured, and the 95 % interval supports the claim;
* ``no`` — measured, and the 95 % interval contradicts it;
* ``not resolved`` — measured, but the interval does not decide (e.g. a rise whose interval contains 0);
* ``not measured`` — the sweep lacks the cases (the verdict names what is missing).

Rises with ε are judged by the change from the smallest to the largest ε *paired by replica*
(:func:`userrbc.gel.analyse.paired_trends`: replica r of every ε starts from the same packing); levels by the
mean and 95 % Student-t interval over the replicas.  A claim that does not reproduce is reported with its
numbers, not tuned into place.  Groups are those of the sweep (``rbc phi=0.25``, ``rbc phi=0.25 static``,
``rigid phi=0.25``, ``sphere phi=0.25``, ...); ``static_rows`` (e.g. the gel stage of the two-stage protocol,
which is static) are relabelled ``<group> static``.
"""

from __future__ import annotations

import csv
import math
import os

import numpy as np

from .stats import t_interval

__all__ = ["CLAIMS", "evaluate_claims", "write_claims", "read_replicas"]

#: (id, the paper's claim) in the order of issue 18
CLAIMS = [
    ("k_rises_0.25", "k rises with ε at φ = 0.25"),
    ("k_rises_0.35", "k rises with ε at φ = 0.35"),
    ("l_rises_0.25", "⟨l⟩ rises with ε at φ = 0.25"),
    ("l_rises_0.35", "⟨l⟩ rises with ε at φ = 0.35"),
    ("carman_kozeny", "k ∝ ⟨l⟩² roughly: k = A + B⟨l⟩² with B > 0"),
    ("no_aggregation_no_percolation", "without aggregation (ε = 0) nothing percolates"),
    ("pphi_0.35_from_1.25", "p_φ(φ = 0.35) = 1 from ε = 1.25 kBT"),
    ("pphi_0.2_gradual", "p_φ(φ = 0.2) rises gradually with ε"),
    ("static_vs_flowing", "static ≈ flowing at small ε, the largest difference at the largest ε"),
    ("rigid_flattens", "rigid cells' ⟨l⟩(ε) flattens for ε ≳ 1 kBT"),
    ("spheres_above_then_saturate", "spheres start above RBCs at small ε and saturate"),
    ("rouleaux_at_4.4", "rouleaux form at ε = 4.4 kBT (φ = 0.25 and 0.35)"),
]


def read_replicas(report_dir) -> list:
    p = os.path.join(report_dir, "replicas.csv")
    if not os.path.exists(p):
        raise FileNotFoundError(f"{p} not found (run 'python -m userrbc sweep report --out <sweep>' first)")
    with open(p) as fh:
        return list(csv.DictReader(fh))


def _f(x):
    try:
        v = float(x)
    except (TypeError, ValueError):
        return float("nan")
    return v


def _group(rows, phi, kind="rbc", static=False):
    want = f"{kind} phi={phi:.2f}" + (" static" if static else "")
    return [r for r in rows if r["group"] == want], want


def _epss(rows):
    return sorted({_f(r["eps"]) for r in rows})


def _at(rows, eps, q):
    return {int(r["replica"]): _f(r.get(q)) for r in rows
            if abs(_f(r["eps"]) - eps) < 1e-9 and math.isfinite(_f(r.get(q)))}


def _level(rows, eps, q):
    return t_interval(list(_at(rows, eps, q).values()))


def _paired(rows, e0, e1, q):
    a, b = _at(rows, e0, q), _at(rows, e1, q)
    common = sorted(set(a) & set(b))
    return t_interval([b[k] - a[k] for k in common])


def _fmt(ti, unit=""):
    if ti["n"] == 0:
        return "—"
    h = ti["half_width"]
    return f"{ti['mean']:.3g}{'' if not math.isfinite(h) else f' ± {h:.2g}'}{unit} (n = {ti['n']})"


def _sign(ti):
    """'+', '-', '0' (interval contains 0) or '' (no interval)."""
    h = ti["half_width"]
    if ti["n"] < 2 or not math.isfinite(h):
        return ""
    if abs(ti["mean"]) <= h:
        return "0"
    return "+" if ti["mean"] > 0 else "-"


def _rise(rows, group, q, unit):
    ee = _epss(rows)
    if len(ee) < 2:
        return "not measured", f"group '{group}': fewer than 2 ε values", ""
    d = _paired(rows, ee[0], ee[-1], q)
    if d["n"] == 0:
        return "not measured", f"group '{group}': no finite {q} at ε = {ee[0]:g} and {ee[-1]:g} in one replica", group
    s = _sign(d)
    verdict = {"+": "yes", "-": "no", "0": "not resolved", "": "not resolved"}[s]
    return verdict, f"{q}({ee[-1]:g}) − {q}({ee[0]:g}) paired = {_fmt(d, unit)}", group


def evaluate_claims(rows, static_rows=None, extra_rows=None) -> list:
    """The claims of :data:`CLAIMS` on the replica rows of a sweep (and optionally the rows of a static sweep,
    relabelled ``<group> static``, and ``extra_rows``, whose groups are used where ``rows`` has none of that
    name: e.g. the rigid cells and spheres of the two-stage protocol's gel stage).  Returns one dict per claim:
    id, claim, verdict, evidence, groups."""
    rows = [dict(r) for r in rows]
    have = {r["group"] for r in rows}
    rows += [dict(r) for r in extra_rows or [] if r["group"] not in have]
    for r in static_rows or []:
        r = dict(r)
        if not r["group"].endswith(" static"):
            r["group"] = r["group"] + " static"
        rows.append(r)
    out = {}
    for phi in (0.25, 0.35):
        g, name = _group(rows, phi)
        for q, cid, unit in (("k", f"k_rises_{phi:g}", " µm²"), ("mean_l", f"l_rises_{phi:g}", " µm")):
            out[cid] = _rise(g, name, q, unit) if g else ("not measured", f"no cases of '{name}'", "")
        # beside the paper's ⟨l⟩, the same change on the oblique lines that the box does not cut (evidence only;
        # the verdict is the paper's quantity)
        ee = _epss(g) if g else []
        d = _paired(g, ee[0], ee[-1], "mean_l_oblique") if len(ee) >= 2 else {"n": 0}
        if d["n"]:
            v, ev, gr = out[f"l_rises_{phi:g}"]
            out[f"l_rises_{phi:g}"] = (v, ev + f"; on oblique lines (gel.pores): mean_l_oblique({ee[-1]:g}) − "
                                       f"mean_l_oblique({ee[0]:g}) paired = {_fmt(d, ' µm')}", gr)
    # Carman-Kozeny: k = A + B<l>^2 on the case means of every flowing RBC group
    from .stats import FitRefused, fit_k_l2
    ev, verdicts, used = [], [], []
    for phi in (0.25, 0.35):
        g, name = _group(rows, phi)
        if not g:
            continue
        # the case means over the replicas, k weighted by the error of its replica mean
        ls, ks, kes = [], [], []
        for e in _epss(g):
            tl, tk = _level(g, e, "mean_l"), _level(g, e, "k")
            if tl["n"] and tk["n"]:
                ls.append(tl["mean"])
                ks.append(tk["mean"])
                kes.append(tk["sd"] / math.sqrt(tk["n"]) if tk["n"] >= 2 and tk["sd"] > 0 else float("nan"))
        used.append(name)
        try:
            fit = fit_k_l2(ls, ks, kes if all(math.isfinite(x) for x in kes) else None)
        except FitRefused as e:
            fit = {"refused": str(e)}
        if "refused" in fit:
            ev.append(f"{name}: fit refused ({fit['refused']})")
            verdicts.append("no" if "B = " in fit["refused"] and "< 0" in fit["refused"] else "not measured")
        else:
            B, dB = fit["B"], fit["B_err"]
            ev.append(f"{name}: B = {B:.3g} ± {1.96 * dB:.2g} (95 %), A = {fit['A']:.3g}, {fit['n']} points")
            verdicts.append("yes" if B - 1.96 * dB > 0 else "not resolved")
    out["carman_kozeny"] = (_combine(verdicts) if verdicts else "not measured",
                            "; ".join(ev) or "no flowing RBC group", ", ".join(used))
    # no percolation without aggregation: every group's eps = 0 replicas
    ev, verdicts, used = [], [], []
    for name in sorted({r["group"] for r in rows}):
        g = [r for r in rows if r["group"] == name]
        if 0.0 not in _epss(g):
            continue
        ti = _level(g, 0.0, "p_phi")
        used.append(name)
        ev.append(f"{name}: p_φ(0) = {_fmt(ti)}")
        # no replica percolates: yes; one percolates in most of its frames: a counterexample, no
        top = max(_at(g, 0.0, "p_phi").values(), default=float("nan"))
        verdicts.append("not measured" if not ti["n"] else
                        ("yes" if top == 0 else ("no" if top > 0.5 else "not resolved")))
    out["no_aggregation_no_percolation"] = (_combine(verdicts) if verdicts else "not measured",
                                            "; ".join(ev) or "no ε = 0 case", ", ".join(used))
    g, name = _group(rows, 0.35)
    ee = [e for e in _epss(g) if e >= 1.25 - 1e-9]
    if ee:
        vals = {e: _at(g, e, "p_phi") for e in ee}
        ok = all(v and min(v.values()) == 1.0 for v in vals.values())
        ev = "; ".join(f"p_φ({e:g}) = {_fmt(t_interval(list(v.values())))}" for e, v in vals.items())
        out["pphi_0.35_from_1.25"] = ("yes" if ok else "no", ev, name)
    else:
        out["pphi_0.35_from_1.25"] = ("not measured", f"no ε ≥ 1.25 cases of '{name}'", "")
    g, name = _group(rows, 0.2)
    ee = _epss(g)
    if len(ee) >= 3:
        means = [_level(g, e, "p_phi")["mean"] for e in ee]
        rises = _sign(_paired(g, ee[0], ee[-1], "p_phi")) == "+"
        monotone = all(b >= a - 1e-12 for a, b in zip(means, means[1:]))
        between = any(0 < m < 1 for m in means)
        ev = ", ".join(f"p_φ({e:g}) = {m:.2f}" for e, m in zip(ee, means))
        verdict = "yes" if rises and monotone and between else ("not resolved" if rises or monotone else "no")
        out["pphi_0.2_gradual"] = (verdict, ev + ("" if between else " (no value between 0 and 1: a step, not "
                                                                    "gradual)"), name)
    else:
        out["pphi_0.2_gradual"] = ("not measured", f"fewer than 3 ε of '{name}'", "")
    gf, nf = _group(rows, 0.25)
    gs, ns = _group(rows, 0.25, static=True)
    common = sorted(set(_epss(gf)) & set(_epss(gs)))
    if len(common) >= 2:
        d = {}
        for e in common:
            a, b = _at(gf, e, "mean_l"), _at(gs, e, "mean_l")
            d[e] = t_interval([b[k] - a[k] for k in sorted(set(a) & set(b))])
        small_ok = _sign(d[common[0]]) in ("0", "")
        largest = max(common, key=lambda e: abs(d[e]["mean"]) if d[e]["n"] else -1)
        verdict = "yes" if small_ok and largest == common[-1] and _sign(d[common[-1]]) in ("+", "-") else \
            ("no" if not small_ok else "not resolved")
        ev = "; ".join(f"static − flowing ⟨l⟩ at ε = {e:g}: {_fmt(d[e], ' µm')}" for e in common)
        out["static_vs_flowing"] = (verdict, ev, f"{nf}, {ns}")
    else:
        out["static_vs_flowing"] = ("not measured", f"needs ≥ 2 common ε of '{nf}' and '{ns}'", "")
    g, name = _group(rows, 0.25, kind="rigid")
    ee = [e for e in _epss(g) if e >= 1.0]
    if len(ee) >= 2:
        d = _paired(g, ee[0], ee[-1], "mean_l")
        s = _sign(d)
        out["rigid_flattens"] = ({"0": "yes", "+": "no", "-": "no", "": "not resolved"}[s],
                                 f"rigid ⟨l⟩({ee[-1]:g}) − ⟨l⟩({ee[0]:g}) paired = {_fmt(d, ' µm')}", name)
    else:
        out["rigid_flattens"] = ("not measured", f"fewer than 2 ε ≥ 1 of '{name}'", "")
    gs, ns = _group(rows, 0.25, kind="sphere")
    gr, nr = _group(rows, 0.25)
    ee = sorted(set(_epss(gs)) & set(_epss(gr)))
    if len(ee) >= 3:
        a, b = _at(gr, ee[0], "mean_l"), _at(gs, ee[0], "mean_l")
        above = t_interval([b[k] - a[k] for k in sorted(set(a) & set(b))])
        sat = _paired(gs, ee[-2], ee[-1], "mean_l")
        verdict = "yes" if _sign(above) == "+" and _sign(sat) in ("0",) else \
            ("no" if _sign(above) == "-" or _sign(sat) in ("+", "-") else "not resolved")
        out["spheres_above_then_saturate"] = (
            verdict, f"sphere − RBC ⟨l⟩ at ε = {ee[0]:g}: {_fmt(above, ' µm')}; sphere ⟨l⟩({ee[-1]:g}) − "
                     f"⟨l⟩({ee[-2]:g}) paired: {_fmt(sat, ' µm')}", f"{ns}, {nr}")
    else:
        out["spheres_above_then_saturate"] = ("not measured", f"needs ≥ 3 common ε of '{ns}' and '{nr}'", "")
    ev, verdicts, used = [], [], []
    for name in ("rbc phi=0.25", "rbc phi=0.35"):             # the paper's snapshots (Figs. 4a-c, 5)
        g = [r for r in rows if r["group"] == name]
        if not any(abs(e - 4.4) < 1e-9 for e in _epss(g)):
            continue
        fr = _level(g, 4.4, "fraction_in_rouleaux")
        sz = _level(g, 4.4, "mean_rouleau_size")
        used.append(name)
        ev.append(f"{name}: fraction of cells in rouleaux {_fmt(fr)}, mean rouleau size {_fmt(sz)}")
        verdicts.append("yes" if fr["n"] and fr["mean"] > 0 and (not math.isfinite(fr["half_width"]) or
                                                                 fr["mean"] > fr["half_width"]) else
                        ("no" if fr["n"] and max(_at(g, 4.4, "fraction_in_rouleaux").values()) == 0 else
                         "not resolved"))
    out["rouleaux_at_4.4"] = (_combine(verdicts) if verdicts else "not measured",
                              "; ".join(ev) or "no RBC case at ε = 4.4", ", ".join(used))
    return [{"id": cid, "claim": text, "verdict": out[cid][0], "evidence": out[cid][1], "groups": out[cid][2]}
            for cid, text in CLAIMS]


def _combine(verdicts):
    """One verdict from several groups: all yes -> yes; any no -> no; else not resolved."""
    if all(v == "yes" for v in verdicts):
        return "yes"
    if any(v == "no" for v in verdicts):
        return "no"
    if all(v == "not measured" for v in verdicts):
        return "not measured"
    return "not resolved"


def write_claims(claims, out_dir, title="The paper's claims") -> dict:
    os.makedirs(out_dir, exist_ok=True)
    pc = os.path.join(out_dir, "claims.csv")
    with open(pc, "w", newline="") as fh:
        w = csv.DictWriter(fh, ["id", "claim", "verdict", "evidence", "groups"])
        w.writeheader()
        w.writerows(claims)
    pm = os.path.join(out_dir, "claims.md")
    lines = [f"# {title}", "", "| claim | reproduced? | evidence (mean ± 95 % interval over replicas) |",
             "|---|---|---|"]
    lines += [f"| {c['claim']} | {c['verdict']} | {c['evidence']} |" for c in claims]
    with open(pm, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return {"csv": pc, "md": pm}
