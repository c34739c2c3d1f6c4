"""Predicted ESR from a fibrinogen level (seed §IV; SPEC §2, §6).

Chain and its assumptions (each step overridable):

1. **fibrinogen -> aggregation energy.**  Brust et al. (2014) measured RBC
   aggregation energies of 0, 1.78, 3.56, 4.89 uJ/m^2 at fibrinogen 0, 1, 4,
   6.5 mg/ml and report a linear rise.  ``mode="linear"`` (default) uses the
   least-squares line through the origin of those points,
   E = 0.807 uJ/m^2 per mg/ml * c; ``mode="interp"`` interpolates the four
   points piecewise linearly (linear extrapolation of the last segment).
2. **energy -> epsilon (kBT).**  Proportional calibration
   eps = eps_ref * E(c) / E(c_ref) with eps_ref = 5 kBT at c_ref = 450 mg/dl.
   With the linear law this is eps = c / 90 mg/dl, so the physiological
   fibrinogen range 180-450 mg/dl maps to eps = 2-5 kBT, the range the seed's
   simulations assign to physiological aggregation forces (2-6 pN).
3. **epsilon -> structure.**  A table of the mean pore size <l>(eps) (column
   ``l``, um) and/or the permeability k(eps) (column ``k``), interpolated
   linearly, no extrapolation unless asked.  The default is the trend
   campaign's table (:data:`CAMPAIGN_TABLE`, ``examples/trends/campaign24/
   structure.csv``: the two-stage campaign of examples/trends, RBCs at
   phi = 0.25 and 0.35, 24 um boxes, 12 s gels; k by default, at the campaign
   phi closest to the cuvette's hematocrit).  A sweep report's ``table.csv``
   can be given directly (its ``rbc`` rows, flowing cases).  The old
   :data:`ILLUSTRATIVE_PORE_TABLE` (the trend of Fig. 4(e) drawn by hand, not
   data) is still there by name (``--table illustrative``).
4. **structure -> gamma.**  gamma = kappa0 / R^2 with pore size a = R r_RBC.
   Taking a proportional to <l> (and k proportional to a^2, Fig. 4f):
   gamma(eps) = gamma_ref * (l(eps_ref)/l(eps))^2, or gamma_ref * k(eps_ref)/k(eps).
   The reference is calibrated by default on the paper's three fits
   (74, 147, 295 mg/dl -> gamma 0.59, 0.69, 0.21): the single factor that
   minimises the squared log deviation from them.  An explicit
   ``gamma_ref`` at ``fib_ref`` can be given instead, or, for a pore-size
   table, an absolute ``kappa0`` with a = <l> (gamma = kappa0 (r_RBC/<l>)^2).
5. **gamma -> h(t) and the reading.**  phi_m = 0.84 (paper: 0.84 +- 0.05,
   nearly independent of fibrinogen); t0 from the paper's fits: 7.1e3 s at
   <= 74 mg/dl, 1.6e3 s at >= 147 mg/dl (the observed saturation near 1500 s),
   linear in between.  h(t) from :mod:`.model` with the physical defaults
   there; the "Westergren" reading is the plasma-layer height after 1 h in mm
   (mm/h) **for this cuvette height h0** (a 200 mm Westergren tube would read
   differently, G scales with 1/h0).
"""

from dataclasses import dataclass, field
import csv
import math
import os

import numpy as np

from .errors import ESRError
from .model import CollapseModel, GelParams, PhysicalParams, PAPER_SETS

__all__ = ["BRUST_2014", "FibrinogenEpsilonMap", "StructureTable", "ILLUSTRATIVE_PORE_TABLE", "CAMPAIGN_TABLE",
           "Predictor", "read_structure_table", "campaign_table", "illustrative_table", "structure_table_from_reports",
           "default_t0"]

#: Brust et al. 2014: (fibrinogen mg/ml, aggregation energy uJ/m^2)
BRUST_2014 = ((0.0, 0.0), (1.0, 1.78), (4.0, 3.56), (6.5, 4.89))

#: ILLUSTRATIVE <l>(eps) (eps in kBT, <l> in um): trend of Fig. 4(e) drawn by hand, not data. Opt-in only.
ILLUSTRATIVE_PORE_TABLE = ((0.0, 2.0), (1.0, 2.2), (2.0, 2.5), (2.5, 2.7), (3.0, 2.9), (4.0, 3.3), (4.4, 3.5),
                      (5.0, 3.7), (6.0, 4.0), (8.0, 4.6))

