#!/usr/bin/python3
"""Compare protocols on the same cases: the replica tables of several sweep directories (report/replicas.csv,
written by ``python -m userrbc sweep run`` or ``sweep report``), point by point.

    /usr/bin/python3 examples/trends/compare.py --out runs/trends/validation \\
        full=runs/sweep-r3 full-static=runs/full-static-r3 implicit=runs/implicit-r3 two-stage=runs/two-stage-r3/flow

For every ε and quantity (⟨l⟩, p_φ, k): each protocol's replica mean and 95 % Student-t interval, and for
every protocol against the first one the difference with its 95 % Welch interval and whether it contains 0
("agree"), and the paired difference over the replicas both have (replica r of every protocol starts from the
same packing: the packing's scatter cancels) with its 95 % Student-t interval ("paired_agree").  Writes compare.csv and compare.png (one panel per quantity) into --out and prints the table.
"""

import argparse
import csv
import math
import os
import sys

import numpy as np
from scipy import stats

QUANTITIES = (("mean_l", "⟨l⟩ (µm)"), ("mean_l_oblique", "⟨l⟩ oblique lines (µm)"), ("p_phi", "p_φ"),
              ("k", "k (µm²)"))
#: each quantity's within-run standard error in replicas.csv (the only error a single replica has)
RUN_ERRORS = {"mean_l": "sem_l", "mean_l_oblique": "sem_l_oblique", "p_phi": "p_phi_sem", "k": "k_err"}


def read(d):
    p = os.path.join(d, "report", "replicas.csv")
    if not os.path.exists(p):
        raise SystemExit(f"compare.py: {p} not found (run 'python -m userrbc sweep report --out {d}')")
    with open(p) as fh:
        return list(csv.DictReader(fh))


def by_replica(rows, eps, q):
    """{replica: value} of one ε (finite values only)."""
    out = {}
    for r in rows:
        if abs(float(r["eps"]) - eps) < 1e-9:
            try:
                v = float(r.get(q))
            except (TypeError, ValueError):
                continue
            if math.isfinite(v):
                out[int(r["replica"])] = v
    return out


def values(rows, eps, q):
    return np.array(list(by_replica(rows, eps, q).values()))


def paired(a, b):
    """Mean and 95 % half-width of b - a over the replicas both have (same packing and noise seed)."""
    common = sorted(set(a) & set(b))
    d = np.array([b[r] - a[r] for r in common])
    return interval(d) + (len(d),)


def interval(v):
    if len(v) < 2:
        return (float(v.mean()) if len(v) else float("nan")), float("nan")
    return float(v.mean()), float(stats.t.ppf(0.975, len(v) - 1) * v.std(ddof=1) / math.sqrt(len(v)))


