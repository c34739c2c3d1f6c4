"""Permeability of the gel from the sedimentation runs (seed §III.B.2, SPEC §5).

Forcing: a force F_RBC along −z on every membrane vertex and F_fl along +z on every fluid particle, with zero
total force, N_v·F_RBC = N_f·F_fl.  The seed's pressure gradient is ΔP/z = ρ_RBC·F_RBC − ρ_fl·F_fl with number
densities ρ = N/V_box and signed z-forces (F_RBC < 0, F_fl > 0), i.e. |∂P/∂z| = ρ_RBC|F_RBC| + ρ_fl|F_fl|
(= 2·N_v|F_RBC|/V_box for a force-free system; the seed's Fig. 4d quantity, output 6 of fix rbc/sediment).
``gradient="drag"`` uses the Darcy drag per volume N_v|F_RBC|/V_box instead (half of it).  ``k_darcy`` =
2(1 − φ)·k is the Darcy permeability (pressure gradient = body force per fluid volume, output 8 of the fix).  The net velocity is v = v_RBC − v_fl (z components, mean over the
membrane vertices and over the fluid particles), and

    k = (1 − φ)·|v|·η / |∂P/∂z|      (µm² in the simulation's length unit squared).

Time series come from a ``fix ave/time`` file (scalar mode: a ``# TimeStep name ...`` header line and one row
per output step).  The mean is taken over the stationary part (:func:`userrbc.gel.stats.series_error`: the
transient found by MSER, at least the first ``discard`` fraction), with the error of a correlated series
(blocking and the integrated autocorrelation time) and a drift test of what is kept; all of it is reported
(``k_stats``).  :func:`fit_k_l2` is :func:`userrbc.gel.stats.fit_k_l2` (k = A + B·⟨l⟩², with errors; refused for
fewer than 4 points or B < 0).
"""

from __future__ import annotations

import numpy as np

__all__ = ["read_ave_time", "read_ave_time_vectors", "block_average", "pressure_gradient", "permeability", "permeability_from_file",
           "fit_k_l2"]


def read_ave_time(path) -> dict:
    """Columns of a scalar-mode ``fix ave/time`` output file: {name: array}, names from the last '#' line."""
    names = None
    rows = []
    with open(path) as fh:
        for line in fh:
            s = line.strip()
            if not s:
                continue
            if s.startswith("#"):
                w = s[1:].split()
                if w and w[0] in ("TimeStep", "Step", "step", "Time"):
                    names = w
                continue
            rows.append([float(v) for v in s.split()])
    if names is None:
        raise ValueError(f"{path}: no '# TimeStep ...' header line (is it a fix ave/time file in scalar mode?)")
    if not rows:
        raise ValueError(f"{path}: no data rows")
    A = np.array(rows)
    if A.shape[1] != len(names):
        raise ValueError(f"{path}: {A.shape[1]} values per row for {len(names)} header names (vector mode?)")
    return {n: A[:, k] for k, n in enumerate(names)}


def read_ave_time_vectors(path) -> tuple:
    """A vector-mode ``fix ave/time`` output file (``# TimeStep Number-of-rows``, then per output a ``step nrows``
    line and ``nrows`` lines ``index value [value ...]``): (steps, values), values of shape (n_outputs, nrows) for
    one value per row, else (n_outputs, nrows, n_values)."""
    steps, blocks = [], []
    with open(path) as fh:
        lines = [s.split() for s in (ln.strip() for ln in fh) if s and not s.startswith("#")]
    i = 0
    while i < len(lines):
        w = lines[i]
        if len(w) != 2:
            raise ValueError(f"{path}: expected 'step nrows' at data line {i + 1}, got {' '.join(w)!r} "
                             "(is it a fix ave/time file in vector mode?)")
        step, n = int(float(w[0])), int(w[1])
        rows = lines[i + 1:i + 1 + n]
        if len(rows) < n:
            break                                 # a file cut off by an interrupted run: keep the whole outputs
        steps.append(step)
        blocks.append([[float(v) for v in r[1:]] for r in rows])
        i += 1 + n
    if not steps:
        raise ValueError(f"{path}: no complete output")
    A = np.array(blocks)
    return np.array(steps), (A[:, :, 0] if A.shape[2] == 1 else A)