#: The trend campaign's structure table, relative to the data root (userrbc.paths): phi,eps,l,l_ci95,k,k_ci95,n
CAMPAIGN_TABLE = os.path.join("examples", "trends", "campaign24", "structure.csv")


@dataclass
class FibrinogenEpsilonMap:
    """Fibrinogen (mg/dl) -> aggregation energy (uJ/m^2) -> epsilon (kBT)."""

    mode: str = "linear"
    ref_fibrinogen_mgdl: float = 450.0
    ref_eps_kbt: float = 5.0
    table: tuple = BRUST_2014
    eps_per_mgdl: float = None  # if set: eps = eps_per_mgdl * c, overriding everything else

    def __post_init__(self):
        if self.mode not in ("linear", "interp"):
            raise ESRError(f"fibrinogen map mode must be 'linear' or 'interp', got {self.mode!r}")
        if self.eps_per_mgdl is not None and not self.eps_per_mgdl > 0:
            raise ESRError(f"eps per mg/dl must be > 0, got {self.eps_per_mgdl}")
        if not self.ref_fibrinogen_mgdl > 0 or not self.ref_eps_kbt > 0:
            raise ESRError("the fibrinogen map reference (fibrinogen, eps) must be positive")
        c = np.array([p[0] for p in self.table], float)
        e = np.array([p[1] for p in self.table], float)
        if c.size < 2 or np.any(np.diff(c) <= 0):
            raise ESRError("fibrinogen/energy table must have increasing concentrations")
        self._c, self._e = c, e
        self.slope = float((c * e).sum() / (c * c).sum())  # uJ/m^2 per mg/ml, through the origin

    def energy(self, fib_mgdl):
        """Aggregation energy (uJ/m^2) at fibrinogen fib_mgdl (mg/dl)."""
        c = np.asarray(fib_mgdl, float) / 100.0  # mg/ml
        if np.any(c < 0):
            raise ESRError("fibrinogen must be >= 0 mg/dl")
        if self.mode == "linear":
            return self.slope * c
        last = (self._e[-1] - self._e[-2]) / (self._c[-1] - self._c[-2])
        return np.where(c <= self._c[-1], np.interp(c, self._c, self._e), self._e[-1] + last * (c - self._c[-1]))

    def eps(self, fib_mgdl):
        """Epsilon (kBT) at fibrinogen fib_mgdl (mg/dl)."""
        if self.eps_per_mgdl is not None:
            f = np.asarray(fib_mgdl, float)
            if np.any(f < 0):
                raise ESRError("fibrinogen must be >= 0 mg/dl")
            return self.eps_per_mgdl * f
        return self.ref_eps_kbt * self.energy(fib_mgdl) / float(self.energy(self.ref_fibrinogen_mgdl))

    def describe(self):
        if self.eps_per_mgdl is not None:
            return f"eps = {self.eps_per_mgdl:g} kBT per mg/dl x fibrinogen"
        law = (f"E = {self.slope:.4f} uJ/m^2 per mg/ml (linear fit through the origin of Brust 2014)"
               if self.mode == "linear" else "E interpolated piecewise linearly in Brust 2014")
        return f"{law}; eps = {self.ref_eps_kbt:g} kBT x E(c)/E({self.ref_fibrinogen_mgdl:g} mg/dl)"