def welch(a, b):
    """Difference of means b - a and the half-width of its 95 % Welch interval."""
    if len(a) < 2 or len(b) < 2:
        return float("nan"), float("nan")
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    se = math.sqrt(va + vb)
    if se == 0:
        return float(b.mean() - a.mean()), 0.0
    dof = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    return float(b.mean() - a.mean()), float(stats.t.ppf(0.975, dof) * se)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True)
    p.add_argument("--group", help="the report group to compare (e.g. 'rbc phi=0.25'); needed when a sweep "
                                   "holds several")
    p.add_argument("sweeps", nargs="+", metavar="LABEL=DIR")
    a = p.parse_args(argv)
    sw = []
    for item in a.sweeps:
        label, sep, d = item.partition("=")
        if not sep or not label or not d:
            raise SystemExit(f"compare.py: expected LABEL=DIR, got {item!r}")
        rows = read(d)
        groups = sorted({r.get("group", "") for r in rows})
        if a.group is not None:
            rows = [r for r in rows if r.get("group") == a.group]
            if not rows:
                raise SystemExit(f"compare.py: {d} has no group {a.group!r} (has {', '.join(groups)})")
        elif len(groups) > 1:
            raise SystemExit(f"compare.py: {d} holds groups {', '.join(groups)}: choose one with --group")
        sw.append((label, rows))
    epss = sorted({float(r["eps"]) for _, rows in sw for r in rows})
    table = []
    ref_label, ref_rows = sw[0]
    for q, _ in QUANTITIES:
        for e in epss:
            ref = values(ref_rows, e, q)
            for label, rows in sw:
                v = values(rows, e, q)
                if not len(v):
                    continue
                m, h = interval(v)
                re_ = values(rows, e, RUN_ERRORS[q]) if len(v) == 1 else np.array([])
                run_err = float(re_[0]) if len(re_) == 1 else float("nan")
                d, dh = welch(ref, v) if label != ref_label else (0.0, 0.0)
                pd, ph, pn = paired(by_replica(ref_rows, e, q), by_replica(rows, e, q)) \
                    if label != ref_label else (0.0, 0.0, len(v))
                table.append({"quantity": q, "eps": e, "protocol": label, "n": len(v), "mean": m, "ci95": h,
                              "diff_vs_" + ref_label: d, "diff_ci95": dh,
                              "agree": "" if label == ref_label or not math.isfinite(dh) else
                              ("yes" if abs(d) <= dh else "no"),
                              "paired_diff": pd, "paired_ci95": ph, "paired_n": pn,
                              "paired_agree": "" if label == ref_label or not math.isfinite(ph) else
                              ("yes" if abs(pd) <= ph else "no"), "run_err": run_err})
    os.makedirs(a.out, exist_ok=True)
    cols = list(table[0].keys())
    with open(os.path.join(a.out, "compare.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, cols)
        w.writeheader()
        w.writerows(table)
    plot(table, sw, epss, os.path.join(a.out, "compare.png"))
    for r in table:
        sys.stdout.write(f"{r['quantity']:7s} eps={r['eps']:<4g} {r['protocol']:12s} n={r['n']} "
                         f"{r['mean']:.3f} ± {r['ci95']:.3f}   diff {r['diff_vs_' + ref_label]:+.3f} ± "
                         f"{r['diff_ci95']:.3f} {r['agree']:3s}  paired {r['paired_diff']:+.3f} ± "
                         f"{r['paired_ci95']:.3f} {r['paired_agree']}"
                         + (f"   (run's own SE {r['run_err']:.3f})" if math.isfinite(r["run_err"]) else "") + "\n")
    sys.stdout.write(f"wrote {a.out}/compare.csv, compare.png\n")
    return 0


def plot(table, sw, epss, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(1, len(QUANTITIES), figsize=(4.2 * len(QUANTITIES), 3.8))
    for ax, (q, lab) in zip(axs, QUANTITIES):
        for j, (label, _) in enumerate(sw):
            rr = [r for r in table if r["quantity"] == q and r["protocol"] == label]
            if not rr:
                continue
            x = np.array([r["eps"] for r in rr]) + 0.08 * (j - (len(sw) - 1) / 2)
            # one replica has no interval over replicas: its bar is 1.96x the run's own standard error (none if
            # the run has none)
            err = [r["ci95"] if math.isfinite(r["ci95"]) else
                   (1.96 * r["run_err"] if math.isfinite(r["run_err"]) else 0.0) for r in rr]
            ax.errorbar(x, [r["mean"] for r in rr], yerr=err, marker="o", capsize=3, label=label)
        ax.set(xlabel="ε (kBT)", ylabel=lab)
        if ax.has_data():
            ax.legend(fontsize=7)
        else:                                   # e.g. k of stage-1 gels, which have no flow
            ax.text(0.5, 0.5, f"no {lab.split(' (')[0]} in these runs", ha="center", va="center",
                    transform=ax.transAxes, fontsize=9, color="0.4")
    fig.suptitle("protocols compared (mean ± 95 % interval over replicas; one replica: ± 1.96 × the run's "
                 "standard error)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