def block_average(x, n_blocks: int = 10, discard: float = 0.2) -> tuple:
    """(mean, error) of a time series over its stationary part (:func:`userrbc.gel.stats.series_error`; the
    transient is at least the first ``discard`` fraction).  ``n_blocks`` is ignored (kept for callers)."""
    from .stats import series_error

    r = series_error(x, detect_transient=True, min_discard=discard)
    return r["mean"], (0.0 if r["n_used"] >= 2 and r["sem"] == 0 else r["sem"])


def pressure_gradient(n_vertices, n_fluid, f_rbc, f_fl, volume, gradient: str = "seed") -> float:
    """|∂P/∂z| from the forces (magnitudes) and particle numbers (module docstring)."""
    if gradient == "seed":
        return abs(n_vertices * f_rbc) / volume + abs(n_fluid * f_fl) / volume
    if gradient == "drag":
        return abs(n_vertices * f_rbc) / volume
    raise ValueError(f"unknown pressure-gradient convention '{gradient}' (seed or drag)")


def permeability(v_rbc, v_fl, phi, eta, dpdz) -> float:
    """k = (1 − φ)|v_RBC − v_fl|η/|∂P/∂z|."""
    return (1.0 - phi) * abs(v_rbc - v_fl) * eta / abs(dpdz)


def permeability_from_file(path, phi, eta, n_vertices, n_fluid, f_rbc, f_fl, volume, v_rbc="v_vrbc",
                           v_fl="v_vfl", n_blocks=10, discard=0.2, gradient="seed") -> dict:
    """k with its block-averaged error from a fix ave/time file with the columns ``v_rbc`` and ``v_fl`` (mean z
    velocities).  The error of k follows from the block means of the instantaneous k."""
    cols = read_ave_time(path)
    for c in (v_rbc, v_fl):
        if c not in cols:
            raise ValueError(f"{path}: no column '{c}' (have {', '.join(cols)})")
    dp = pressure_gradient(n_vertices, n_fluid, f_rbc, f_fl, volume, gradient)
    from .stats import series_error

    kt = (1.0 - phi) * np.abs(cols[v_rbc] - cols[v_fl]) * eta / dp
    ks = series_error(kt, detect_transient=True, min_discard=discard)
    t0 = ks["t0"]                              # the velocities over the same stationary part as k
    vr = series_error(cols[v_rbc][t0:], detect_transient=False)
    vf = series_error(cols[v_fl][t0:], detect_transient=False)
    k = ks["mean"]
    steps = cols[next(iter(cols))]
    return {"k": k, "k_err": ks["sem"], "k_darcy": 2.0 * (1.0 - phi) * k if gradient == "seed" else k,
            "v_rbc": vr["mean"], "v_rbc_err": vr["sem"], "v_fl": vf["mean"], "v_fl_err": vf["sem"], "dpdz": dp,
            "phi": phi, "eta": eta, "n_samples": int(len(kt)), "discard": discard, "gradient": gradient,
            "k_stats": ks, "k_drifting": ks["drifting"], "k_tau_int": ks["tau_int"], "k_n_eff": ks["n_eff"],
            "k_transient_step": float(steps[t0]) if len(steps) > t0 else float("nan"),
            "steps": steps.tolist(), "k_series": kt.tolist()}


def fit_k_l2(l, k, k_err=None) -> dict:
    """k = A + B·⟨l⟩² with errors (:func:`userrbc.gel.stats.fit_k_l2`); raises
    :class:`userrbc.gel.stats.FitRefused` for fewer than 4 points or B < 0."""
    from .stats import fit_k_l2 as fit

    return fit(l, k, k_err)