@dataclass
class StructureTable:
    """eps (kBT) -> <l> (kind 'l', um) or permeability (kind 'k', any unit)."""

    eps: np.ndarray
    value: np.ndarray
    kind: str = "l"
    source: str = "structure table"
    extrapolate: bool = False

    def __post_init__(self):
        self.eps = np.asarray(self.eps, float)
        self.value = np.asarray(self.value, float)
        if self.kind not in ("l", "k"):
            raise ESRError(f"structure table kind must be 'l' or 'k', got {self.kind!r}")
        if self.eps.size < 2:
            raise ESRError(f"{self.source}: need at least two rows")
        if np.any(np.diff(self.eps) <= 0):
            raise ESRError(f"{self.source}: eps values must strictly increase")
        if np.any(self.value <= 0) or not np.all(np.isfinite(self.value)):
            raise ESRError(f"{self.source}: {self.kind} values must be positive")

    def __call__(self, eps):
        e = np.asarray(eps, float)
        lo, hi = self.eps[0], self.eps[-1]
        if not self.extrapolate and (np.any(e < lo - 1e-12) or np.any(e > hi + 1e-12)):
            bad = e[(e < lo) | (e > hi)].ravel()[0]
            raise ESRError(f"eps = {bad:.3g} kBT lies outside the table range {lo:g}-{hi:g} kBT ({self.source}); "
                           "extend the sweep or allow extrapolation")
        v = np.interp(e, self.eps, self.value)
        if self.extrapolate:
            sl = (self.value[1] - self.value[0]) / (self.eps[1] - self.eps[0])
            sh = (self.value[-1] - self.value[-2]) / (self.eps[-1] - self.eps[-2])
            v = np.where(e < lo, self.value[0] + sl * (e - lo), v)
            v = np.where(e > hi, self.value[-1] + sh * (e - hi), v)
            if np.any(v <= 0):
                raise ESRError(f"extrapolated {self.kind} is not positive at eps = {e.ravel()[0]:.3g} kBT")
        return v

    def gamma_factor(self, eps, eps_ref):
        """gamma(eps)/gamma(eps_ref): (l_ref/l)^2 or k_ref/k."""
        v, vr = self(eps), self(eps_ref)
        return (vr / v) ** 2 if self.kind == "l" else vr / v


def _truthy(v):
    return str(v).strip().lower() in ("1", "true", "yes")


def read_structure_table(path, extrapolate=False, kind=None, phi=None):
    """Structure table -> StructureTable.

    A CSV whose header holds ``eps`` and ``l`` (pore size, um) and/or ``k`` (permeability), optionally ``phi``;
    or a sweep report's ``table.csv`` (``mean_l`` is read as ``l``; only its ``rbc``, non-static rows).
    ``kind`` picks ``l`` or ``k`` (default: ``k`` if the table has it); with several ``phi`` in the table,
    ``phi`` picks one (required then)."""
    try:
        with open(path, newline="") as fh:
            rows = [r for r in csv.reader(fh) if r and not r[0].lstrip().startswith("#")]
    except FileNotFoundError:
        raise ESRError(f"{path}: no such file")
    if not rows:
        raise ESRError(f"{path}: empty table")
    head = [h.strip().lower() for h in rows[0]]
    report = "mean_l" in head and "group" in head
    if report:
        head = ["l" if h == "mean_l" else h for h in head]
    if "eps" not in head:
        raise ESRError(f"{path}: header must contain 'eps' and 'l' (pore size) or 'k' (permeability), got {rows[0]}")
    kinds = [k for k in ("l", "k") if k in head]
    if not kinds:
        raise ESRError(f"{path}: header must contain 'l' (pore size) or 'k' (permeability), got {rows[0]}")
    if kind is None:
        kind = "k" if "k" in kinds else "l"
    if kind not in ("l", "k"):
        raise ESRError(f"structure kind must be 'l' or 'k', got {kind!r}")
    if kind not in kinds:
        raise ESRError(f"{path}: no '{kind}' column (has {', '.join(kinds)})")
    recs = []
    for n, r in enumerate(rows[1:], 2):
        if len(r) != len(head):
            raise ESRError(f"{path}: line {n}: expected {len(head)} fields, got {len(r)}")
        d = dict(zip(head, (x.strip() for x in r)))
        if report and (d.get("kind") != "rbc" or _truthy(d.get("static", ""))):
            continue
        try:
            recs.append((float(d["eps"]), float(d[kind]), float(d["phi"]) if "phi" in d else None, n))
        except ValueError:
            raise ESRError(f"{path}: line {n}: cannot read {r} as numbers")
    phis = sorted({q[2] for q in recs if q[2] is not None})
    where = ""
    if phi is not None:
        if "phi" not in head:
            raise ESRError(f"{path}: no 'phi' column to choose phi = {phi:g} from")
        recs = [q for q in recs if abs(q[2] - phi) < 1e-9]
        if not recs:
            raise ESRError(f"{path}: no rows at phi = {phi:g} (has {', '.join(f'{x:g}' for x in phis)})")
        where = f", phi = {phi:g}"
    elif len(phis) > 1:
        raise ESRError(f"{path}: rows at phi = {', '.join(f'{x:g}' for x in phis)}: choose one (phi / --phi)")
    eps = np.array([q[0] for q in recs])
    val = np.array([q[1] for q in recs])
    order = np.argsort(eps, kind="stable")
    return StructureTable(eps[order], val[order], kind=kind, source=f"{path} ({kind}{where})",
                          extrapolate=extrapolate)


