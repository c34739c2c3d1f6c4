"""Structure factor and void correlation length: a second pore scale, independent of the chords.

Void indicator field
    I(r) = 1 outside every cell, 0 inside, sampled exactly at the centres of an n_x × n_y × n_z grid (lines along
    x through the (y, z) grid centres, :func:`userrbc.gel.geometry.depth_on_lines`).

Structure factor (numpy.fft)
    δI = I − φ_v (φ_v = void fraction), S(q) = |Σ_r δI(r) e^{−iq·r}|²/N (N grid points), averaged over shells
    of |q| of width 2π/L_max.  Its peak q* (q > 0) gives the length 2π/q*.

Correlation function
    C(r) = <δI(x) δI(x + r)> / (φ_v(1 − φ_v)) (inverse FFT of |FFT(δI)|², Wiener–Khinchin, periodic), shell
    averaged; C(0) = 1.  Reported: the correlation length ξ = ∫₀^{r₀} C(r) dr (r₀ = first zero of C), the first
    zero r₀, and the void chord estimate from the initial slope: for a two-phase medium S₂'(0) = −s/4 (s =
    interface area per volume), hence C'(0) = −s/(4φ_v(1 − φ_v)) and the mean void chord (isotropic) is
    l_C = 4φ_v/s = −1/((1 − φ_v)·C'(0)).  The slope is fitted over the first ``slope_points`` shells (the grid
    spacing limits its accuracy; use a spacing well below the cell thickness).

Vertex structure factor (:func:`vertex_structure_factor`; in LAMMPS, ``compute rbc/structure``)
    S(q) = |Σ_r δρ(r) e^{−iq·r}|²/N of the membrane-vertex density ρ on an n_x × n_y × n_z grid (nearest grid
    point: f = (x − lo)/L wrapped into [0, 1), cell ⌊f n⌋; δρ = ρ − mean, N vertices), shell-averaged as above.
"""

from __future__ import annotations

import math

import numpy as np

from . import geometry as G

__all__ = ["void_field", "structure_factor", "correlation", "structure_summary", "vertex_structure_factor"]


def void_field(X, faces, L, n=128) -> np.ndarray:
    """Void indicator (nx, ny, nz) of contiguous cells ``X`` (ncell, nv, 3) on a grid of n points per edge (or
    (nx, ny, nz)), sampled at the cell centres (i + ½)·L/n."""
    L = np.broadcast_to(np.asarray(L, float), (3,))
    n = np.broadcast_to(np.asarray(n, int), (3,))
    sp = L / n
    X = np.asarray(X, float)
    nc, nv, _ = X.shape
    if nc == 0:
        return np.ones(tuple(n))
    V = X.reshape(-1, 3)
    F = (np.asarray(faces)[None] + (np.arange(nc) * nv)[:, None, None]).reshape(-1, 3)
    g = G.LineGrid(0, 0.5 * sp[1], sp[1], int(n[1]), 0.5 * sp[2], sp[2], int(n[2]))
    ln, t, s = G.line_crossings(V, F, L, g)
    xs = (np.arange(n[0]) + 0.5) * sp[0]
    ql = np.repeat(np.arange(g.n), n[0])
    qx = np.tile(xs, g.n)
    depth = G.depth_on_lines(ln, t, s, g.n, L[0], ql, qx)
    # line index = j*nz + k  (j: y, k: z); point order (line, i)
    I = (depth == 0).reshape(int(n[1]), int(n[2]), int(n[0]))
    return np.transpose(I, (2, 0, 1)).astype(float)


def _shell_average(field3, kmag, width, kmax=None):
    k = kmag.ravel()
    v = field3.ravel()
    if kmax is None:
        kmax = k.max()
    nb = int(kmax / width) + 1
    idx = np.floor(k / width + 0.5).astype(np.int64)
    ok = idx < nb
    s = np.bincount(idx[ok], weights=v[ok], minlength=nb)
    c = np.bincount(idx[ok], minlength=nb)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.arange(nb) * width, s / c, c


def _q_shells(S, L, n):
    """Shell average of a power spectrum S on the FFT grid n of the box L: |q| shells of width 2π/L_max up to
    q_max = min π n_k/L_k (:func:`_shell_average`)."""
    qs = [2 * np.pi * np.fft.fftfreq(int(n[k]), d=L[k] / n[k]) for k in range(3)]
    qx, qy, qz = np.meshgrid(*qs, indexing="ij")
    qm = np.sqrt(qx ** 2 + qy ** 2 + qz ** 2)
    width = 2 * np.pi / float(L.max())
    qmax = min(float(np.pi * n[k] / L[k]) for k in range(3))
    return _shell_average(S, qm, width, qmax)


