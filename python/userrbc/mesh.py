"""Closed triangulated cell meshes: sphere and Evans–Fung biconcave RBC.

Everything here is deterministic: the same ``nv`` (and options) gives the same vertices and faces, bit for bit,
with the same numpy/scipy versions on any x86-64 CPU.  No random numbers are used.  The relaxation amplifies
last-bit differences of its steps (to about 1e-6 µm in the final vertex positions, enough to change the written
templates), so the construction uses only operations whose results do not depend on the SIMD code numpy picks for
the CPU: elementwise + − × ÷ and sqrt (exactly rounded), integer powers as products, transcendental functions from
Python's ``math`` (glibc) instead of numpy's vectorised ones (SVML on AVX-512 machines), and sums with
``math.fsum`` (exactly rounded, independent of the reduction order).

Construction (``sphere_mesh``, ``rbc_mesh``, ``cell_mesh``):

1. ``nv`` points on the unit sphere from the Fibonacci (golden-angle) spiral.
2. Deterministic relaxation with a short-ranged soft repulsion, a fixed number of gradient-descent iterations and a
   fixed step schedule.  The repulsion acts between the *mapped* points (on the final shape), the gradient is pulled
   back to the sphere through the Jacobian of the shape map, so the vertices end up evenly spaced on the final
   surface (for the sphere the map is the identity).  A short-ranged repulsion is used instead of a Coulomb one
   because on a flat disc-like shape long-ranged charges crowd at the rim.
3. Triangulation: convex hull of the sphere points (``scipy.spatial.ConvexHull``), every face oriented
   counter-clockwise seen from outside.
4. The points are mapped to the target shape; edges are flipped (Delaunay criterion measured on the mapped surface,
   fixed sweep order) so that the triangles are well shaped on the final surface too.
5. Uniform scaling to the requested total area (default A0 = 133 µm²).

Evans & Fung (1972) biconcave shape, seed/SPEC §1::

    z = ±D0·sqrt(1 − 4ρ²/D0²)·(a0 + a1·ρ²/D0² + a2·ρ⁴/D0⁴),  D0 = 7.82 µm, a0 = 0.0518, a1 = 2.0026, a2 = −4.491

A unit-sphere point (x, y, z) is mapped to X = (D0/2)·x, Y = (D0/2)·y, i.e. ρ = (D0/2)·sqrt(x² + y²), and since
sqrt(1 − 4ρ²/D0²) = sqrt(1 − x² − y²) = |z| the height is Z = D0·z·(a0 + a1·s + a2·s²) with s = (x² + y²)/4, which
carries the sign of z and is smooth across the rim.

Geometry helpers take ``(vertices, faces)`` arrays: vertices float (nv, 3), faces int (nf, 3), 0-based, each face
(i, j, k) counter-clockwise seen from outside, i.e. (x_j − x_i) × (x_k − x_i) points outward.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "D0_EVANS_FUNG", "A_EVANS_FUNG", "A0_RBC", "MeshError", "Mesh",
    "fibonacci_sphere", "evans_fung_map", "sphere_mesh", "rbc_mesh", "cell_mesh", "SHAPES",
    "edges", "dihedrals", "face_areas", "face_normals", "edge_lengths", "area", "volume", "reduced_volume",
    "euler_characteristic", "check_closed", "check_orientation", "check_mesh", "is_closed",
    "is_consistently_oriented", "spontaneous_angle", "expected_edge_length", "evans_fung_continuum",
    "oblate_reference",
]

#: Evans–Fung parameters (Evans & Fung 1972, as in Fedosov 2010): diameter in µm and shape coefficients.
D0_EVANS_FUNG = 7.82
A_EVANS_FUNG = (0.0518, 2.0026, -4.491)
#: Healthy RBC membrane area in µm² (seed, SPEC §1).
A0_RBC = 133.0

#: Relaxation schedule (part of the determinism contract: changing these changes every template).
RELAX_ITERATIONS = 400
RELAX_CUTOFF = 3.0        # repulsion range in units of the expected edge length
RELAX_POWER = 4           # Riesz exponent s of the repulsion (l/r)^s
RELAX_STEP0 = 0.08        # largest allowed displacement per step at the start, in expected edge lengths
RELAX_STEP1 = 0.005       # ... and at the end (geometric decrease in between)
FLIP_SWEEPS = 50


class MeshError(ValueError):
    """Bad mesh input (too few vertices, unknown shape, open or inconsistently oriented surface)."""


# ----------------------------------------------------------------------------------------------------------------
# topology and geometry of a closed triangulated surface
# ----------------------------------------------------------------------------------------------------------------
def _as_faces(faces) -> np.ndarray:
    f = np.asarray(faces, dtype=np.int64)
    if f.ndim != 2 or f.shape[1] != 3:
        raise MeshError(f"faces must be an (nf, 3) integer array, got shape {f.shape}")
    return f


def edges(faces) -> np.ndarray:
    """Unique undirected edges (ne, 2), each row sorted (i < j), rows sorted lexicographically."""
    f = _as_faces(faces)
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    e.sort(axis=1)
    return np.unique(e, axis=0)


def _directed_edge_face(faces) -> dict:
    """Map directed edge (a, b) -> index of the face in which a→b appears in its cyclic order."""
    f = _as_faces(faces)
    out = {}
    for fi, (i, j, k) in enumerate(f.tolist()):
        for a, b in ((i, j), (j, k), (k, i)):
            if (a, b) in out:
                raise MeshError(f"directed edge {a}->{b} appears in faces {out[(a, b)]} and {fi}: "
                                "faces are not consistently oriented (or the surface is not a manifold)")
            out[(a, b)] = fi
    return out


def dihedrals(faces) -> np.ndarray:
    """One quadruple (i1, i2, i3, i4) per edge, in the order of :func:`edges`.

    The shared edge is i2–i3 with (i2, i3) = the sorted edge (i2 < i3); face F1 = (i1, i2, i3) and face
    F2 = (i4, i3, i2) are both faces of the mesh with their counter-clockwise (outward) orientation (up to cyclic
    rotation).  Requires a closed, consistently oriented surface.
    """
    f = _as_faces(faces)
    de = _directed_edge_face(f)
    e = edges(f)
    out = np.empty((len(e), 4), dtype=np.int64)
    for n, (a, b) in enumerate(e.tolist()):
        try:
            f1 = de[(a, b)]
            f2 = de[(b, a)]
        except KeyError:
            raise MeshError(f"edge {a}-{b} does not have one face on each side (open surface or "
                            "inconsistent orientation)") from None
        i1 = int(sum(f[f1]) - a - b)
        i4 = int(sum(f[f2]) - a - b)
        out[n] = (i1, a, b, i4)
    return out


def _dot3(a, b) -> np.ndarray:
    """Row-wise dot product of (n, 3) arrays, evaluated in a fixed order (CPU-independent, unlike einsum)."""
    return a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1] + a[:, 2] * b[:, 2]


def _fsum(v) -> float:
    """Exactly rounded sum (math.fsum): the same on every CPU, whatever reduction order numpy would use."""
    return math.fsum(np.asarray(v, dtype=float).ravel().tolist())


def _vmath(f, v) -> np.ndarray:
    """Apply a scalar ``math`` function elementwise (glibc's results, the same on every CPU)."""
    return np.fromiter((f(t) for t in np.asarray(v, dtype=float).ravel().tolist()), dtype=float, count=np.size(v))


def _face_cross(vertices, faces) -> np.ndarray:
    x = np.asarray(vertices, dtype=float)
    f = _as_faces(faces)
    return np.cross(x[f[:, 1]] - x[f[:, 0]], x[f[:, 2]] - x[f[:, 0]])


def face_areas(vertices, faces) -> np.ndarray:
    """Area of each face."""
    c = _face_cross(vertices, faces)
    return 0.5 * np.sqrt(_dot3(c, c))


def face_normals(vertices, faces) -> np.ndarray:
    """Unit normal of each face, (x_j − x_i) × (x_k − x_i) normalised (outward for a correctly oriented mesh)."""
    c = _face_cross(vertices, faces)
    return c / np.sqrt(_dot3(c, c))[:, None]


def edge_lengths(vertices, faces_or_edges) -> np.ndarray:
    """Length of each edge.  Pass faces (nf, 3) to get lengths in the order of :func:`edges`, or edges (ne, 2)."""
    x = np.asarray(vertices, dtype=float)
    a = np.asarray(faces_or_edges, dtype=np.int64)
    e = edges(a) if a.shape[1] == 3 else a
    d = x[e[:, 1]] - x[e[:, 0]]
    return np.sqrt(_dot3(d, d))


def area(vertices, faces) -> float:
    """Total surface area."""
    return _fsum(face_areas(vertices, faces))


def volume(vertices, faces) -> float:
    """Enclosed volume by the divergence theorem, V = Σ_faces x_i·(x_j × x_k)/6 (positive for outward faces)."""
    x = np.asarray(vertices, dtype=float)
    f = _as_faces(faces)
    return _fsum(_dot3(x[f[:, 0]], np.cross(x[f[:, 1]], x[f[:, 2]]))) / 6.0


def reduced_volume(a: float, v: float) -> float:
    """V* = 6V/(π D_r³) with D_r = sqrt(A/π) (seed): 1 for a sphere, ≈ 0.64 for a healthy RBC."""
    dr = math.sqrt(a / math.pi)
    return 6.0 * v / (math.pi * dr ** 3)


def euler_characteristic(faces, nv: int | None = None) -> int:
    """V − E + F (2 for a closed surface of genus 0).  ``nv`` defaults to the number of distinct vertices used."""
    f = _as_faces(faces)
    if nv is None:
        nv = len(np.unique(f))
    return int(nv - len(edges(f)) + len(f))


def check_closed(faces, nv: int | None = None) -> None:
    """Raise :class:`MeshError` unless every edge is shared by exactly two faces, every vertex is used, every
    vertex's faces form one fan (manifold) and the Euler characteristic is 2."""
    f = _as_faces(faces)
    if nv is None:
        nv = int(f.max()) + 1
    if f.min() < 0 or f.max() >= nv:
        raise MeshError(f"face vertex index out of range 0..{nv - 1}")
    if np.any((f[:, 0] == f[:, 1]) | (f[:, 1] == f[:, 2]) | (f[:, 2] == f[:, 0])):
        raise MeshError("degenerate face with a repeated vertex")
    used = np.zeros(nv, dtype=bool)
    used[f.ravel()] = True
    if not used.all():
        raise MeshError(f"{int((~used).sum())} vertices belong to no face (first: {int(np.argmin(used))})")
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    e.sort(axis=1)
    ue, cnt = np.unique(e, axis=0, return_counts=True)
    bad = np.nonzero(cnt != 2)[0]
    if len(bad):
        a, b = ue[bad[0]]
        raise MeshError(f"surface is not closed: edge {a}-{b} belongs to {cnt[bad[0]]} faces "
                        f"({len(bad)} such edges)")
    # vertex manifoldness: the faces around each vertex form a single cycle
    nbr: list[dict] = [dict() for _ in range(nv)]
    for i, j, k in f.tolist():
        for a, b, c in ((i, j, k), (j, k, i), (k, i, j)):
            nbr[a][b] = c          # around a, going b -> c
    for v in range(nv):
        ring = nbr[v]
        start = next(iter(ring))
        cur, steps = start, 0
        while True:
            cur = ring.get(cur)
            steps += 1
            if cur is None or steps > len(ring):
                raise MeshError(f"vertex {v} is not a manifold vertex (its faces do not form one fan)")
            if cur == start:
                break
        if steps != len(ring):
            raise MeshError(f"vertex {v} is not a manifold vertex (its faces form more than one fan)")
    chi = nv - len(ue) + len(f)
    if chi != 2:
        raise MeshError(f"Euler characteristic V - E + F = {chi}, expected 2 for a closed cell surface")


def check_orientation(vertices, faces) -> None:
    """Raise :class:`MeshError` unless every directed edge occurs exactly once (consistent orientation) and the
    signed volume is positive (faces counter-clockwise seen from outside)."""
    f = _as_faces(faces)
    de = _directed_edge_face(f)
    for (a, b) in de:
        if (b, a) not in de:
            raise MeshError(f"edge {a}-{b} has no opposite half-edge: inconsistent orientation or open surface")
    v = volume(vertices, f)
    if not v > 0:
        raise MeshError(f"signed volume {v:g} <= 0: faces are oriented inward (clockwise seen from outside)")


def is_closed(faces, nv: int | None = None) -> bool:
    try:
        check_closed(faces, nv)
    except MeshError:
        return False
    return True


def is_consistently_oriented(vertices, faces) -> bool:
    try:
        check_orientation(vertices, faces)
    except MeshError:
        return False
    return True


def check_mesh(vertices, faces) -> None:
    """Closed genus-0 manifold, consistently and outward oriented."""
    check_closed(faces, len(vertices))
    check_orientation(vertices, faces)


def spontaneous_angle(nv: int) -> float:
    """θ0 in radians for a sphere-like mesh with ``nv`` vertices, SPEC §1 / Fedosov 2010:
    cos θ0 = (√3(Nv−2) − 5π)/(√3(Nv−2) − 3π)."""
    nv = int(nv)
    if nv < 4:
        raise MeshError(f"nv = {nv}: a closed triangulated surface needs at least 4 vertices")
    s = math.sqrt(3.0) * (nv - 2)
    c = (s - 5.0 * math.pi) / (s - 3.0 * math.pi)
    if not -1.0 <= c <= 1.0:
        raise MeshError(f"nv = {nv}: the spontaneous-angle formula is undefined (cos θ0 = {c:g}); use nv >= 12")
    return math.acos(c)


def expected_edge_length(total_area: float, nv: int) -> float:
    """Edge of an equilateral triangulation with 2nv − 4 faces covering ``total_area``."""
    return math.sqrt(4.0 * total_area / (math.sqrt(3.0) * (2 * nv - 4)))


# ----------------------------------------------------------------------------------------------------------------
# construction
# ----------------------------------------------------------------------------------------------------------------
def fibonacci_sphere(nv: int) -> np.ndarray:
    """``nv`` points on the unit sphere on the golden-angle spiral (z from ≈+1 to ≈−1)."""
    i = np.arange(nv, dtype=float)
    z = 1.0 - (2.0 * i + 1.0) / nv
    r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    phi = i * (math.pi * (3.0 - math.sqrt(5.0)))
    return np.column_stack([r * _vmath(math.cos, phi), r * _vmath(math.sin, phi), z])


def evans_fung_map(u: np.ndarray, d0: float = D0_EVANS_FUNG, coeffs=A_EVANS_FUNG) -> np.ndarray:
    """Map unit-sphere points (n, 3) onto the (unscaled) Evans–Fung surface, see the module docstring."""
    return _evans_fung_jac(np.asarray(u, dtype=float), d0, coeffs)[0]


def _evans_fung_jac(u, d0=D0_EVANS_FUNG, coeffs=A_EVANS_FUNG):
    """Mapped points X (n, 3) and Jacobian J (n, 3, 3), J[n, a, b] = dX_a/du_b (map extended off the sphere)."""
    a0, a1, a2 = coeffs
    x, y, z = u[:, 0], u[:, 1], u[:, 2]
    s = 0.25 * (x * x + y * y)
    g = a0 + a1 * s + a2 * s * s
    dg = a1 + 2.0 * a2 * s
    half = 0.5 * d0
    X = np.column_stack([half * x, half * y, d0 * z * g])
    J = np.zeros((len(u), 3, 3))
    J[:, 0, 0] = half
    J[:, 1, 1] = half
    J[:, 2, 0] = d0 * z * dg * 0.5 * x
    J[:, 2, 1] = d0 * z * dg * 0.5 * y
    J[:, 2, 2] = d0 * g
    return X, J


def _sphere_jac(u):
    J = np.broadcast_to(np.eye(3), (len(u), 3, 3)).copy()
    return u.copy(), J


def _relax(u: np.ndarray, mapjac, target_len: float, iterations: int) -> np.ndarray:
    """Gradient descent of a short-ranged Riesz repulsion between mapped points, moving the sphere parameters.

    Pair energy (force-shifted, so energy and force vanish at rc)::

        U(r) = (l/r)^s − (l/rc)^s + s·(l/rc)^s·(r − rc)/rc,   r < rc = RELAX_CUTOFF·l,  s = RELAX_POWER

    with r measured between mapped points and l = ``target_len``.  Minimal Riesz s-energy points with s > 2 are
    asymptotically uniform on a surface (Hardin & Saff 2004) and locally hexagonal.  Each step moves every point
    along the tangent projection of the pulled-back force, scaled so that the largest mapped displacement equals a
    step that decreases geometrically from RELAX_STEP0 to RELAX_STEP1 target lengths."""
    from scipy.spatial import cKDTree

    u = u.copy()
    l = target_len
    rc = RELAX_CUTOFF * l
    sp = RELAX_POWER              # an integer: the power below is a product
    qc = (l / rc) ** (sp + 1)     # a Python float power: glibc's pow, the same on every CPU
    n = len(u)
    for it in range(iterations):
        X, J = mapjac(u)
        pairs = cKDTree(X).query_pairs(rc, output_type="ndarray")
        if len(pairs) == 0:
            break
        pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]     # fixed order, independent of tree internals
        i, j = pairs[:, 0], pairs[:, 1]
        d = X[i] - X[j]
        r = np.sqrt(_dot3(d, d))
        # force on i = -dU/dr * d/r,  -dU/dr = (s/l)[(l/r)^(s+1) - (l/rc)^(s+1)]; the power as a product
        q = l / r
        qp = q.copy()
        for _ in range(sp):
            qp = qp * q
        fmag = (sp / l) * (qp - qc) / r
        fd = d * fmag[:, None]
        F = np.zeros((n, 3))
        for c in range(3):
            F[:, c] = np.bincount(i, weights=fd[:, c], minlength=n) - np.bincount(j, weights=fd[:, c], minlength=n)
        # pull back to sphere parameters: g_u = J^T F, then tangent projection
        gu = np.column_stack([J[:, 0, b] * F[:, 0] + J[:, 1, b] * F[:, 1] + J[:, 2, b] * F[:, 2] for b in range(3)])
        gu -= _dot3(gu, u)[:, None] * u
        # mapped displacement of each point for a unit parameter step
        dX = np.column_stack([J[:, a, 0] * gu[:, 0] + J[:, a, 1] * gu[:, 1] + J[:, a, 2] * gu[:, 2] for a in range(3)])
        dmax = float(np.sqrt(np.max(_dot3(dX, dX))))
        if dmax == 0.0:
            break
        frac = it / max(1, iterations - 1)
        step = l * RELAX_STEP0 * (RELAX_STEP1 / RELAX_STEP0) ** frac
        u = u + (step / dmax) * gu
        u /= np.sqrt(_dot3(u, u))[:, None]
    return u


