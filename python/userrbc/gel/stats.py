"""Statistics of the gel analysis: errors of correlated time series, the transient, replica intervals, fits.

One module for every analysis that quotes an error (pores, percolation, permeability, the sweep table).

Transient (:func:`transient`)
    The start of the stationary part of a series is found by MSER (White's marginal standard error rule): the
    truncation d that minimises  Σ_{i≥d} (x_i − x̄_d)² / (n − d)²,  searched over the first half of the series
    (on batch means of 5 samples when there are at least 50, "MSER-5").  Everything before d is dropped.  A
    ``min_discard`` fraction can be imposed on top.

Error of the mean of a correlated series (:func:`series_error`)
    * Flyvbjerg–Petersen blocking: the series (its last 2^k samples) is halved by averaging neighbours until the
      blocks are uncorrelated; the level is chosen by Jonsson's test (Phys. Rev. E 98, 043304 (2018)):
      the smallest level j with M_j = Σ_{k≥j} n_k (γ_k/s_k²)² below the 99 % quantile of χ²_{d−j}, with s_k²
      the variance and γ_k the lag-1 autocovariance at level k.  Error = sqrt(s_j²/n_j).
    * integrated autocorrelation time τ_int = 1/2 + Σ_{t=1}^{W} ρ(t), with Sokal's window (smallest W ≥ 5τ_int);
      error = sqrt(var·2τ_int/n), effective samples n_eff = n/(2τ_int).
    The quoted ``sem`` is the larger of the two (the blocking error when the series is too short for blocking:
    < 16 samples).  With fewer than 16 samples, or n_eff < 5, ``reliable`` is False: such a series cannot give
    its own error (use replicas).
    Drift test on the retained part: least-squares slope over time, its standard error inflated by the
    statistical inefficiency 2τ_int of the residuals, a two-sided Student-t test with n_eff − 2 degrees of
    freedom; ``drifting`` when p < 0.05 (the mean is then not that of a stationary state, and this is reported,
    not hidden).

Drift over the last third (:func:`drift_last_third`)
    The admissibility criterion of the trend campaign (issue 18: a quantity "has stopped drifting" when its
    drift over the last third of the run is below its interval): the least-squares slope of the samples taken
    in the last third of the run (step ≥ 2/3 of the run's last step), times the third's length in steps.  Per
    run; a point (case) has settled when the replica mean of these drifts is within its 95 % replica interval
    (:func:`userrbc.gel.analyse.combine_replicas`, columns ``<q>_drift3`` and ``<q>_settled``).

Replicas (:func:`t_interval`)
    Mean over independent replicas ± the 95 % Student-t half-width t_{0.975, N−1}·s/√N.

Fits (:func:`fit_k_l2`, :func:`fit_linear`)
    Weighted linear least squares; parameter errors from the covariance, scaled by sqrt(χ²/dof) when that is
    above 1 (the scatter is larger than the error bars say), with χ², dof and the χ² p-value.  A fit with fewer
    points than parameters + 2 is refused (:class:`FitRefused`, with the reason), and so is k = A + B⟨l⟩² with
    B < 0 (the Carman–Kozeny form needs B > 0).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["transient", "blocking_error", "autocorrelation_time", "drift_test", "drift_last_third", "series_error",
           "t_interval",
           "FitRefused", "fit_linear", "fit_k_l2"]


def _clean(x):
    x = np.asarray(x, float).ravel()
    return x[np.isfinite(x)]


def transient(x, min_discard: float = 0.0, max_fraction: float = 0.5, batch: int = 5) -> int:
    """Index where the stationary part of ``x`` begins (MSER; module docstring)."""
    x = _clean(x)
    n = len(x)
    d0 = int(min_discard * n)
    if n < 4:
        return min(d0, max(0, n - 1))
    b = batch if n >= 10 * batch else 1
    nb = n // b
    y = x[n - nb * b:].reshape(nb, b).mean(axis=1) if b > 1 else x
    off = n - nb * b
    kmax = max(1, int(max_fraction * nb))
    best, arg = np.inf, 0
    for d in range(0, kmax):
        t = y[d:]
        if len(t) < 2:
            break
        v = float(np.sum((t - t.mean()) ** 2)) / len(t) ** 2
        if v < best - 1e-15 * abs(best if np.isfinite(best) else 0):
            best, arg = v, d
    return max(d0, off + arg * b if arg else 0)


def autocorrelation_time(x, c: float = 5.0) -> float:
    """Integrated autocorrelation time (samples) with Sokal's automatic window; 0.5 for white noise."""
    x = _clean(x)
    n = len(x)
    if n < 3:
        return 0.5
    d = x - x.mean()
    v = float(d @ d) / n
    if v <= 0:
        return 0.5
    f = np.fft.rfft(d, 2 * n)
    acf = np.fft.irfft(f * np.conj(f))[:n] / (n * v)
    tau = 0.5
    for w in range(1, n):
        tau += float(acf[w])
        if w >= c * tau:
            break
    return max(0.5, tau)