def structure_factor(I, L):
    """Shell-averaged S(q) of the void indicator: (q, S(q), counts), q in rad/µm."""
    L = np.broadcast_to(np.asarray(L, float), (3,))
    n = np.array(I.shape)
    d = I - I.mean()
    Fk = np.fft.fftn(d)
    S = np.abs(Fk) ** 2 / d.size
    return _q_shells(S, L, n)


def vertex_structure_factor(P, L, n=64, lo=0.0):
    """Shell-averaged S(q) of the density of the points ``P`` (m, 3) on a grid of n points per edge (or
    (nx, ny, nz)) in the periodic box [lo, lo + L): (q, S(q), counts) (module docstring); the definition of
    LAMMPS's ``compute rbc/structure``."""
    L = np.broadcast_to(np.asarray(L, float), (3,))
    lo = np.broadcast_to(np.asarray(lo, float), (3,))
    n = np.broadcast_to(np.asarray(n, int), (3,))
    P = np.asarray(P, float).reshape(-1, 3)
    if len(P) == 0:
        raise ValueError("no points")
    f = (P - lo) / L
    f = f - np.floor(f)
    idx = np.minimum((f * n).astype(np.int64), n - 1)
    rho = np.zeros(tuple(int(v) for v in n))
    np.add.at(rho, (idx[:, 0], idx[:, 1], idx[:, 2]), 1.0)
    d = rho - len(P) / rho.size
    S = np.abs(np.fft.fftn(d)) ** 2 / len(P)
    return _q_shells(S, L, n)


def correlation(I, L):
    """Shell-averaged normalised void correlation C(r) (C(0) = 1): (r, C(r), counts)."""
    L = np.broadcast_to(np.asarray(L, float), (3,))
    n = np.array(I.shape)
    phi = I.mean()
    d = I - phi
    Fk = np.fft.fftn(d)
    C = np.real(np.fft.ifftn(np.abs(Fk) ** 2)) / d.size
    var = phi * (1 - phi)
    C = C / var if var > 0 else C
    rs = []
    for k in range(3):
        i = np.arange(n[k])
        i = np.where(i > n[k] // 2, i - n[k], i)
        rs.append(i * L[k] / n[k])
    rx, ry, rz = np.meshgrid(*rs, indexing="ij")
    rm = np.sqrt(rx ** 2 + ry ** 2 + rz ** 2)
    width = float(np.min(L / n))
    return _shell_average(C, rm, width, 0.5 * float(L.min()))


def structure_summary(I, L, slope_points: int = 3) -> dict:
    """Void fraction, S(q) peak and length, correlation length ξ, first zero r₀, chord from the slope of C."""
    phi = float(I.mean())
    q, S, _ = structure_factor(I, L)
    r, C, _ = correlation(I, L)
    good = (q > 0) & np.isfinite(S)
    ipk = np.nonzero(good)[0][np.argmax(S[good])] if good.any() else 0
    qpk = float(q[ipk]) if good.any() else float("nan")
    # first zero of C and the integral up to it
    Cf = np.where(np.isfinite(C), C, 0.0)
    neg = np.nonzero(Cf < 0)[0]
    if len(neg):
        z = neg[0]
        r0 = float(r[z - 1] + (r[z] - r[z - 1]) * Cf[z - 1] / (Cf[z - 1] - Cf[z]))
        rr = np.concatenate([r[:z], [r0]])
        cc = np.concatenate([Cf[:z], [0.0]])
    else:
        r0 = float("nan")
        rr, cc = r, Cf
    xi = float(np.sum(0.5 * (cc[1:] + cc[:-1]) * np.diff(rr)))
    k = max(2, slope_points + 1)
    slope = float(np.polyfit(r[:k], Cf[:k], 1)[0]) if len(r) >= k else float("nan")
    l_c = -1.0 / ((1 - phi) * slope) if slope < 0 and phi < 1 else float("nan")
    return {"void_fraction": phi, "q_peak": qpk, "length_from_peak": 2 * math.pi / qpk if qpk > 0 else float("nan"),
            "correlation_length": xi, "correlation_zero": r0, "slope_C0": slope, "chord_from_slope": l_c,
            "grid": list(I.shape), "spacing": (np.asarray(L, float) / np.array(I.shape)).tolist(),
            "q": q.tolist(), "S": np.where(np.isfinite(S), S, 0.0).tolist(), "r": r.tolist(), "C": Cf.tolist()}