def _hull_faces(u: np.ndarray) -> np.ndarray:
    """Convex-hull triangles of points on the unit sphere, outward oriented, canonical order."""
    from scipy.spatial import ConvexHull

    hull = ConvexHull(u)
    f = np.asarray(hull.simplices, dtype=np.int64)
    if len(np.unique(f)) != len(u):
        raise MeshError(f"convex hull uses {len(np.unique(f))} of {len(u)} points (points too close together)")
    c = np.cross(u[f[:, 1]] - u[f[:, 0]], u[f[:, 2]] - u[f[:, 0]])
    flip = _dot3(c, u[f[:, 0]] + u[f[:, 1]] + u[f[:, 2]]) < 0
    f[flip] = f[flip][:, [0, 2, 1]]
    return _canonical_faces(f)


def _canonical_faces(f: np.ndarray) -> np.ndarray:
    """Rotate each face so its smallest index comes first (keeps orientation), then sort the faces."""
    f = np.asarray(f, dtype=np.int64).copy()
    r = np.argmin(f, axis=1)
    idx = (r[:, None] + np.arange(3)[None, :]) % 3
    f = np.take_along_axis(f, idx, axis=1)
    return f[np.lexsort((f[:, 2], f[:, 1], f[:, 0]))]


def _angle(p, q, r) -> float:
    """Angle at p in triangle (p, q, r)."""
    a = q - p
    b = r - p
    c = math.sqrt(float(a @ a) * float(b @ b))
    return math.acos(max(-1.0, min(1.0, float(a @ b) / c)))