def campaign_table(kind="k", phi=None, phi0=None, extrapolate=False, root=None):
    """The committed trend-campaign table (:data:`CAMPAIGN_TABLE`); phi defaults to the table's phi closest to
    ``phi0`` (the cuvette's hematocrit), or its largest phi without one."""
    from .. import paths
    path = os.path.join(root or paths.data_root(), CAMPAIGN_TABLE)
    if not os.path.isfile(path):
        raise ESRError(f"{path}: the trend campaign's table is missing (examples/trends/README.md makes it); "
                       "give --table")
    if phi is None:
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(r for r in fh if not r.lstrip().startswith("#")))
        phis = sorted({float(r["phi"]) for r in rows})
        if not phis:
            raise ESRError(f"{path}: empty table")
        phi = phis[-1] if phi0 is None else min(phis, key=lambda x: abs(x - phi0))
    t = read_structure_table(path, extrapolate=extrapolate, kind=kind, phi=phi)
    t.source = f"trend campaign {t.source}"
    return t


def illustrative_table():
    """The hand-drawn trend of Fig. 4(e) (not data); only when asked for by name."""
    e, l = zip(*ILLUSTRATIVE_PORE_TABLE)
    return StructureTable(np.array(e), np.array(l), "l", source="illustrative pore-size table (not data)")


STRUCTURE_COLUMNS = ("phi", "eps", "l", "l_ci95", "k", "k_ci95", "n")


def structure_table_from_reports(reports, out, note=""):
    """Write the compact structure table (:data:`STRUCTURE_COLUMNS`) from sweep reports' ``table.csv`` files:
    their ``rbc`` flowing rows that have a permeability; the first report that has a (phi, eps) wins."""
    seen, out_rows = set(), []
    for rep in reports:
        path = os.path.join(rep, "table.csv") if os.path.isdir(rep) else rep
        try:
            with open(path, newline="") as fh:
                rows = list(csv.DictReader(fh))
        except FileNotFoundError:
            raise ESRError(f"{path}: no such file")
        for r in rows:
            if r.get("kind") != "rbc" or _truthy(r.get("static", "")):
                continue
            try:
                key = (float(r["phi"]), float(r["eps"]))
                k = float(r["k"])
            except (KeyError, ValueError):
                raise ESRError(f"{path}: not a sweep report table (needs kind, static, phi, eps, mean_l, k)")
            if key in seen or not math.isfinite(k):
                continue
            seen.add(key)
            out_rows.append((key[0], key[1], float(r["mean_l"]), float(r.get("mean_l_ci95") or "nan"), k,
                             float(r.get("k_ci95") or "nan"), int(float(r.get("n_replicas") or 1))))
    if not out_rows:
        raise ESRError(f"no flowing rbc rows with a permeability in {', '.join(map(str, reports))}")
    out_rows.sort()
    with open(out, "w", newline="") as fh:
        for line in note.splitlines():
            fh.write(f"# {line}\n")
        w = csv.writer(fh)
        w.writerow(STRUCTURE_COLUMNS)
        for r in out_rows:
            w.writerow([f"{r[0]:g}", f"{r[1]:g}", f"{r[2]:.4g}", f"{r[3]:.2g}", f"{r[4]:.4g}", f"{r[5]:.2g}", r[6]])
    return out_rows


def default_t0(fib_mgdl):
    """Delay time (s) from the paper's fits: 7100 s <= 74 mg/dl, 1600 s >= 147 mg/dl, linear between."""
    return float(np.interp(float(fib_mgdl), [74.0, 147.0], [7.1e3, 1.6e3]))