def blocking_error(x) -> tuple:
    """(error of the mean, level, n at that level) by Flyvbjerg–Petersen blocking with Jonsson's level test;
    (nan, -1, n) when fewer than 16 samples."""
    from scipy.stats import chi2

    x = _clean(x)
    n = len(x)
    if n < 16:
        return float("nan"), -1, n
    d = int(math.floor(math.log2(n)))
    y = x[n - 2 ** d:]                     # the last 2^d samples (the end is the most stationary)
    mu = y.mean()
    s, g, nk = np.zeros(d), np.zeros(d), np.zeros(d)
    for k in range(d):
        m = len(y)
        nk[k] = m
        s[k] = float(np.var(y))
        g[k] = float(np.sum((y[:-1] - mu) * (y[1:] - mu))) / m if m > 1 else 0.0
        y = 0.5 * (y[0::2] + y[1::2])
    if np.all(s <= 0):
        return 0.0, 0, int(nk[0])
    with np.errstate(divide="ignore", invalid="ignore"):
        terms = np.where(s > 0, nk * (g / s) ** 2, 0.0)
    M = np.cumsum(terms[::-1])[::-1]
    for k in range(d):
        if M[k] < chi2.ppf(0.99, d - k):
            break
    k = min(k, d - 2)                      # at least 4 blocks
    return float(math.sqrt(s[k] / nk[k])), int(k), int(nk[k])


def drift_test(x) -> dict:
    """Slope of ``x`` against its index, its standard error inflated by 2τ_int of the residuals, and the
    two-sided p value."""
    from scipy.stats import t as student

    x = _clean(x)
    n = len(x)
    if n < 4:
        return {"slope": float("nan"), "slope_err": float("nan"), "p": float("nan"), "drifting": False}
    i = np.arange(n, dtype=float)
    A = np.column_stack([np.ones(n), i - i.mean()])
    coef, *_ = np.linalg.lstsq(A, x, rcond=None)
    r = x - A @ coef
    tau = autocorrelation_time(r)              # of the residuals: a trend would inflate it and hide itself
    s2 = float(r @ r) / (n - 2)
    se = math.sqrt(s2 / float(np.sum((i - i.mean()) ** 2)) * 2.0 * tau)
    if se == 0:
        return {"slope": float(coef[1]), "slope_err": 0.0, "p": 1.0 if coef[1] == 0 else 0.0,
                "drifting": bool(coef[1] != 0)}
    dof = max(1.0, n / (2.0 * tau) - 2.0)
    p = float(2.0 * student.sf(abs(coef[1]) / se, dof))
    return {"slope": float(coef[1]), "slope_err": se, "p": p, "drifting": bool(p < 0.05)}


def drift_last_third(steps, values, last_step=None, min_samples: int = 3) -> float:
    """Change of a series over the last third of its run (module docstring): the least-squares slope of the
    samples with step ≥ 2/3·``last_step`` (default: the last sample's step) times ``last_step``/3; nan with
    fewer than ``min_samples`` finite samples there."""
    t = np.asarray(steps, float).ravel()
    x = np.asarray(values, float).ravel()
    if len(t) != len(x):
        raise ValueError(f"drift_last_third: {len(t)} steps but {len(x)} values")
    ok = np.isfinite(t) & np.isfinite(x)
    t, x = t[ok], x[ok]
    if not len(t):
        return float("nan")
    T = float(last_step) if last_step is not None and np.isfinite(last_step) else float(t.max())
    sel = t >= 2.0 * T / 3.0
    if sel.sum() < max(2, min_samples) or np.ptp(t[sel]) == 0:
        return float("nan")
    if np.ptp(x[sel]) == 0:
        return 0.0                                 # a constant third (p_φ of 0 or 1): no drift, not round-off
    slope = np.polyfit(t[sel], x[sel], 1)[0]
    return float(slope * T / 3.0)