def _delaunay_flips(X: np.ndarray, faces: np.ndarray, sweeps: int = FLIP_SWEEPS) -> np.ndarray:
    """Flip edges whose two opposite angles sum to more than π (+1e-9) on the mapped surface.

    Sweeps over the edges in sorted order until no flip happens (at most ``sweeps`` sweeps).  A flip is refused if
    the new edge already exists or an end vertex would drop below degree 4, or if the two new faces would fold over
    (their normals not within 90° of each other)."""
    faces = [tuple(f) for f in faces.tolist()]
    for _ in range(sweeps):
        de = {}
        for fi, (i, j, k) in enumerate(faces):
            de[(i, j)] = fi
            de[(j, k)] = fi
            de[(k, i)] = fi
        deg = np.zeros(len(X), dtype=np.int64)
        for (a, b) in de:
            deg[a] += 1
        nflip = 0
        for (a, b) in sorted(k for k in de if k[0] < k[1]):
            f1, f2 = de.get((a, b)), de.get((b, a))
            if f1 is None or f2 is None:
                continue
            t1, t2 = faces[f1], faces[f2]
            # the faces may already have been changed in this sweep; require both still contain the edge
            if not ({a, b} <= set(t1) and {a, b} <= set(t2)) or f1 == f2:
                continue
            c = sum(t1) - a - b
            d = sum(t2) - a - b
            if (c, d) in de or (d, c) in de or c == d:
                continue
            if deg[a] <= 4 or deg[b] <= 4:
                continue
            alpha = _angle(X[c], X[a], X[b])
            beta = _angle(X[d], X[a], X[b])
            if alpha + beta <= math.pi + 1e-9:
                continue
            # F1 = (a, b, c) (a→b), F2 = (b, a, d); new faces (a, d, c) and (d, b, c)
            n1 = np.cross(X[d] - X[a], X[c] - X[a])
            n2 = np.cross(X[b] - X[d], X[c] - X[d])
            if float(n1 @ n2) <= 0.0:
                continue
            faces[f1] = (a, d, c)
            faces[f2] = (d, b, c)
            for (p, q) in ((a, b), (b, a)):
                de.pop((p, q), None)
            for fi in (f1, f2):
                i, j, k = faces[fi]
                de[(i, j)] = fi
                de[(j, k)] = fi
                de[(k, i)] = fi
            deg[a] -= 1
            deg[b] -= 1
            deg[c] += 1
            deg[d] += 1
            nflip += 1
        if nflip == 0:
            break
    return _canonical_faces(np.array(faces, dtype=np.int64))


