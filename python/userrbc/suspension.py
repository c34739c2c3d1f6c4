"""Suspension builder: cells at hematocrit φ in a periodic box, plus SDPD fluid, as a LAMMPS data file and the
variables of the suspension deck (examples/sweep/in.suspension).

``python -m userrbc suspension --box 25 --phi 0.35 --cell rbc --fluid-density 3 --eps 2.5 -o runs/s035``
writes ``runs/s035/data.suspension``, ``runs/s035/case.vars`` (the deck's variables for this suspension) and
``runs/s035/suspension.json`` (what was built, the packing statistics and the overlap check).  Method and conventions: doc/suspension.md.

Packing (rigid-body growth, done in Python)
    1. N = round(φ·L³/V_cell) copies of the template (V_cell = the template mesh's own volume), each with a
       uniformly random orientation (Haar measure on SO(3), seeded), are shrunk about their centroid by a factor
       s0 chosen so that their bounding spheres (plus half the gap) fill at most 25 % of the box, and placed by
       random sequential addition of those spheres (periodic).
    2. Growth: the scale s rises in steps (0.02 at first, adapted to how hard the relaxation was).  After each
       step the cells are relaxed as rigid bodies (translation + rotation, no deformation) until no two vertices
       of different cells are closer than the gap g (default 0.6 µm = the adhesion σ, so that the first LAMMPS
       step sees no repulsive LJ pair).  The relaxation minimises a soft harmonic repulsion
       U = ½k·Σ (g + margin − r)² over inter-cell vertex pairs closer than g + margin (periodic cKDTree), by a
       per-body Gauss–Newton step: each body solves its 6×6 contact system K·Δq = Σ J_cᵀ δ_c with
       J_c = [n_c, r_c × n_c] (translation, rotation about the centroid), as if its neighbours stayed put, and
       moves by half of that (both bodies of a contact move), capped at 0.1 µm per vertex.
    3. If the growth step cannot be relaxed within the iteration budget, the step is halved; below 1e-4 the
       packing is jammed and the builder stops with an error giving the φ reached (``--allow-partial`` writes the
       jammed state at the φ reached instead).
    4. At s = 1 the result is checked exactly (:func:`userrbc.gel.geometry.find_overlaps`): no vertex of any cell
       inside another cell's closed surface (winding number) and no edge of a cell crossing a face of another
       (Möller–Trumbore), with periodic images.  The check's numbers go into suspension.json.

    Growing the cells as rigid bodies keeps every cell in its stress-free template shape, so the LAMMPS run
    starts without elastic stresses and without a separate growth pre-run.  Orientations change during the
    relaxation; the nematic order parameter of the cell axes is reported (0 for isotropic, ~N^-1/2 noise).

Fluid
    SDPD particles on a simple cubic lattice of spacing n_f^(−1/3) (n_f = ``--fluid-density`` per µm³), with an
    optional random jitter, keeping only the points outside every cell (exact inside/outside from the closed
    surfaces, :func:`userrbc.gel.geometry.depth_on_lines`) and farther than ``--fluid-gap`` from every membrane
    vertex.  ``--cytosol`` also keeps the points inside the cells, as atom type 3.

Data file (atom_style molecular)
    Atom type 1 = membrane vertices, 2 = plasma (SDPD) particles, 3 = cytosol particles (with ``--cytosol``).
    Cell m (1-based) has molecule ID m and atom IDs (m−1)·Nv + 1 … m·Nv in template vertex order; the fluid has
    molecule ID 0 and the IDs after the cells.  Bonds, angles and dihedrals are the template's, with the
    template's per-edge / per-face types (stress-free mode: bond type = edge index + 1, angle type = face
    index + 1).  Positions are wrapped into the box with image flags such that every cell is contiguous when
    unwrapped (x + ix·L).  Masses: 1 for every type in the data file (simulation units, inertia not matched; see
    doc/templates.md); the suspension deck sets the fluid types to the mass of potentials/sdpd_params.in (0.1).
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from .argtypes import json_clean, nonempty_str, nonneg_float, nonneg_int, open_fraction, positive_float, positive_int
from .paths import data_root
from .gel import geometry as G

__all__ = ["CELL_KINDS", "CellTemplate", "load_template", "Suspension", "pack_cells", "place_fluid",
           "build_suspension", "refill_suspension", "write_data", "write_vars", "fibrinogen_to_eps",
           "detachment_force_pN", "random_rotations",
           "nematic_order", "register_cli", "PackingError"]

ROOT = data_root()   # checkout, installed share/user-rbc or $USER_RBC_ROOT (userrbc.paths)
POTENTIALS = os.path.join(ROOT, "potentials")

#: cell kinds: (template stem, parameter file) in potentials/
CELL_KINDS = {
    "rbc": ("rbc_500", "rbc_params.in"),
    "rigid": ("rbc_500", "rbc_params_rigid.in"),
    "sphere": ("sphere_500", "rbc_params.in"),
}


class PackingError(ValueError):
    """The requested hematocrit could not be reached without overlaps."""


# ----------------------------------------------------------------------------------------------------------------
# templates
# ----------------------------------------------------------------------------------------------------------------
@dataclass
class CellTemplate:
    """One cell template: vertices (centred on their centroid, µm), faces (0-based), and the LAMMPS topology."""
    stem: str
    path: str
    vertices: np.ndarray
    faces: np.ndarray
    bonds: np.ndarray          # (nb, 3): type, i, j (1-based atom IDs in the molecule)
    angles: np.ndarray         # (na, 4): type, i, j, k
    dihedrals: np.ndarray      # (nd, 5): type, i1, i2, i3, i4
    meta: dict = field(default_factory=dict)

    @property
    def nv(self) -> int:
        return len(self.vertices)

    @property
    def volume(self) -> float:
        from .mesh import volume
        return volume(self.vertices, self.faces)

    @property
    def area(self) -> float:
        from .mesh import area
        return area(self.vertices, self.faces)

    @property
    def bounding_radius(self) -> float:
        return float(np.sqrt(np.max(np.sum(self.vertices ** 2, axis=1))))

    @property
    def n_bond_types(self) -> int:
        return int(self.bonds[:, 0].max())

    @property
    def n_angle_types(self) -> int:
        return int(self.angles[:, 0].max())

    @property
    def n_dihedral_types(self) -> int:
        return int(self.dihedrals[:, 0].max())


def load_template(stem_or_path: str) -> CellTemplate:
    """Read ``potentials/<stem>.mol`` (or a given .mol path) and its JSON metadata."""
    from .templates import read_molecule

    p = stem_or_path
    if not p.endswith(".mol"):
        p = p + ".mol"
    if not os.path.exists(p):
        alt = os.path.join(POTENTIALS, os.path.basename(p))
        if os.path.exists(alt):
            p = alt
        else:
            raise ValueError(f"cell template {stem_or_path}: no such molecule file ({p})")
    mol = read_molecule(p)
    for key in ("coords", "angles", "bonds", "dihedrals"):
        if key not in mol:
            raise ValueError(f"{p}: molecule file has no {key.capitalize()} section")
    x = mol["coords"]
    faces = mol["angles"][:, 2:5] - 1
    from . import mesh as M
    M.check_mesh(x, faces)
    # centre on the volume centroid (the rotation centre of the packing)
    x = x - _volume_centroid(x, faces)
    meta = {}
    js = p[:-4] + ".json"
    if os.path.exists(js):
        with open(js) as fh:
            meta = json.load(fh)
    return CellTemplate(stem=os.path.basename(p)[:-4], path=os.path.abspath(p), vertices=x, faces=faces,
                        bonds=mol["bonds"][:, 1:4], angles=mol["angles"][:, 1:5], dihedrals=mol["dihedrals"][:, 1:6],
                        meta=meta)


def _volume_centroid(x, f):
    T = x[f]
    v = np.einsum("ij,ij->i", T[:, 0], np.cross(T[:, 1], T[:, 2])) / 6.0
    c = T.sum(axis=1) / 4.0
    return (v[:, None] * c).sum(axis=0) / v.sum()


# ----------------------------------------------------------------------------------------------------------------
# rotations
# ----------------------------------------------------------------------------------------------------------------
def random_rotations(n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` rotation matrices uniformly distributed on SO(3) (unit quaternions from 4 normal deviates)."""
    q = rng.standard_normal((n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return _quat_to_matrix(q)


def _quat_to_matrix(q):
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    R = np.empty((len(q), 3, 3))
    R[:, 0, 0] = 1 - 2 * (y * y + z * z)
    R[:, 0, 1] = 2 * (x * y - z * w)
    R[:, 0, 2] = 2 * (x * z + y * w)
    R[:, 1, 0] = 2 * (x * y + z * w)
    R[:, 1, 1] = 1 - 2 * (x * x + z * z)
    R[:, 1, 2] = 2 * (y * z - x * w)
    R[:, 2, 0] = 2 * (x * z - y * w)
    R[:, 2, 1] = 2 * (y * z + x * w)
    R[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def _rotvec_to_matrix(w):
    """Rodrigues: rotation matrices for rotation vectors w (n, 3)."""
    th = np.linalg.norm(w, axis=1)
    small = th < 1e-12
    k = w / np.where(small, 1.0, th)[:, None]
    K = np.zeros((len(w), 3, 3))
    K[:, 0, 1], K[:, 0, 2] = -k[:, 2], k[:, 1]
    K[:, 1, 0], K[:, 1, 2] = k[:, 2], -k[:, 0]
    K[:, 2, 0], K[:, 2, 1] = -k[:, 1], k[:, 0]
    s = np.sin(th)[:, None, None]
    c = (1 - np.cos(th))[:, None, None]
    R = np.eye(3)[None] + s * K + c * (K @ K)
    R[small] = np.eye(3)
    return R


def nematic_order(axes) -> float:
    """Largest eigenvalue of Q = <(3 n n − I)/2> over unit vectors ``axes`` (n, 3): 1 aligned, ~0 isotropic."""
    n = np.asarray(axes, float)
    if len(n) == 0:
        return float("nan")
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    Q = 1.5 * np.einsum("ni,nj->ij", n, n) / len(n) - 0.5 * np.eye(3)
    return float(np.linalg.eigvalsh(Q)[-1])


def _orthonormalise(R):
    u, _, vt = np.linalg.svd(R)
    return u @ vt


# ----------------------------------------------------------------------------------------------------------------
# packing
# ----------------------------------------------------------------------------------------------------------------
@dataclass
class Packing:
    centres: np.ndarray        # (n, 3), wrapped into the box
    rotations: np.ndarray      # (n, 3, 3)
    scale: float
    L: np.ndarray
    info: dict


def _rsa_spheres(n, radius, L, rng, max_attempts=200000):
    """Random sequential addition of n spheres of ``radius`` in the periodic box (centres)."""
    pts = np.zeros((0, 3))
    att = 0
    while len(pts) < n:
        att += 1
        if att > max_attempts:
            raise PackingError(f"could not place {n} seed spheres of radius {radius:.3g} um by random "
                               f"sequential addition ({len(pts)} placed)")
        p = rng.random(3) * L
        if len(pts):
            d = G.min_image(pts - p, L)
            if np.min(np.einsum("ij,ij->i", d, d)) < (2 * radius) ** 2:
                continue
        pts = np.vstack([pts, p])
    return pts


def _positions(V0, centres, rot, s):
    """Unwrapped vertex positions (n, nv, 3): c + s·R·v."""
    return centres[:, None, :] + s * np.einsum("nij,vj->nvi", rot, V0)


class _PairList:
    """Verlet list of inter-cell vertex pairs within cutoff + skin (periodic cKDTree), rebuilt when some vertex
    has moved by more than skin/2 since the last build."""

    def __init__(self, L, nv, cutoff, skin):
        self.L, self.nv, self.cutoff, self.skin = L, nv, cutoff, skin
        self.X0 = None
        self.pairs = None
        self.builds = 0

    def _build(self, flat):
        self.pairs = G.intercell_pairs(flat.reshape(-1, self.nv, 3), self.L, self.cutoff + self.skin)
        self.X0 = flat.copy()
        self.builds += 1

    def contacts(self, X):
        """Inter-cell pairs closer than the cutoff: (pairs (m, 2) flat indices, displacement j − i)."""
        flat = X.reshape(-1, 3)
        if self.X0 is None or np.max(np.sum((flat - self.X0) ** 2, axis=1)) > (0.5 * self.skin) ** 2:
            self._build(flat)
        p = self.pairs
        if len(p) == 0:
            return p, np.zeros((0, 3))
        d = G.min_image(flat[p[:, 1]] - flat[p[:, 0]], self.L)
        r2 = np.einsum("ij,ij->i", d, d)
        keep = r2 < self.cutoff ** 2
        return p[keep], d[keep]


def _relax(V0, centres, rot, s, L, gap, margin, max_iter, step_cap, plist):
    """Rigid-body relaxation at scale ``s`` until the minimal inter-cell vertex distance is >= gap.
    Returns (converged, iterations, min distance)."""
    n, nv = len(centres), len(V0)
    cutoff = gap + margin
    dmin = np.inf
    rb = float(np.max(np.linalg.norm(V0, axis=1)))
    for it in range(1, max_iter + 1):
        X = _positions(V0, centres, rot, s)
        p, d = plist.contacts(X)
        if len(p) == 0:
            return True, it, np.inf
        r = np.sqrt(np.einsum("ij,ij->i", d, d))
        dmin = float(r.min())
        if dmin >= gap:
            return True, it, dmin
        nrm = d / r[:, None]
        delta = cutoff - r
        # both ends of every contact: body, arm, unit push direction (away from the other vertex)
        ia, ib = p[:, 0], p[:, 1]
        body = np.concatenate([ia // nv, ib // nv])
        vert = np.concatenate([ia % nv, ib % nv])
        push = np.concatenate([-nrm, nrm])
        dl = np.concatenate([delta, delta])
        arm = s * np.einsum("nij,nj->ni", rot[body], V0[vert])
        J = np.concatenate([push, np.cross(arm, push)], axis=1)          # (m, 6)
        rhs = np.zeros((n, 6))
        for c in range(6):
            rhs[:, c] = np.bincount(body, weights=J[:, c] * dl, minlength=n)
        K = np.zeros((n, 6, 6))
        for a in range(6):
            for b in range(a, 6):
                v = np.bincount(body, weights=J[:, a] * J[:, b], minlength=n)
                K[:, a, b] = v
                K[:, b, a] = v
        tr_t = np.trace(K[:, :3, :3], axis1=1, axis2=2) / 3.0
        tr_r = np.trace(K[:, 3:, 3:], axis1=1, axis2=2) / 3.0
        idx = np.arange(3)
        K[:, idx, idx] += (1e-2 * tr_t + 1e-9)[:, None]
        K[:, idx + 3, idx + 3] += (1e-2 * tr_r + 1e-9)[:, None]
        dq = 0.5 * np.linalg.solve(K, rhs[:, :, None])[:, :, 0]
        dc, w = dq[:, :3], dq[:, 3:]
        mv = np.linalg.norm(dc, axis=1) + np.linalg.norm(w, axis=1) * s * rb
        f = np.minimum(1.0, step_cap / np.maximum(mv, 1e-300))
        centres += dc * f[:, None]
        rot[:] = _rotvec_to_matrix(w * f[:, None]) @ rot
        if it % 50 == 0:
            rot[:] = _orthonormalise(rot)
    return False, max_iter, dmin


def pack_cells(template: CellTemplate, n_cells: int, L, seed: int = 1, gap: float = 0.6, margin: float = 0.05,
               s0: float | None = None, ds0: float = 0.02, max_iter: int = 250, step_cap: float = 0.1,
               allow_partial: bool = False, progress=None, skin: float = 0.4) -> Packing:
    """Place ``n_cells`` rigid copies of ``template`` in the periodic box ``L`` without overlaps: random
    orientations, shrunken start, growth with rigid-body relaxation (module docstring)."""
    L = np.broadcast_to(np.asarray(L, float), (3,)).copy()
    rng = np.random.default_rng(seed)
    V0 = np.asarray(template.vertices, float)
    Rb = template.bounding_radius
    t0 = time.time()
    if n_cells == 0:
        return Packing(np.zeros((0, 3)), np.zeros((0, 3, 3)), 1.0, L, {"iterations": 0, "time_s": 0.0})
    if s0 is None:
        r_seed = (0.25 * float(np.prod(L)) / (n_cells * 4.0 / 3.0 * math.pi)) ** (1.0 / 3.0)
        s0 = min(1.0, max(0.05, (r_seed - 0.5 * gap) / Rb))
    centres = _rsa_spheres(n_cells, s0 * Rb + 0.5 * gap, L, rng)
    plist = _PairList(L, len(V0), gap + margin, skin)
    rot = random_rotations(n_cells, rng)
    s = s0
    ds = ds0
    total = 0
    steps = 0
    ok, it, dmin = _relax(V0, centres, rot, s, L, gap, margin, max_iter * 5, step_cap, plist)
    total += it
    if not ok:
        raise PackingError(f"the shrunken start (scale {s0:.3g}) could not be relaxed; lower the hematocrit")
    while s < 1.0:
        s_try = min(1.0, s + ds)
        ok, it, dmin = _relax(V0, centres, rot, s_try, L, gap, margin, max_iter, step_cap, plist)
        total += it
        steps += 1
        if ok:
            s = s_try
            ds = min(0.05, ds * (1.5 if it < max_iter // 4 else 1.0))
        else:
            ds *= 0.5
            if ds < 1e-4:
                break
        if progress is not None:
            progress(s, total)
    phi_scale = s ** 3
    info = {"scale_start": s0, "scale_final": s, "growth_steps": steps, "iterations": total,
            "time_s": time.time() - t0, "gap_um": gap, "pair_list_builds": plist.builds, "jammed": s < 1.0,
            "phi_fraction_reached": phi_scale}
    if s < 1.0:
        # make sure the returned (jammed) state is the last converged one at scale s
        ok, it, dmin = _relax(V0, centres, rot, s, L, gap, margin, max_iter * 5, step_cap, plist)
        info["iterations"] += it
        if not allow_partial:
            raise PackingError(f"packing jammed at scale {s:.4f} (cells at {100 * phi_scale:.1f} % of their "
                               f"volume) after {total} iterations; lower phi, reduce --gap or enlarge the box")
    centres[:] = centres - np.floor(centres / L) * L
    rot[:] = _orthonormalise(rot)
    return Packing(centres, rot, s, L, info)


# ----------------------------------------------------------------------------------------------------------------
# fluid
# ----------------------------------------------------------------------------------------------------------------
#: minimal fluid-vertex distance (um) of the builders: bounce-back membranes (fix rbc/bounce, the decks' default)
#: keep fluid on its side at any distance, so the fluid fills plasma and cytosol at its full density; the 0.1 um
#: only avoids particles on top of vertices.  The deck's WCA wall (-var wall wca) needs FLUID_GAP_WCA, its sigma.
FLUID_GAP = 0.1
FLUID_GAP_WCA = 0.4


def place_fluid(cells_X, faces, L, density: float, rng, jitter: float = 0.0, gap: float = 0.0,
                cytosol: bool = False):
    """Fluid particle positions on a cubic lattice of spacing density^(-1/3), outside every cell (and, with
    ``cytosol``, also the inside ones, returned separately).  ``cells_X`` (n, nv, 3) unwrapped cell vertices.
    ``jitter`` (fraction of a spacing) displaces the points randomly along x only, so that the inside/outside
    test along the lattice lines stays exact.  Returns (outside positions, inside positions)."""
    from scipy.spatial import cKDTree

    L = np.broadcast_to(np.asarray(L, float), (3,))
    if not density > 0:
        return np.zeros((0, 3)), np.zeros((0, 3))
    a = density ** (-1.0 / 3.0)
    n = np.maximum(1, np.round(L / a)).astype(int)
    sp = L / n
    grid = G.LineGrid(0, 0.5 * sp[1], sp[1], n[1], 0.5 * sp[2], sp[2], n[2])
    xs = (np.arange(n[0]) + 0.5) * sp[0]
    qline = np.repeat(np.arange(grid.n), n[0])
    qx = np.tile(xs, grid.n)
    if jitter > 0:
        qx = qx + (rng.random(len(qx)) - 0.5) * 2 * jitter * sp[0]
    uy, vz = grid.positions()
    P = np.column_stack([qx, uy[qline], vz[qline]])
    if len(cells_X):
        nc, nv, _ = cells_X.shape
        V = cells_X.reshape(-1, 3)
        F = (faces[None, :, :] + (np.arange(nc) * nv)[:, None, None]).reshape(-1, 3)
        ln, t, sg = G.line_crossings(V, F, L, grid)
        depth = G.depth_on_lines(ln, t, sg, grid.n, L[0], qline, qx)
    else:
        depth = np.zeros(len(P), int)
    P = P - np.floor(P / L) * L
    out, ins = P[depth == 0], P[depth > 0]
    if gap > 0 and len(cells_X):
        w = cells_X.reshape(-1, 3)
        w = w - np.floor(w / L) * L
        w = np.where(w >= L, w - L, w)
        tr = cKDTree(w, boxsize=L)
        if len(out):
            d, _ = tr.query(np.where(out >= L, out - L, out), k=1)
            out = out[d >= gap]
        if len(ins):
            d, _ = tr.query(np.where(ins >= L, ins - L, ins), k=1)
            ins = ins[d >= gap]
    return out, (ins if cytosol else np.zeros((0, 3)))


# ----------------------------------------------------------------------------------------------------------------
# fibrinogen -> eps
# ----------------------------------------------------------------------------------------------------------------
#: The seed's detachment calibration (two RBCs pulled apart): (eps kBT, F_detach pN)
DETACHMENT_CALIBRATION = ((2.5, 3.6), (4.4, 6.0))


def detachment_force_pN(eps: float) -> float:
    """F_detach (pN) for adhesion ``eps`` (kBT): the line through the seed's two calibration points
    (3.6 pN at 2.5 kBT, 6 pN at 4.4 kBT), for orientation only (0 at eps = 0)."""
    (e1, f1), (e2, f2) = DETACHMENT_CALIBRATION
    if eps <= 0:
        return 0.0
    return float(f1 + (f2 - f1) * (eps - e1) / (e2 - e1))


def fibrinogen_to_eps(fib_mgdl: float, **overrides) -> float:
    """ε (kBT) at fibrinogen ``fib_mgdl`` (mg/dl), using the shared map of :mod:`userrbc.esr.predict`
    (:class:`~userrbc.esr.predict.FibrinogenEpsilonMap`: Brust et al. 2014 energies, linear in fibrinogen, and
    ε = 5 kBT at 450 mg/dl so that 180–450 mg/dl ↔ 2–5 kBT ↔ F_detach ≈ 2–6 pN).  ``overrides`` are passed to
    the map (``mode``, ``ref_fibrinogen_mgdl``, ``ref_eps_kbt``, ``eps_per_mgdl``)."""
    from .esr.predict import FibrinogenEpsilonMap
    from .esr.errors import ESRError

    try:
        return float(FibrinogenEpsilonMap(**{k: v for k, v in overrides.items() if v is not None}).eps(fib_mgdl))
    except ESRError as e:
        raise ValueError(str(e)) from None


# ----------------------------------------------------------------------------------------------------------------
# the whole suspension
# ----------------------------------------------------------------------------------------------------------------
@dataclass
class Suspension:
    template: CellTemplate
    kind: str
    L: np.ndarray
    packing: Packing
    cells: np.ndarray          # (n, nv, 3) unwrapped vertex positions
    fluid: np.ndarray          # (nf, 3) plasma particle positions (wrapped)
    cytosol: np.ndarray        # (nc, 3) cytosol particle positions (wrapped)
    params: dict
    info: dict

    @property
    def n_cells(self) -> int:
        return len(self.cells)

    @property
    def phi(self) -> float:
        return self.n_cells * self.template.volume / float(np.prod(self.L))


def n_cells_for(phi: float, L, template: CellTemplate) -> int:
    return int(round(phi * float(np.prod(np.broadcast_to(L, (3,)))) / template.volume))


def build_suspension(box=25.0, phi=0.35, kind="rbc", template=None, fluid_density=3.0, eps=0.0, seed=1,
                     gap=0.6, fluid_gap=FLUID_GAP, cytosol=False, check=True, allow_partial=False, jitter=0.0,
                     max_iter=250, progress=None, **extra) -> Suspension:
    """Build a suspension in memory (see the module docstring).  ``box``: edge (µm) or three edges; ``kind``:
    rbc | rigid | sphere (or give ``template``, a molecule-file stem/path)."""
    if kind not in CELL_KINDS:
        raise ValueError(f"unknown cell kind '{kind}': choose one of {', '.join(CELL_KINDS)}")
    L = np.broadcast_to(np.asarray(box, float), (3,)).copy()
    if not np.all(L > 0):
        raise ValueError(f"box edges must be positive, got {box}")
    if not 0.0 <= phi < 0.74:
        raise ValueError(f"hematocrit phi must be in [0, 0.74), got {phi}")
    if fluid_density < 0:
        raise ValueError(f"fluid density must be >= 0 per um^3, got {fluid_density}")
    if gap < 0:
        raise ValueError(f"gap must be >= 0 um, got {gap}")
    tstem = template or os.path.join(POTENTIALS, CELL_KINDS[kind][0])
    T = load_template(tstem)
    if np.min(L) < 2 * T.bounding_radius + gap:
        raise ValueError(f"box edge {np.min(L):g} um is smaller than a cell diameter plus the gap "
                         f"({2 * T.bounding_radius + gap:.3g} um)")
    n = n_cells_for(phi, L, T)
    if n == 0 and phi > 0:
        raise ValueError(f"phi = {phi:g} gives no cell in a {' x '.join(f'{x:g}' for x in L)} um box "
                         f"(one cell is phi = {T.volume / float(np.prod(L)):.3g}): raise phi or the box")
    rng = np.random.default_rng(seed + 7919)
    t0 = time.time()
    pk = pack_cells(T, n, L, seed=seed, gap=gap, allow_partial=allow_partial, max_iter=max_iter,
                    progress=progress)
    X = _positions(T.vertices, pk.centres, pk.rotations, pk.scale)
    t_pack = time.time() - t0
    t1 = time.time()
    fluid, cyt = place_fluid(X, T.faces, L, fluid_density, rng, jitter=jitter, gap=fluid_gap, cytosol=cytosol)
    t_fluid = time.time() - t1
    info = {"n_cells": n, "phi_target": phi, "phi": n * T.volume / float(np.prod(L)) * pk.scale ** 3,
            "cell_volume_um3": T.volume, "cell_area_um2": T.area, "packing": pk.info, "time_pack_s": t_pack,
            "time_fluid_s": t_fluid, "n_fluid": len(fluid), "n_cytosol": len(cyt), "fluid_gap_um": fluid_gap,
            "seed": seed,
            "nematic_order_of_cell_axes": nematic_order(np.einsum("nij,j->ni", pk.rotations, [0, 0, 1.0]))
            if n else float("nan")}
    if check and n:
        t2 = time.time()
        ov = G.find_overlaps(X, T.faces, L)
        ov["time_s"] = time.time() - t2
        ov["min_vertex_distance"] = float(ov["min_vertex_distance"])
        info["overlap_check"] = ov
        if ov["n_vertices_inside"] or ov["n_edge_crossings"]:
            raise PackingError(f"overlap check failed: {ov['n_vertices_inside']} vertices inside other cells, "
                               f"{ov['n_edge_crossings']} edge-face crossings")
    params = {"kind": kind, "template": T.stem, "params_file": CELL_KINDS[kind][1], "eps": float(eps),
              "detachment_force_pN_estimate": detachment_force_pN(float(eps)),
              "fluid_density": fluid_density, "gap": gap, "fluid_gap": fluid_gap}
    params.update(extra)
    return Suspension(T, kind, L, pk, X, fluid, cyt, params, info)


def refill_suspension(dump: str, kind: str = "rbc", template=None, step=None, fluid_density=3.0, eps=0.0,
                      fluid_gap=FLUID_GAP, cytosol=False, jitter=0.0, seed=1, **extra) -> Suspension:
    """A suspension whose cells are those of one frame of a cell dump (``dump``: ``id mol type xu yu zu``, e.g.
    ``dump.cells.0`` of examples/trends/in.gel), deformed as they are there, with fresh fluid placed around (and,
    with ``cytosol``, inside) them: stage 2 of the two-stage protocol (examples/trends/README.md), the fluid
    inserted into a gel formed without it.  ``step``: the frame's time step (default: the last frame).  The box
    is the dump's; the bonded topology is the template's, so the dump must hold whole cells of that template."""
    from .gel import dumps as D

    if kind not in CELL_KINDS:
        raise ValueError(f"unknown cell kind '{kind}': choose one of {', '.join(CELL_KINDS)}")
    if fluid_density < 0:
        raise ValueError(f"fluid density must be >= 0 per um^3, got {fluid_density}")
    T = load_template(template or os.path.join(POTENTIALS, CELL_KINDS[kind][0]))
    frames, F = D.load_cells(dump, T.path, steps=None if step is None else [int(step)])
    fr = frames[-1]
    if F.shape != T.faces.shape or not np.array_equal(F, T.faces):
        raise ValueError(f"{dump}: its cells are not of template {T.stem} (faces differ)")
    X = np.asarray(fr.X, float)
    if X.ndim != 3 or X.shape[1] != T.nv:
        raise ValueError(f"{dump}: step {fr.step} holds no whole cells of {T.nv} vertices")
    L = np.asarray(fr.L, float)
    rng = np.random.default_rng(seed + 7919)
    t1 = time.time()
    fluid, cyt = place_fluid(X, T.faces, L, fluid_density, rng, jitter=jitter, gap=fluid_gap, cytosol=cytosol)
    n = len(X)
    info = {"n_cells": n, "phi_target": float("nan"), "phi": n * T.volume / float(np.prod(L)),
            "cell_volume_um3": T.volume, "cell_area_um2": T.area, "packing": {"from_dump": os.path.abspath(dump),
                                                                            "step": int(fr.step)},
            "time_pack_s": 0.0, "time_fluid_s": time.time() - t1, "n_fluid": len(fluid), "n_cytosol": len(cyt),
            "fluid_gap_um": fluid_gap, "seed": seed, "nematic_order_of_cell_axes": float("nan")}
    params = {"kind": kind, "template": T.stem, "params_file": CELL_KINDS[kind][1], "eps": float(eps),
              "detachment_force_pN_estimate": detachment_force_pN(float(eps)), "fluid_density": fluid_density,
              "gap": float("nan"), "fluid_gap": fluid_gap, "from_dump": os.path.abspath(dump),
              "from_step": int(fr.step)}
    params.update(extra)
    return Suspension(T, kind, L, None, X, fluid, cyt, params, info)


# ----------------------------------------------------------------------------------------------------------------
# writing
# ----------------------------------------------------------------------------------------------------------------
def write_data(susp: Suspension, path: str) -> None:
    """LAMMPS data file, atom_style molecular (module docstring)."""
    T = susp.template
    L = susp.L
    n, nv = susp.n_cells, T.nv
    ntypes = 3 if len(susp.cytosol) else 2
    X = susp.cells.reshape(-1, 3)
    img = np.floor(X / L).astype(np.int64)
    xw = X - img * L
    nf, nc = len(susp.fluid), len(susp.cytosol)
    natoms = n * nv + nf + nc
    nb, na, nd = len(T.bonds), len(T.angles), len(T.dihedrals)
    lines = [f"LAMMPS data file: USER-RBC suspension, {n} {susp.kind} cells ({T.stem}), phi = {susp.phi:.4f}, "
             f"{nf} plasma + {nc} cytosol particles; userrbc suspension", "",
             f"{natoms} atoms", f"{n * nb} bonds", f"{n * na} angles", f"{n * nd} dihedrals", "",
             f"{ntypes} atom types", f"{T.n_bond_types} bond types", f"{T.n_angle_types} angle types",
             f"{T.n_dihedral_types} dihedral types", "",
             f"0 {L[0]:.10g} xlo xhi", f"0 {L[1]:.10g} ylo yhi", f"0 {L[2]:.10g} zlo zhi", "",
             "Masses", ""] + [f"{t} 1" for t in range(1, ntypes + 1)] + ["", "Atoms # molecular", ""]
    out = ["\n".join(lines)]
    mol = np.repeat(np.arange(1, n + 1), nv)
    ids = np.arange(1, n * nv + 1)
    body = [f"{i} {m} 1 {p[0]:.8f} {p[1]:.8f} {p[2]:.8f} {q[0]} {q[1]} {q[2]}"
            for i, m, p, q in zip(ids.tolist(), mol.tolist(), xw.tolist(), img.tolist())]
    k = n * nv
    for typ, P in ((2, susp.fluid), (3, susp.cytosol)):
        body += [f"{k + i + 1} 0 {typ} {p[0]:.8f} {p[1]:.8f} {p[2]:.8f} 0 0 0" for i, p in enumerate(P.tolist())]
        k += len(P)
    out.append("\n".join(body))
    off = (np.arange(n) * nv)[:, None]

    def section(name, arr, nidx):
        typ = np.tile(arr[:, 0], n)
        atoms = (arr[None, :, 1:1 + nidx] + off[:, :, None]).reshape(-1, nidx)
        rows = np.column_stack([np.arange(1, len(typ) + 1), typ, atoms])
        return f"\n\n{name}\n\n" + "\n".join(" ".join(map(str, r)) for r in rows.tolist())

    if n:
        out.append(section("Bonds", T.bonds, 2))
        out.append(section("Angles", T.angles, 3))
        out.append(section("Dihedrals", T.dihedrals, 4))
    with open(path, "w", newline="\n") as fh:
        fh.write("\n".join(out[:2]) + "".join(out[2:]) + "\n")


def write_vars(susp: Suspension, path: str, data_name: str = "data.suspension", **opts) -> dict:
    """The include file of the deck variables of this suspension (``-var vars <path>`` of
    examples/sweep/in.suspension; :func:`userrbc.sweep.case_vars`)."""
    from .sweep import DECK, ROOT, case_vars, vars_text

    v = case_vars(susp, data_name=data_name, **opts)
    deck = os.path.relpath(opts.get("deck", DECK), ROOT)
    head = (f"USER-RBC suspension: {susp.n_cells} {susp.kind} cells ({susp.template.stem}), phi = {susp.phi:.4f}, "
            f"box {' x '.join(f'{x:g}' for x in susp.L)} um, {len(susp.fluid)} plasma + {len(susp.cytosol)} "
            "cytosol particles.\nWritten by python -m userrbc suspension: the variables of "
            f"{deck} for this data file\n(include this file before the deck, or give the "
            "values with -var).")
    with open(path, "w", newline="\n") as fh:
        fh.write(vars_text(v, head))
    return v


def summary(susp: Suspension) -> dict:
    out = {"format": "userrbc-suspension-1", "box_um": susp.L.tolist(), "kind": susp.kind,
           "template": susp.template.stem, "nv": susp.template.nv, "params": susp.params}
    out.update(susp.info)
    return out


def write_suspension(susp: Suspension, outdir: str, **deck_opts) -> dict:
    """Write data.suspension, case.vars (the deck's variables, :func:`write_vars`) and suspension.json into
    ``outdir``."""
    os.makedirs(outdir, exist_ok=True)
    files = {"data": os.path.join(outdir, "data.suspension"), "vars": os.path.join(outdir, "case.vars"),
             "json": os.path.join(outdir, "suspension.json")}
    write_data(susp, files["data"])
    v = write_vars(susp, files["vars"], **deck_opts)
    with open(files["json"], "w") as fh:
        json.dump(json_clean(dict(summary(susp), vars=v)), fh, indent=2, sort_keys=True, default=_json_default,
                  allow_nan=False)
        fh.write("\n")
    return files


def _json_default(o):
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, (np.floating,)):
        return float(o)
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, tuple):
        return list(o)
    raise TypeError(type(o))


# ----------------------------------------------------------------------------------------------------------------
# command line
# ----------------------------------------------------------------------------------------------------------------
def register_cli(subparsers) -> None:
    p = subparsers.add_parser(
        "suspension", help="build a suspension of cells + SDPD fluid (LAMMPS data file and deck variables)",
        description="Place cells at hematocrit phi in a periodic box without overlaps (random orientations, "
                    "rigid-body growth), fill the rest with SDPD fluid particles, write data.suspension, "
                    "case.vars (the variables of examples/sweep/in.suspension) and suspension.json "
                    "(doc/suspension.md).")
    p.add_argument("--box", type=positive_float, nargs="+", default=[25.0], help="box edge(s) in um (1 or 3 values)")
    p.add_argument("--phi", type=open_fraction, default=0.35, help="hematocrit (cell volume fraction), default 0.35")
    p.add_argument("--cell", default="rbc", choices=sorted(CELL_KINDS), help="cell kind (default rbc)")
    p.add_argument("--template", default=None, help="cell template .mol (default from --cell)")
    p.add_argument("--fluid-density", type=nonneg_float, default=3.0, help="SDPD particles per um^3 (default 3)")
    p.add_argument("--cytosol", action="store_true", help="also fill the cells with fluid particles (type 3)")
    p.add_argument("--fluid-gap", type=nonneg_float, default=FLUID_GAP,
                   help=f"minimal fluid-vertex distance in um (default {FLUID_GAP:g}, for bounce-back membranes; "
                        f"{FLUID_GAP_WCA:g} for the deck's WCA wall, -var wall wca)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--eps", type=nonneg_float, default=None, help="aggregation strength in kBT (default 0)")
    g.add_argument("--fibrinogen", type=nonneg_float, default=None,
                   help="fibrinogen in mg/dl, mapped to eps (userrbc.esr.predict.FibrinogenEpsilonMap)")
    p.add_argument("--fib-ref", type=positive_float, default=None, help="map anchor: fibrinogen (mg/dl) of --eps-ref")
    p.add_argument("--eps-ref", type=nonneg_float, default=None, help="map anchor: eps (kBT) at --fib-ref (default 5)")
    p.add_argument("--eps-per-mgdl", type=nonneg_float, default=None, help="override the map: eps = this x fibrinogen")
    p.add_argument("--fib-mode", choices=("linear", "interp"), default=None, help="Brust-2014 law (default linear)")
    p.add_argument("--gap", type=nonneg_float, default=0.6,
                   help="minimal vertex distance between cells in um (default 0.6 = sigma)")
    p.add_argument("--seed", type=nonneg_int, default=1, help="random seed (positions, orientations)")
    p.add_argument("--max-iter", type=positive_int, default=250, help="relaxation iterations per growth step (default 250)")
    p.add_argument("--allow-partial", action="store_true", help="write the jammed state if phi is not reached")
    p.add_argument("--no-check", action="store_true", help="skip the exact overlap check")
    p.add_argument("--run-steps", type=positive_int, default=None, help="production steps in the deck (variable nsteps)")
    p.add_argument("--from-dump", default=None, metavar="DUMP",
                   help="take the cells (deformed, as they are) from a cell dump (id mol type xu yu zu, e.g. "
                        "in.gel's dump.cells.0) and place fresh fluid around them; the box is the dump's "
                        "(--box, --phi, --gap and the packing options are then not used)")
    p.add_argument("--step", type=nonneg_int, default=None, help="with --from-dump: the frame (default: the last)")
    p.add_argument("-o", "--output", type=nonempty_str, required=True, help="output directory")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=_cli)


def _cli(a) -> int:
    if len(a.box) not in (1, 3):
        raise ValueError("--box takes 1 or 3 values")
    if a.fibrinogen is not None:
        eps = fibrinogen_to_eps(a.fibrinogen, mode=a.fib_mode, ref_fibrinogen_mgdl=a.fib_ref,
                                ref_eps_kbt=a.eps_ref, eps_per_mgdl=a.eps_per_mgdl)
    else:
        eps = 0.0 if a.eps is None else a.eps
    if eps < 0:
        raise ValueError(f"eps must be >= 0 kBT, got {eps}")

    def progress(s, it):
        if not a.quiet:
            sys.stderr.write(f"\rsuspension: growing cells, scale {s:.3f} ({it} iterations)")
            sys.stderr.flush()

    box = a.box[0] if len(a.box) == 1 else a.box
    if a.step is not None and not a.from_dump:
        raise ValueError("--step needs --from-dump")
    if a.from_dump:
        susp = refill_suspension(a.from_dump, kind=a.cell, template=a.template, step=a.step,
                                 fluid_density=a.fluid_density, eps=eps, fluid_gap=a.fluid_gap, cytosol=a.cytosol,
                                 seed=a.seed, fibrinogen_mgdl=a.fibrinogen)
    else:
        susp = build_suspension(box=box, phi=a.phi, kind=a.cell, template=a.template,
                                fluid_density=a.fluid_density, eps=eps, seed=a.seed, gap=a.gap,
                                fluid_gap=a.fluid_gap, cytosol=a.cytosol, check=not a.no_check,
                                allow_partial=a.allow_partial, max_iter=a.max_iter, progress=progress,
                                fibrinogen_mgdl=a.fibrinogen)
    if not a.quiet:
        sys.stderr.write("\n")
    opts = {}
    if a.run_steps is not None:
        opts["nsteps"] = a.run_steps
    files = write_suspension(susp, a.output, **opts)
    if not a.quiet:
        with open(files["json"]) as fh:
            vs = json.load(fh)["vars"]
        i = susp.info
        ov = i.get("overlap_check", {})
        sys.stdout.write(
            f"{i['n_cells']} {susp.kind} cells, phi = {i['phi']:.4f}"
            + ("" if a.from_dump else f" (target {a.phi})") + f", eps = {eps:.4g} kBT, "
            f"{i['n_fluid']} fluid particles; " +
            (f"cells from {a.from_dump}, step {i['packing']['step']}" if a.from_dump else
             f"packing {i['time_pack_s']:.1f} s ({i['packing']['iterations']} iterations)") +
            f", fluid {i['time_fluid_s']:.1f} s")
        if ov:
            sys.stdout.write(f"; overlap check: {ov['n_vertices_inside']} vertices inside, "
                             f"{ov['n_edge_crossings']} edge crossings, min vertex distance "
                             f"{ov['min_vertex_distance']:.3f} um")
        sys.stdout.write("\n" + "".join(f"wrote {p}\n" for p in files.values()))
        from .sweep import DECK, ROOT
        v = " ".join(f"-var {k} {x}" for k, x in vs.items())
        sys.stdout.write(f"run: cd {a.output} && mpirun -np 2 lmp_rbc -in {DECK} -var rbc_root {ROOT} {v}\n")
    return 0