def series_error(x, detect_transient: bool = True, min_discard: float = 0.0) -> dict:
    """Mean of the stationary part of a correlated series and its error (module docstring)."""
    x = _clean(x)
    n = len(x)
    out = {"n": n, "mean": float("nan"), "sem": float("nan"), "t0": 0, "t0_fraction": 0.0, "n_used": 0,
           "tau_int": float("nan"), "n_eff": float("nan"), "sem_blocking": float("nan"), "sem_tau": float("nan"),
           "blocking_level": -1, "drift_slope": float("nan"), "drift_p": float("nan"), "drifting": False,
           "reliable": False, "method": "none"}
    if n == 0:
        return out
    t0 = transient(x, min_discard) if detect_transient else int(min_discard * n)
    y = x[t0:]
    m = len(y)
    out.update(t0=int(t0), t0_fraction=t0 / n, n_used=m, mean=float(y.mean()))
    if m < 2:
        return out
    tau = autocorrelation_time(y)
    var = float(np.var(y, ddof=1))
    sem_tau = math.sqrt(var * 2.0 * tau / m)
    sem_b, lev, _ = blocking_error(y)
    dr = drift_test(y)
    sem = sem_tau if not np.isfinite(sem_b) else max(sem_b, sem_tau)
    out.update(tau_int=tau, n_eff=m / (2.0 * tau), sem_tau=sem_tau, sem_blocking=sem_b, blocking_level=lev,
               sem=sem, drift_slope=dr["slope"], drift_p=dr["p"], drifting=dr["drifting"],
               reliable=bool(m >= 16 and m / (2.0 * tau) >= 5),
               method="max(blocking, tau_int)" if np.isfinite(sem_b) else "tau_int (too short for blocking)")
    return out


def t_interval(values, confidence: float = 0.95) -> dict:
    """Mean of independent replicas and the Student-t half-width of its ``confidence`` interval."""
    from scipy.stats import t as student

    v = _clean(values)
    n = len(v)
    if n == 0:
        return {"mean": float("nan"), "half_width": float("nan"), "sd": float("nan"), "n": 0}
    if n == 1:
        return {"mean": float(v[0]), "half_width": float("nan"), "sd": float("nan"), "n": 1}
    sd = float(np.std(v, ddof=1))
    h = float(student.ppf(0.5 + confidence / 2, n - 1)) * sd / math.sqrt(n)
    return {"mean": float(v.mean()), "half_width": h, "sd": sd, "n": n, "confidence": confidence}


class FitRefused(ValueError):
    """A fit that would mean nothing (too few points, an unphysical sign)."""


def fit_linear(M, y, yerr=None, names=None) -> dict:
    """Weighted least squares y ≈ M·p (module docstring); ``yerr`` None: unit weights, errors from the scatter."""
    from scipy.stats import chi2 as chi2d

    M = np.asarray(M, float)
    y = np.asarray(y, float)
    npar = M.shape[1]
    names = names or [f"p{k}" for k in range(npar)]
    ok = np.isfinite(y) & np.all(np.isfinite(M), axis=1)
    w = np.ones(len(y))
    weighted = False
    if yerr is not None:
        e = np.asarray(yerr, float)
        if np.all(np.isfinite(e[ok]) & (e[ok] > 0)):
            w = 1.0 / e ** 2
            weighted = True
    M, y, w = M[ok], y[ok], w[ok]
    n = len(y)
    if n < npar + 2:
        raise FitRefused(f"{n} usable point(s) for {npar} parameters: a fit needs at least {npar + 2} "
                         f"(parameters + 2) to have an error of its own")
    Mw = M * w[:, None]
    cov = np.linalg.inv(M.T @ Mw)
    p = cov @ (Mw.T @ y)
    r = y - M @ p
    chi2 = float(r @ (w * r))
    dof = n - npar
    scale = max(1.0, chi2 / dof) if weighted else chi2 / dof
    cov_s = cov * scale
    out = {"n": int(n), "dof": int(dof), "chi2": chi2, "chi2_dof": chi2 / dof,
           "p_value": float(chi2d.sf(chi2, dof)) if weighted else float("nan"), "weighted": weighted,
           "error_scale": math.sqrt(scale), "cov": cov_s.tolist()}
    for k, nm in enumerate(names):
        out[nm] = float(p[k])
        out[nm + "_err"] = float(math.sqrt(max(cov_s[k, k], 0.0)))
    return out


def fit_k_l2(l, k, k_err=None) -> dict:
    """k = A + B·⟨l⟩² (seed Fig. 4f) by :func:`fit_linear`; refused (:class:`FitRefused`) with fewer than 4
    points or B < 0."""
    l = np.asarray(l, float)
    f = fit_linear(np.column_stack([np.ones(len(l)), l ** 2]), k, k_err, names=["A", "B"])
    if f["B"] < 0:
        raise FitRefused(f"k = A + B<l>^2 gives B = {f['B']:.3g} +- {f['B_err']:.2g} < 0: k does not rise with "
                         f"<l> over these {f['n']} points, so there is no Carman-Kozeny B to quote")
    return f