@dataclass
class Mesh:
    """A closed, outward-oriented triangulated cell surface."""
    vertices: np.ndarray
    faces: np.ndarray
    shape: str = "sphere"
    info: dict = field(default_factory=dict)

    @property
    def nv(self) -> int:
        return len(self.vertices)

    @property
    def edges(self) -> np.ndarray:
        return edges(self.faces)

    @property
    def dihedrals(self) -> np.ndarray:
        return dihedrals(self.faces)

    def face_areas(self) -> np.ndarray:
        return face_areas(self.vertices, self.faces)

    def edge_lengths(self) -> np.ndarray:
        return edge_lengths(self.vertices, self.faces)

    def area(self) -> float:
        return area(self.vertices, self.faces)

    def volume(self) -> float:
        return volume(self.vertices, self.faces)

    def reduced_volume(self) -> float:
        return reduced_volume(self.area(), self.volume())

    def euler_characteristic(self) -> int:
        return euler_characteristic(self.faces, self.nv)

    def check(self) -> None:
        check_mesh(self.vertices, self.faces)

    def theta0(self) -> float:
        return spontaneous_angle(self.nv)


SHAPES = ("rbc", "sphere")


def cell_mesh(shape: str, nv: int, total_area: float = A0_RBC, iterations: int = RELAX_ITERATIONS) -> Mesh:
    """Closed triangulated surface with exactly ``nv`` vertices, ``shape`` 'rbc' (Evans–Fung biconcave) or
    'sphere', uniformly scaled to ``total_area`` (µm²), centred at the origin, symmetry axis z (for the RBC)."""
    if shape not in SHAPES:
        raise MeshError(f"unknown shape '{shape}': choose one of {', '.join(SHAPES)}")
    try:
        nv_int = int(nv)
    except (TypeError, ValueError):
        raise MeshError(f"nv must be an integer, got {nv!r}") from None
    if nv_int != nv or nv_int < 4:
        raise MeshError(f"nv = {nv}: a closed triangulated surface needs an integer number of vertices, at least 4")
    nv = nv_int
    if not (total_area > 0 and math.isfinite(total_area)):
        raise MeshError(f"area must be positive and finite, got {total_area}")
    if shape == "rbc":
        mapjac = _evans_fung_jac
        raw_area = _evans_fung_area()
    else:
        mapjac = _sphere_jac
        raw_area = 4.0 * math.pi
    u = fibonacci_sphere(nv)
    if nv >= 8:
        u = _relax(u, mapjac, expected_edge_length(raw_area, nv), iterations)
    faces = _hull_faces(u)
    X, _ = mapjac(u)
    if shape != "sphere":
        faces = _delaunay_flips(X, faces)
    a = area(X, faces)
    X = X * math.sqrt(total_area / a)
    # one more exact rescale so the area is total_area to round-off
    X = X * math.sqrt(total_area / area(X, faces))
    check_mesh(X, faces)
    return Mesh(vertices=X, faces=faces, shape=shape,
                info={"relax_iterations": iterations if nv >= 8 else 0, "scale": math.sqrt(total_area / a),
                      "sphere_points": u})


