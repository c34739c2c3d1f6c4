"""Pore sizes of a suspension: chords of straight lines outside the cells (seed §III.B, SPEC §5).

For every frame, ``n_slices`` xy slices at constant z (evenly spaced, offset by half a spacing), and in each
slice ``n_lines`` straight lines along x (at evenly spaced y) and ``n_lines`` along y (at evenly spaced x).  The
segments of these lines outside every cell (cell interiors from the closed surfaces, periodic box) and outside
the contact gaps (below) are the chords; their lengths form the pore-size distribution and their mean is ⟨l⟩.

Contact gaps are not pores
    Adhered (or pressed) membranes sit about σ apart (seed: "the visible gaps between discocytes within a given
    rouleau ... come from the excluded-volume distance σ"; :mod:`userrbc.gel.contact`).  A point outside the
    cells is in a contact gap when the sum of its distances to the two nearest *different* cells is below the
    gap distance d_gap (default :func:`userrbc.gel.contact.gap_distance`, (26/7)^(1/6)σ = 0.747 µm for
    σ = 0.6 µm): it then lies between two membranes closer than d_gap — inside the rouleau gap, whatever the
    direction of the line (across the gap, or running inside it).  The contact gaps count as solid: a chord
    that lies in one disappears, a chord that enters one ends there.  The rule leaves chords between membranes
    farther apart than d_gap, and chords between two parts of the same cell, exactly as they were.  Numerics:
    the distances are those to a sampling of every face at spacing ≤ ``gap_spacing`` (0.1 µm; overestimates the
    distance by ≤ 0.06 µm next to a membrane, ~0.01 µm at 0.3 µm), the chords are classified at points
    ``gap_resolution`` (0.05 µm) apart, so a chord entirely inside (or outside) the gaps keeps its exact ends
    and a cut falls within half a resolution of the gap's edge.  ``gap=0`` switches the rule off.

Lines that meet no cell
    A line that meets no cell (and no contact gap) has no chord: it is not a box-length pore, since its length
    would be the box's, not the structure's.  Such lines are counted apart (``n_spanning``, ``spanning_fraction``
    of the lines); ``spanning=True`` in :func:`summarise` adds them back as chords of the box length (the old
    convention, reported as ``mean_l_with_spanning``).  Also reported: the Cauchy estimator (total void length /
    number of chords), which for isotropic geometries equals 4·V_void/S.

Oblique lines: the box-size bias of the lines along x and y
    A line along x closes on itself after one box length: a chord longer than the box cannot exist, and the
    lines that would hold one are left out as meeting no cell.  ⟨l⟩ of the axis lines therefore grows with the
    box wherever chords of the order of the box are common, whatever the structure does.  The paper's (50 µm)³
    box keeps that small; a 16–36 µm box does not.  Lines of an oblique lattice direction (q, p) of the slice
    close only after |(q·Lx, p·Ly)|: with :data:`OBLIQUE_DIRECTIONS`, √13 = 3.6 box lengths.  Their chords are
    cut 3.6× later, and few of them meet no cell.  In a large box both kinds of lines give the same ⟨l⟩ (the
    chord statistics of an isotropic slice do not depend on the direction).  The analysis reports both:
    ``pores`` (the paper's lines, the campaign's ⟨l⟩) and ``pores_oblique`` (:mod:`userrbc.gel.analyse`).

The crossings are exact (:func:`userrbc.gel.geometry.line_crossings`); the positions of the lines are offset by
tiny irrational fractions of a spacing (golden-ratio based) so that they do not fall on symmetry planes of
constructed geometries.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import geometry as G
from .contact import gap_distance

__all__ = ["PoreSample", "write_chords_csv", "ObliqueFrame", "oblique_frame", "OBLIQUE_DIRECTIONS", "ContactGaps",
           "split_at_gaps", "pore_chords", "pore_sizes", "summarise", "histogram", "block_sem", "slice_sections"]

_OFF = (0.5 + 1e-4 * (math.sqrt(5) - 1) / 2, 0.5 + 1e-4 * (math.sqrt(2) - 1))


@dataclass
class PoreSample:
    """Chords of one frame: per chord its length, direction (0 = along x, 1 = along y), slice z, the transverse
    coordinate of its line (y for x-lines, x for y-lines), its start along the line and the spanning flag."""
    length: np.ndarray
    direction: np.ndarray
    z: np.ndarray
    line_pos: np.ndarray
    start: np.ndarray
    spanning: np.ndarray
    void_length: float
    n_lines: int
    step: int = 0
    line_length: float = 0.0      # total length of all lines
    bad_lines: int = 0
    meta: dict = field(default_factory=dict)
    gap_length: float = 0.0       # line length inside contact gaps (not pores)
    n_gap_chords: int = 0         # chords (of the cells alone) that lie entirely in a contact gap
    n_cut_chords: int = 0         # chords cut by a contact gap
    gap: float = 0.0              # the gap distance used

    def mean(self, spanning=False):
        l = self.length if spanning else self.length[~self.spanning]
        return float(np.mean(l)) if len(l) else float("nan")

    def cauchy(self):
        n = int(np.sum(~self.spanning))
        return self.void_length / n if n else float("inf")

    def direction_names(self) -> dict:
        """Direction code → name: 0 → "x", 1 → "y", an oblique (q, p) → "q,p" (from ``meta["directions"]``, the
        directions given to :func:`pore_chords`; without them the codes 0 and 1 are named and the others kept)."""
        dirs = self.meta.get("directions")
        if dirs is None:
            return {0: "x", 1: "y", **{int(c): str(int(c)) for c in np.unique(self.direction) if c > 1}}
        return {(2 + i if isinstance(d, (list, tuple)) else int(d)):
                (f"{int(d[0])},{int(d[1])}" if isinstance(d, (list, tuple)) else "xy"[int(d)])
                for i, d in enumerate(dirs)}


def write_chords_csv(samples, path):
    """The chords of ``samples`` (:class:`PoreSample`) as CSV: step, direction (x, y or q,p), z, line position,
    start, length, spanning (1 = the line meets no cell apart)."""
    import csv
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["step", "direction", "z", "line_pos", "start", "length", "spanning"])
        for s in samples:
            names = s.direction_names()
            for d, z, pos, st, le, sp in zip(s.direction, s.z, s.line_pos, s.start, s.length, s.spanning):
                w.writerow([int(s.step), names[int(d)], f"{z:.4f}", f"{pos:.4f}", f"{st:.4f}", f"{le:.5f}",
                            int(sp)])


def _flatten(X, faces):
    X = np.asarray(X, float)
    nc, nv, _ = X.shape
    F = (np.asarray(faces)[None] + (np.arange(nc) * nv)[:, None, None]).reshape(-1, 3)
    return X.reshape(-1, 3), F


@dataclass
class ObliqueFrame:
    """The closed lines of lattice direction (q, p) on the periodic slice (coprime integers): the straight line
    along e1 = (q·Lx, p·Ly) closes on itself after ``length`` = |e1|, and the parallel closed lines lie
    ``spacing`` = Lx·Ly/|e1| apart (they tile the slice).  ``M`` maps (x, y) to (a, b): a the distance along the
    lines, b the distance across them; in (a, b) the slice is the rectangular periodic cell length × spacing
    (M is the shear that sends the lattice basis e1, e2 to its sides, det M = 1, e2 = (r·Lx, s·Ly) with
    q·s − p·r = 1), so the lines are axis lines of that cell.  ``Minv`` maps back."""
    q: int
    p: int
    length: float
    spacing: float
    M: np.ndarray
    Minv: np.ndarray


def oblique_frame(q: int, p: int, L) -> ObliqueFrame:
    """:class:`ObliqueFrame` of lattice direction (q, p) in a box of lengths ``L`` (only Lx, Ly are used)."""
    q, p = int(q), int(p)
    if math.gcd(q, p) != 1:
        raise ValueError(f"an oblique direction (q, p) needs coprime integers, got ({q}, {p})")
    # extended Euclid: q·s − p·r = 1
    def egcd(a, b):
        if b == 0:
            return (a, 1, 0)
        g, x, y = egcd(b, a % b)
        return (g, y, x - (a // b) * y)
    g, x, y = egcd(q, p)              # q·x + p·y = g = ±1
    s_, r_ = x * g, -y * g            # q·s − p·r = g² = 1
    Lx, Ly = float(L[0]), float(L[1])
    B = np.array([[q * Lx, r_ * Lx], [p * Ly, s_ * Ly]])      # columns e1, e2
    length = float(math.hypot(q * Lx, p * Ly))
    spacing = Lx * Ly / length
    M = np.diag([length, spacing]) @ np.linalg.inv(B)
    return ObliqueFrame(q, p, length, spacing, M, np.linalg.inv(M))


#: the oblique lines of the unclipped pore size (``pores_oblique`` in analysis.json): two perpendicular lattice
#: directions, 33.7° and 123.7° from x in a cubic box; their closed lines are √13 = 3.6 box lengths long
OBLIQUE_DIRECTIONS = ((3, 2), (-2, 3))


class ContactGaps:
    """Which points lie in a contact gap: the sum of their distances to the two nearest different cells is below
    ``distance`` (module docstring).  Distances to a sampling of the faces at spacing ≤ ``spacing`` (periodic
    cKDTree per cell), of only the faces near another cell, which is exact for the gap test: the sum over the
    nearest pair of cells is attained on such faces and elsewhere can only grow."""

    def __init__(self, X, faces, L, distance: float, spacing: float = 0.1):
        from scipy.spatial import cKDTree

        X = np.asarray(X, float)
        F = np.asarray(faces)
        self.L = np.broadcast_to(np.asarray(L, float), (3,)).copy()
        self.distance = float(distance)
        nc = len(X)
        E = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
        emax = float(np.max(np.linalg.norm(X[0][E[:, 0]] - X[0][E[:, 1]], axis=1))) if nc else 1.0
        m = max(1, int(math.ceil(emax / spacing)))
        ij = np.array([(i, j) for i in range(m + 1) for j in range(m + 1 - i)], float)
        W = np.column_stack([m - ij.sum(axis=1), ij[:, 0], ij[:, 1]]) / m          # barycentric sample points
        # Only faces near another cell can hold the nearest points of a gap point (the two nearest points are
        # closer than ``distance`` to each other, and a triangle lies within its longest edge of each vertex):
        # the faces with a vertex within distance + 2·(longest edge) of a vertex of another cell.
        near = np.zeros(nc * X.shape[1] if nc else 0, bool)
        if nc > 1 and self.distance > 0:
            pr = G.intercell_pairs(X, self.L, self.distance + 2.0 * emax)
            near[pr.ravel()] = True
        near = near.reshape(nc, -1) if nc else near.reshape(0, 0)
        self.trees, cen, rad, clouds = [], [], [], []
        for c in range(nc):
            fz = np.any(near[c][F], axis=1)
            if not fz.any():
                continue
            P = np.einsum("pk,fkd->fpd", W, X[c][F[fz]]).reshape(-1, 3)
            ctr = P.mean(axis=0)
            rad.append(float(np.sqrt(np.max(np.sum((P - ctr) ** 2, axis=1)))))
            cen.append(G._wrap(ctr, self.L))
            P = G._wrap(P, self.L)
            self.trees.append(cKDTree(P, boxsize=self.L))
            clouds.append(P)
        self.centres, self.radii = np.array(cen).reshape(-1, 3), np.array(rad)
        self.all = cKDTree(np.concatenate(clouds), boxsize=self.L) if len(clouds) > 1 else None

    def nearest_two(self, Q):
        """Distances (d1, d2) of points ``Q`` to the nearest and the second-nearest different cell (inf beyond
        ``distance``); only points with d1 < distance/2 are examined (the others cannot be in a gap)."""
        from scipy.spatial import cKDTree

        Q = G._wrap(np.asarray(Q, float).reshape(-1, 3), self.L)
        d1 = np.full(len(Q), np.inf)
        d2 = np.full(len(Q), np.inf)
        if self.all is None or len(self.trees) < 2 or not len(Q) or self.distance <= 0:
            return d1, d2
        dg, _ = self.all.query(Q, distance_upper_bound=0.5 * self.distance)
        cand = np.nonzero(np.isfinite(dg))[0]
        if not len(cand):
            return d1, d2
        Qc = Q[cand]
        qt = cKDTree(Qc, boxsize=self.L)
        b1 = np.full(len(cand), np.inf)
        b2 = np.full(len(cand), np.inf)
        for c, tree in enumerate(self.trees):
            idx = qt.query_ball_point(self.centres[c], self.radii[c] + self.distance)
            if not len(idx):
                continue
            idx = np.asarray(idx, np.int64)
            dd, _ = tree.query(Qc[idx], distance_upper_bound=self.distance)
            o1, o2 = b1[idx], b2[idx]
            new = dd < o1
            b2[idx] = np.where(new, o1, np.minimum(o2, dd))
            b1[idx] = np.where(new, dd, o1)
        d1[cand], d2[cand] = b1, b2
        return d1, d2

    def contains(self, Q) -> np.ndarray:
        d1, d2 = self.nearest_two(Q)
        return d1 + d2 < self.distance


def split_at_gaps(length, start, points_of, in_gap, resolution: float = 0.05, circular=None):
    """Cut chords at contact gaps.  ``length``, ``start`` of the chords along their lines; ``points_of(i, t)``
    the 3D points at axial positions t of chords i; ``in_gap(points)`` the gap test; ``circular`` (bool per
    chord): the chord is a whole periodic line, so its first and last pieces are one.  Returns (parent index,
    start, length) of the pieces outside the gaps, and per parent chord the length inside gaps."""
    length = np.asarray(length, float)
    start = np.asarray(start, float)
    n = len(length)
    if n == 0:
        return np.zeros(0, np.int64), np.zeros(0), np.zeros(0), np.zeros(0)
    m = np.maximum(1, np.ceil(length / resolution).astype(np.int64))
    h = length / m
    first = np.cumsum(m) - m
    par = np.repeat(np.arange(n), m)
    j = np.arange(int(m.sum())) - first[par]
    t = start[par] + (j + 0.5) * h[par]
    g = np.asarray(in_gap(points_of(par, t)), bool)
    keep = ~g
    last = j == m[par] - 1
    prev_g = np.concatenate([[True], g[:-1]]) | (j == 0)          # a piece begins after a gap or at the chord start
    next_g = np.concatenate([g[1:], [True]]) | last
    begin = keep & prev_g
    end = keep & next_g
    b_idx, e_idx = np.nonzero(begin)[0], np.nonzero(end)[0]       # paired in order (pieces do not nest)
    p = par[b_idx]
    s0 = start[p] + j[b_idx] * h[p]
    s1 = start[p] + (j[e_idx] + 1) * h[p]
    gap_len = np.bincount(par[g], weights=h[par[g]], minlength=n)
    le = s1 - s0
    if circular is not None and len(p):
        circ = np.asarray(circular, bool)
        cnt = np.bincount(p, minlength=n)
        # a circle cut by gaps: its piece at the start of the line and its piece at the end are one piece
        f_idx = np.cumsum(cnt) - cnt                     # first piece of every parent (pieces are in order)
        l_idx = f_idx + cnt - 1
        merge = circ & (cnt > 1) & (gap_len > 0)
        merge &= np.isclose(s0[np.minimum(f_idx, len(p) - 1)], start) & \
            np.isclose(s1[np.minimum(l_idx, len(p) - 1)], start + length)
        if merge.any():
            fi, li = f_idx[merge], l_idx[merge]
            le = le.copy()
            le[li] += le[fi]
            drop = np.zeros(len(p), bool)
            drop[fi] = True
            p, s0, le = p[~drop], s0[~drop], le[~drop]
    return p, s0, le, gap_len


def pore_chords(X, faces, L, n_slices: int = 10, n_lines: int = 100, z_values=None, directions=(0, 1),
                step: int = 0, gap=None, gap_resolution: float = 0.05, gap_spacing: float = 0.1,
                gaps=None) -> PoreSample:
    """Chords of one configuration.  ``X`` (ncell, nv, 3) contiguous cell vertices, ``faces`` the template
    faces, ``L`` box lengths.  ``z_values`` overrides the evenly spaced slices (must then be evenly spaced too,
    or is handled slice by slice).  ``directions``: 0 (lines along x), 1 (along y) or lattice directions (q, p)
    of coprime integers (the closed oblique lines of :class:`ObliqueFrame`, about ``n_lines`` × Ly/|e1| of them
    per slice, so that every direction has about the same total length per box length; chord direction codes 2,
    3, ... in the order given).  ``gap``: the contact-gap distance (default
    :func:`~userrbc.gel.contact.gap_distance` of σ = 0.6 µm; 0 = no gap rule; module docstring).  ``gaps``: a
    :class:`ContactGaps` of this configuration built once for several calls (its distance is the gap; ``gap``
    must then be None or equal to it)."""
    L = np.broadcast_to(np.asarray(L, float), (3,))
    if gaps is not None:
        if gap is not None and float(gap) != gaps.distance:
            raise ValueError(f"pore_chords: gap = {gap} but the ContactGaps given were built for {gaps.distance:.4g}")
        if not np.allclose(gaps.L, L):
            raise ValueError(f"pore_chords: the ContactGaps given were built for the box {list(gaps.L)}, not {list(L)}")
        gap = gaps.distance
        if gap <= 0 or len(X) < 2:
            gaps = None
    else:
        gap = gap_distance() if gap is None else float(gap)
        gaps = ContactGaps(X, faces, L, gap, gap_spacing) if gap > 0 and len(X) > 1 else None
    V, F = _flatten(X, faces)
    if z_values is None:
        dz = L[2] / n_slices
        zs = [(_OFF[1] + k) * dz for k in range(n_slices)]
        groups = [(zs[0], dz, n_slices)]
    else:
        zs = sorted(float(z) - math.floor(float(z) / L[2]) * L[2] for z in z_values)
        groups = [(z, 1.0, 1) for z in zs]
    parts = []
    vl = 0.0
    nl = 0
    tl = 0.0
    bad = 0
    gl, ngap, ncut = 0.0, 0, 0
    for (z0, dz, nz) in groups:
        for di, d in enumerate(directions):
            if isinstance(d, (tuple, list)):        # an oblique lattice direction (q, p) of the slice
                fr = oblique_frame(d[0], d[1], L)
                Vd = np.column_stack([V[:, :2] @ fr.M.T, V[:, 2]])
                La = fr.length
                nb = max(1, int(round(n_lines * fr.spacing / L[1])))
                db = fr.spacing / nb
                g = G.LineGrid(0, _OFF[0] * db, db, nb, z0, dz, nz)
                ln, t, s = G.line_crossings(Vd, F, np.array([fr.length, fr.spacing, L[2]]), g)
                ch = G.chords(ln, t, s, g.n, La)
                j, k = np.divmod(ch.line, g.nv)
                pos, zz = g.u0 + j * g.du, g.v0 + k * g.dv
                code = 2 + di

                def real(tt, pos_i, fr=fr):
                    return np.column_stack([tt, pos_i]) @ fr.Minv.T
            elif d in (0, 1):
                La = float(L[d])
                code = d
                if d == 0:      # lines along x: u = y (many), v = z (slices)
                    dy = L[1] / n_lines
                    g = G.LineGrid(0, _OFF[0] * dy, dy, n_lines, z0, dz, nz)
                    ln, t, s = G.line_crossings(V, F, L, g)
                    ch = G.chords(ln, t, s, g.n, La)
                    j, k = np.divmod(ch.line, g.nv)
                    pos, zz = g.u0 + j * g.du, g.v0 + k * g.dv
                else:           # lines along y: u = z (slices), v = x (many)
                    dx = L[0] / n_lines
                    g = G.LineGrid(1, z0, dz, nz, _OFF[0] * dx, dx, n_lines)
                    ln, t, s = G.line_crossings(V, F, L, g)
                    ch = G.chords(ln, t, s, g.n, La)
                    j, k = np.divmod(ch.line, g.nv)
                    zz, pos = g.u0 + j * g.du, g.v0 + k * g.dv

                def real(tt, pos_i, d=d):
                    P = np.empty((len(tt), 2))
                    P[:, d], P[:, 1 - d] = tt, pos_i
                    return P
            else:
                raise ValueError(f"pore_chords: a direction is 0 (x), 1 (y) or a pair (q, p) of coprime integers, "
                                 f"got {d!r}")
            length, start, span = ch.length, ch.start, ch.spanning
            if gaps is not None:
                def points_of(i, tt, pos=pos, zz=zz, real=real):
                    return np.column_stack([real(tt, pos[i]), zz[i]])
                par, st, le, glen = split_at_gaps(length, start, points_of, gaps.contains, gap_resolution,
                                                  circular=span)
                gl += float(glen.sum())
                ngap += int(np.sum(glen >= length - 1e-9 * np.maximum(1.0, length)))
                ncut += int(np.sum((glen > 0) & (glen < length - 1e-9 * np.maximum(1.0, length))))
                touched = glen > 0
                st = st - np.floor(st / La) * La
                length, start, span = le, st, span[par] & ~touched[par]
                pos, zz = pos[par], zz[par]
            parts.append((length, np.full(len(length), code), zz, pos, start, span))
            vl += float(np.sum(length))
            nl += g.n
            tl += g.n * La
            bad += len(ch.bad_lines)
    cat = [np.concatenate([p[i] for p in parts]) for i in range(6)]
    return PoreSample(cat[0], cat[1].astype(np.int64), cat[2], cat[3], cat[4], cat[5].astype(bool), vl, nl, step,
                      tl, bad, meta={"directions": [list(d) if isinstance(d, (tuple, list)) else int(d)
                                                    for d in directions]},
                      gap_length=gl, n_gap_chords=ngap, n_cut_chords=ncut, gap=gap)


def pore_sizes(frames, faces, n_slices=10, n_lines=100, directions=(0, 1)) -> list:
    """:func:`pore_chords` for every :class:`~userrbc.gel.dumps.CellFrame` in ``frames``."""
    return [pore_chords(f.X, faces, f.L, n_slices=n_slices, n_lines=n_lines, directions=directions, step=f.step)
            for f in frames]


def block_sem(values, n_blocks: int = 5) -> float:
    """Error of the mean of a correlated series: :func:`userrbc.gel.stats.series_error` (kept for callers;
    ``n_blocks`` is ignored)."""
    from .stats import series_error

    return series_error(values, detect_transient=False)["sem"]


def histogram(lengths, bins=None, L=None):
    """Probability density of chord lengths: (bin edges, density).  Default bins: 0.25 µm up to the largest
    finite chord."""
    l = np.asarray(lengths, float)
    if bins is None:
        top = float(np.max(l)) if len(l) else 1.0
        bins = np.arange(0.0, top + 0.25, 0.25)
    h, e = np.histogram(l, bins=bins, density=True)
    return e, h


def summarise(samples, spanning=False, n_blocks=5) -> dict:
    """⟨l⟩ over all chords of all frames (lines that meet no cell left out unless ``spanning``), its error over
    frames (:func:`userrbc.gel.stats.series_error` of the per-frame means), the Cauchy estimator, the number of
    chords, of lines that meet no cell and of chords removed as contact gaps, and per-direction means."""
    from .stats import series_error

    if not samples:
        return {}
    allL = np.concatenate([s.length for s in samples])
    allS = np.concatenate([s.spanning for s in samples])
    dirs = np.concatenate([s.direction for s in samples])
    use = np.ones(len(allL), bool) if spanning else ~allS
    fin = ~allS
    per_frame = [s.mean(spanning) for s in samples]
    err = series_error(per_frame, detect_transient=False)
    n_lines = int(sum(s.n_lines for s in samples))
    tot_len = sum(s.line_length for s in samples)

    def m(sel):
        return float(np.mean(allL[sel])) if sel.any() else float("nan")

    out = {
        "mean_l": m(use),
        "sem_l": err["sem"] if len(samples) > 1 else
        float(np.std(allL[use], ddof=1) / math.sqrt(use.sum())) if use.sum() > 1 else float("nan"),
        "sem_l_method": err["method"] if len(samples) > 1 else "chords of one frame (correlated: a lower bound)",
        "sem_l_detail": err,
        "std_l": float(np.std(allL[use])) if use.any() else float("nan"),
        "median_l": float(np.median(allL[use])) if use.any() else float("nan"),
        "mean_l_x": m(use & (dirs == 0)),
        "mean_l_y": m(use & (dirs == 1)),
        # per direction code (0 = x, 1 = y, 2, 3, ... the oblique directions in the order given to pore_chords)
        "mean_l_by_direction": {str(int(c)): m(use & (dirs == c)) for c in np.unique(dirs)},
        "mean_l_with_spanning": m(np.ones(len(allL), bool)),
        "cauchy_l": float(sum(s.void_length for s in samples)) / max(1, int(fin.sum())),
        "n_chords": int(use.sum()),
        "n_spanning": int(allS.sum()),
        "spanning_fraction": float(allS.sum() / max(1, n_lines)),
        "n_lines": n_lines,
        "n_frames": len(samples),
        "void_line_fraction": float(sum(s.void_length for s in samples) / max(1e-300, tot_len)),
        "gap_line_fraction": float(sum(s.gap_length for s in samples) / max(1e-300, tot_len)),
        "n_gap_chords": int(sum(s.n_gap_chords for s in samples)),
        "n_cut_chords": int(sum(s.n_cut_chords for s in samples)),
        "gap_distance": float(samples[0].gap),
        "bad_lines": int(sum(s.bad_lines for s in samples)),
        "includes_spanning": bool(spanning),
        "per_frame_mean_l": per_frame,
        "steps": [int(s.step) for s in samples],
    }
    return out


def slice_sections(X, faces, L, z0):
    """Cross-section of the cells with the plane z = z0: line segments (m, 2, 2) in (x, y), wrapped into the box
    (for drawing), and the cell index of each."""
    L = np.broadcast_to(np.asarray(L, float), (3,))
    X = np.asarray(X, float)
    nc, nv, _ = X.shape
    segs, owner = [], []
    for c in range(nc):
        T = X[c][faces]
        for sh in (-1, 0, 1):
            z = T[:, :, 2] + sh * L[2]
            s = np.sign(z - z0)
            cross = (s.min(axis=1) < 0) & (s.max(axis=1) > 0)
            if not cross.any():
                continue
            pts = []
            TT, zz = T[cross], z[cross]
            for (i, j) in ((0, 1), (1, 2), (2, 0)):
                zi, zj = zz[:, i], zz[:, j]
                ok = (zi - z0) * (zj - z0) < 0
                w = np.where(ok, (z0 - zi) / np.where(ok, zj - zi, 1.0), np.nan)
                p = TT[:, i, :2] + w[:, None] * (TT[:, j, :2] - TT[:, i, :2])
                pts.append(np.where(ok[:, None], p, np.nan))
            P = np.stack(pts, axis=1)                  # (m, 3, 2): two valid entries per face
            valid = ~np.isnan(P[:, :, 0])
            seg = np.array([P[r][valid[r]][:2] for r in range(len(P)) if valid[r].sum() >= 2])
            if len(seg):
                segs.append(seg)
                owner.append(np.full(len(seg), c))
    if not segs:
        return np.zeros((0, 2, 2)), np.zeros(0, np.int64)
    S = np.concatenate(segs)
    # wrap by segment midpoint
    mid = S.mean(axis=1)
    S = S - (np.floor(mid / L[:2]) * L[:2])[:, None, :]
    return S, np.concatenate(owner)