@dataclass
class Predictor:
    """Fibrinogen (mg/dl) -> eps -> <l> or k -> gamma -> h(t), Westergren reading."""

    fib_map: FibrinogenEpsilonMap = field(default_factory=FibrinogenEpsilonMap)
    table: StructureTable = None
    phys: PhysicalParams = field(default_factory=PhysicalParams)
    phim: float = 0.84
    t0: float = None             # s; None -> default_t0(fibrinogen)
    gamma_ref: float = None      # with fib_ref: explicit anchor
    fib_ref: float = None
    kappa0: float = None         # absolute: gamma = kappa0 (r_RBC / <l>)^2 (pore-size table only)

    def __post_init__(self):
        self.phys.validate()
        if not self.phys.phi0 < self.phim < 1:
            raise ESRError(f"phi_m ({self.phim}) must lie between phi0 ({self.phys.phi0}) and 1")
        if self.table is None:
            self.table = campaign_table(phi0=self.phys.phi0)
        if self.kappa0 is not None:
            if self.table.kind != "l":
                raise ESRError("an absolute kappa0 needs a pore-size table (eps,l), not a permeability table")
            if not self.kappa0 > 0:
                raise ESRError(f"kappa0 must be > 0, got {self.kappa0}")
        if (self.gamma_ref is None) != (self.fib_ref is None):
            raise ESRError("give both gamma_ref and fib_ref (or neither)")
        if self.gamma_ref is not None and not self.gamma_ref > 0:
            raise ESRError(f"gamma_ref must be > 0, got {self.gamma_ref}")
        if self.fib_ref is not None and not self.fib_ref >= 0:
            raise ESRError(f"fib_ref must be >= 0 mg/dl, got {self.fib_ref}")
        if self.t0 is not None and not (math.isfinite(self.t0) and self.t0 >= 0):
            raise ESRError(f"t0 must be >= 0 s, got {self.t0}")
        self._calibrate()

    def _calibrate(self):
        """Choose the gamma scale: explicit anchor, kappa0, or log-LSQ on the paper's three fits."""
        if self.kappa0 is not None:
            self.calibration = f"absolute: gamma = kappa0 (r_RBC/<l>)^2, kappa0 = {self.kappa0:g}"
            return
        if self.gamma_ref is not None:
            self._eps_ref = float(self.fib_map.eps(self.fib_ref))
            self._gamma_ref = float(self.gamma_ref)
            self.calibration = f"anchor: gamma = {self.gamma_ref:g} at {self.fib_ref:g} mg/dl"
            return
        # log-least-squares over the paper's sets: gamma = A * factor(eps), one free A
        eps0 = float(self.fib_map.eps(147.0))
        fibs = np.array(sorted(PAPER_SETS), float)
        g = np.array([PAPER_SETS[int(f)].gamma for f in fibs])
        fac = np.array([float(self.table.gamma_factor(self.fib_map.eps(f), eps0)) for f in fibs])
        A = float(np.exp(np.mean(np.log(g) - np.log(fac))))
        self._eps_ref, self._gamma_ref = eps0, A
        self.calibration = ("log-least-squares on the paper's fits (74, 147, 295 mg/dl -> gamma 0.59, 0.69, 0.21): "
                            f"gamma = {A:.4g} at eps = {eps0:.3g} kBT")

    def gamma(self, fib_mgdl):
        eps = self.fib_map.eps(fib_mgdl)
        if self.kappa0 is not None:
            l_m = 1e-6 * self.table(eps)
            return self.kappa0 * (self.phys.r_rbc / l_m) ** 2
        return self._gamma_ref * self.table.gamma_factor(eps, self._eps_ref)

    def model(self, fib_mgdl):
        t0 = default_t0(fib_mgdl) if self.t0 is None else self.t0
        return CollapseModel(GelParams(float(self.gamma(fib_mgdl)), self.phim, t0), self.phys)

    def predict(self, fib_mgdl, t_end=3 * 3600.0, n=181):
        f = float(fib_mgdl)
        if not (math.isfinite(f) and f >= 0):
            raise ESRError(f"fibrinogen must be a number >= 0 mg/dl, got {fib_mgdl}")
        eps = float(self.fib_map.eps(f))
        m = self.model(f)
        t = np.linspace(0.0, t_end, n)
        h = m.height(t)
        return {
            "fibrinogen_mgdl": f, "energy_uJ_m2": float(self.fib_map.energy(f)), "eps_kbt": eps,
            f"{self.table.kind}_table": float(self.table(eps)), "gamma": m.gel.gamma, "phim": m.gel.phim,
            "t0_s": m.gel.t0, "t_star_s": m.t_star, "v0_um_s": 1e6 * m.v0, "h0_mm": 1e3 * m.phys.h0,
            "h_m_mm": 1e3 * m.h_m, "westergren_1h_mm": m.westergren_mm(3600.0),
            "t_s": t, "h_mm": 1e3 * h,
        }

    def describe(self):
        return {"fibrinogen_to_eps": self.fib_map.describe(), "structure_table": self.table.source,
                "structure_kind": self.table.kind, "gamma_calibration": self.calibration,
                "phim": self.phim, "t0": "paper fits (7100 s <= 74 mg/dl, 1600 s >= 147 mg/dl)" if self.t0 is None
                else f"{self.t0:g} s", "physical": self.phys.as_dict()}