def rbc_mesh(nv: int = 500, total_area: float = A0_RBC, **kw) -> Mesh:
    """Evans–Fung biconcave RBC with ``nv`` vertices and area ``total_area`` (µm²)."""
    return cell_mesh("rbc", nv, total_area, **kw)


def sphere_mesh(nv: int = 500, total_area: float = A0_RBC, **kw) -> Mesh:
    """Sphere with ``nv`` vertices and area ``total_area`` (µm²)."""
    return cell_mesh("sphere", nv, total_area, **kw)


def oblate_reference(mesh: Mesh, reduced_volume_target: float) -> tuple:
    """Stress-free reference vertices for ``mesh``: an oblate spheroid (symmetry axis z) with the reduced volume
    ``reduced_volume_target`` (of the triangulated surface) and the same area as ``mesh``, every vertex placed
    at the image of the same unit-sphere point as in ``mesh`` (a material point keeps its sphere coordinates,
    which both the Evans–Fung map and the spheroid map X = (x, y, q·z) preserve in the plane).

    This is the stress-free state of the cytoskeleton inferred from single-cell experiments by Amoudruz et al.
    (2023: reduced volume ≈ 0.95), as opposed to the seed's assumption that the biconcave shape itself is
    stress-free.  Returns (vertices, aspect ratio q = c/a of the spheroid)."""
    u = mesh.info.get("sphere_points")
    if u is None:
        raise MeshError("oblate_reference needs a mesh from cell_mesh (its unit-sphere points)")
    try:
        v = float(reduced_volume_target)
    except (TypeError, ValueError):
        raise MeshError(f"stress-free reduced volume must be a number, got {reduced_volume_target!r}") from None
    faces = mesh.faces

    def shape(q):
        return np.column_stack([u[:, 0], u[:, 1], q * u[:, 2]])

    def rv(q):
        Y = shape(q)
        return reduced_volume(area(Y, faces), volume(Y, faces))

    qmin = 0.02
    vmin, vmax = rv(qmin), rv(1.0)
    if not (vmin < v <= vmax):
        raise MeshError(f"stress-free reduced volume {v} is out of reach of an oblate spheroid with this mesh: "
                        f"choose a value in ({vmin:.4g}, {vmax:.6g}] (1 would be a perfect sphere)")
    if v == vmax:
        q = 1.0
    else:
        from scipy.optimize import brentq
        q = brentq(lambda t: rv(t) - v, qmin, 1.0, xtol=1e-14, rtol=4 * np.finfo(float).eps, maxiter=200)
    Y = shape(q)
    target = area(mesh.vertices, faces)
    Y = Y * math.sqrt(target / area(Y, faces))
    Y = Y * math.sqrt(target / area(Y, faces))
    check_mesh(Y, faces)
    return Y, q


_EF_AREA = None


def _trapezoid(y, x) -> float:
    return _fsum(0.5 * (y[1:] + y[:-1]) * np.diff(x))


def _evans_fung_area() -> float:
    """Continuum area of the unscaled Evans–Fung surface (µm²), by quadrature of the surface of revolution."""
    global _EF_AREA
    if _EF_AREA is None:
        # parametrise by the polar angle t of the unit sphere: rho = (D0/2) sin t, Z = D0 cos t g(sin² t / 4)
        t = np.linspace(0.0, math.pi, 200001)
        a0, a1, a2 = A_EVANS_FUNG
        sin_t, cos_t = _vmath(math.sin, t), _vmath(math.cos, t)
        s = 0.25 * sin_t * sin_t
        rho = 0.5 * D0_EVANS_FUNG * sin_t
        Z = D0_EVANS_FUNG * cos_t * (a0 + a1 * s + a2 * s * s)
        dr = np.gradient(rho, t)
        dz = np.gradient(Z, t)
        integrand = 2.0 * math.pi * rho * np.sqrt(dr * dr + dz * dz)
        _EF_AREA = _trapezoid(integrand, t)
    return _EF_AREA


def evans_fung_continuum() -> dict:
    """Area and volume of the continuum (unscaled) Evans–Fung surface, µm² and µm³."""
    t = np.linspace(0.0, math.pi, 200001)
    a0, a1, a2 = A_EVANS_FUNG
    sin_t, cos_t = _vmath(math.sin, t), _vmath(math.cos, t)
    s = 0.25 * sin_t * sin_t
    rho = 0.5 * D0_EVANS_FUNG * sin_t
    Z = D0_EVANS_FUNG * cos_t * (a0 + a1 * s + a2 * s * s)
    dz = np.gradient(Z, t)
    vol = -_trapezoid(math.pi * rho * rho * dz, t)
    return {"area": _evans_fung_area(), "volume": vol}
