"""Cell templates for LAMMPS: molecule file + bond coefficients + reference face areas + JSON metadata.

``python -m userrbc template --shape rbc --nv 500 -o potentials/rbc_500.mol`` writes

* ``rbc_500.mol``    LAMMPS molecule file (Coords, Types, Molecules, Bonds, Angles, Dihedrals),
* ``rbc_500.coeffs`` LAMMPS include file with one ``bond_coeff`` line per bond type,
* ``rbc_500.faces``  reference area of every face (columns ``face_type i j k A0_i``),
* ``rbc_500.json``   metadata (Nv, A0, V0, reduced volume, edge statistics, θ0, box-size hints).

The conventions (the contract with the C++ styles) are in ``doc/templates.md``; in short: bonds = mesh edges,
angles = faces (i, j, k) counter-clockwise seen from outside, one dihedral (i1, i2, i3, i4) per edge with faces
(i1, i2, i3) and (i4, i3, i2); stress-free mode gives every bond and angle its own type.  Output is deterministic:
the same arguments give the same bytes.
"""

from __future__ import annotations

import json
import math
import os
import sys
from collections import deque

import numpy as np

from . import mesh as M

__all__ = ["Template", "build_template", "write_template", "STANDARD_TEMPLATES", "write_standard",
           "read_molecule", "register_cli"]

MODES = ("stress-free", "uniform")
UNITS = ("um", "dpd")

#: The template sets committed in potentials/ (file stem, keyword arguments of build_template).
STANDARD_TEMPLATES = (
    ("rbc_500", dict(shape="rbc", nv=500)),
    ("sphere_500", dict(shape="sphere", nv=500)),
    ("rbc_162", dict(shape="rbc", nv=162)),
    ("rbc_1000", dict(shape="rbc", nv=1000)),
    ("rbc_500_sf95", dict(shape="rbc", nv=500, stress_free_v=0.95)),
)


def _g(x: float, digits: int = 10) -> str:
    """``digits`` significant digits, no trailing noise (used for l0, A0 and the JSON numbers)."""
    s = f"{x:.{digits}g}"
    return "0" if s in ("-0", "0") else s


def _num(x: float, digits: int = 10) -> float:
    return float(_g(x, digits))


class Template:
    """A mesh plus everything written to the template files, in the template's length unit."""

    def __init__(self, mesh: M.Mesh, units: str = "um", length_unit: float = 1.0, mode: str = "stress-free",
                 atom_type: int = 1, command: str = "", reference: np.ndarray | None = None,
                 reference_info: dict | None = None):
        if mode not in MODES:
            raise M.MeshError(f"unknown mode '{mode}': choose one of {', '.join(MODES)}")
        if units not in UNITS:
            raise M.MeshError(f"unknown units '{units}': choose one of {', '.join(UNITS)}")
        if not (length_unit > 0 and math.isfinite(length_unit)):
            raise M.MeshError(f"length unit must be a positive number of µm, got {length_unit}")
        if int(atom_type) != atom_type or atom_type < 1:
            raise M.MeshError(f"atom type must be a positive integer, got {atom_type}")
        self.mesh = mesh
        self.units = units
        self.length_unit = float(length_unit)
        self.mode = mode
        self.atom_type = int(atom_type)
        self.command = command
        self.x = mesh.vertices / self.length_unit
        self.faces = mesh.faces
        self.edges = M.edges(mesh.faces)
        self.dihedrals = M.dihedrals(mesh.faces)
        # stress-free reference: the cell's own shape, or `reference` (same vertices and faces, µm)
        self.reference_info = dict(reference_info or {"shape": "self"})
        xr = self.x if reference is None else np.asarray(reference, dtype=float) / self.length_unit
        if xr.shape != self.x.shape:
            raise M.MeshError(f"reference vertices have shape {xr.shape}, the mesh {self.x.shape}")
        self.l0 = M.edge_lengths(xr, self.edges)
        self.a0 = M.face_areas(xr, self.faces)

    # ---- counts -------------------------------------------------------------------------------------------
    @property
    def nv(self) -> int:
        return len(self.x)

    @property
    def n_bond_types(self) -> int:
        return len(self.edges) if self.mode == "stress-free" else 1

    @property
    def n_angle_types(self) -> int:
        return len(self.faces) if self.mode == "stress-free" else 1

    # ---- metadata -----------------------------------------------------------------------------------------
    def metadata(self) -> dict:
        x, f = self.x, self.faces
        a = M.area(x, f)
        v = M.volume(x, f)
        nv = self.nv
        try:
            th = M.spontaneous_angle(nv)
        except M.MeshError:
            th = None
        # per-atom topology counts, to size create_box extra/... keywords
        deg = np.bincount(self.edges.ravel(), minlength=nv)
        first_b = np.bincount(self.edges[:, 0], minlength=nv)
        centre_a = np.bincount(f[:, 1], minlength=nv)
        any_a = np.bincount(f.ravel(), minlength=nv)
        second_d = np.bincount(self.dihedrals[:, 1], minlength=nv)
        any_d = np.bincount(self.dihedrals.ravel(), minlength=nv)
        special = _special_counts(self.edges, nv)
        meta = {
            "format": "userrbc-template-1",
            "shape": self.mesh.shape,
            "mode": self.mode,
            "units": self.units,
            "length_unit_um": _num(self.length_unit),
            "nv": nv,
            "n_edges": int(len(self.edges)),
            "n_faces": int(len(f)),
            "n_dihedrals": int(len(self.dihedrals)),
            "n_bond_types": self.n_bond_types,
            "n_angle_types": self.n_angle_types,
            "n_dihedral_types": 1,
            "atom_type": self.atom_type,
            "area": _num(a),
            "volume": _num(v),
            "reduced_volume": _num(M.reduced_volume(a, v)),
            "edge_length_mean": _num(_mean(self.l0)),
            "edge_length_min": _num(float(np.min(self.l0))),
            "edge_length_max": _num(float(np.max(self.l0))),
            "edge_length_rel_std": _num(_rel_std(self.l0)),
            "face_area_mean": _num(_mean(self.a0)),
            "face_area_min": _num(float(np.min(self.a0))),
            "face_area_max": _num(float(np.max(self.a0))),
            "theta0_rad": None if th is None else _num(th),
            "theta0_deg": None if th is None else _num(math.degrees(th)),
            "cos_theta0": None if th is None else _num(math.cos(th)),
            "euler_characteristic": M.euler_characteristic(f, nv),
            "lammps": {
                "comment": "per-atom maxima for create_box extra/.../per/atom; 'newton_on' = stored with one atom "
                           "(bond: 1st atom, angle and dihedral: 2nd atom), 'any' = every atom of the term",
                "bonds_per_atom": {"newton_on": int(first_b.max()), "any": int(deg.max())},
                "angles_per_atom": {"newton_on": int(centre_a.max()), "any": int(any_a.max())},
                "dihedrals_per_atom": {"newton_on": int(second_d.max()), "any": int(any_d.max())},
                "special_per_atom": {"1-2": special[0], "1-3": special[1], "1-4": special[2],
                                     "total": special[3]},
            },
            "stress_free_reference": self.reference_info,
            "generator": self.command,
        }
        if self.mesh.shape == "rbc":
            meta["evans_fung"] = {"D0_um": M.D0_EVANS_FUNG, "a0": M.A_EVANS_FUNG[0], "a1": M.A_EVANS_FUNG[1],
                                  "a2": M.A_EVANS_FUNG[2]}
        return meta

    # ---- file contents ------------------------------------------------------------------------------------
    def molecule_text(self, stem: str) -> str:
        nv, f, e, d = self.nv, self.faces, self.edges, self.dihedrals
        unit = "um" if self.units == "um" else f"DPD length units of {_g(self.length_unit)} um"
        out = [f"# USER-RBC cell template {stem}: shape={self.mesh.shape} nv={nv} mode={self.mode} "
               f"positions in {unit}; {self.command}", ""]
        out += [f"{nv} atoms", f"{len(e)} bonds", f"{len(f)} angles", f"{len(d)} dihedrals", ""]
        out += ["Coords", ""]
        out += [f"{i + 1} {p[0]:.10f} {p[1]:.10f} {p[2]:.10f}" for i, p in enumerate(self.x)]
        out += ["", "Types", ""]
        out += [f"{i + 1} {self.atom_type}" for i in range(nv)]
        out += ["", "Molecules", ""]
        out += [f"{i + 1} 1" for i in range(nv)]
        sf = self.mode == "stress-free"
        out += ["", "Bonds", ""]
        out += [f"{n + 1} {n + 1 if sf else 1} {a + 1} {b + 1}" for n, (a, b) in enumerate(e.tolist())]
        out += ["", "Angles", ""]
        out += [f"{n + 1} {n + 1 if sf else 1} {i + 1} {j + 1} {k + 1}" for n, (i, j, k) in enumerate(f.tolist())]
        out += ["", "Dihedrals", ""]
        out += [f"{n + 1} 1 {a + 1} {b + 1} {c + 1} {q + 1}" for n, (a, b, c, q) in enumerate(d.tolist())]
        return "\n".join(out) + "\n"

    def coeffs_text(self, stem: str) -> str:
        out = [f"# USER-RBC bond coefficients for {stem}.mol ({self.mode}{self._reference_text()}; lengths in "
               f"{'um' if self.units == 'um' else _g(self.length_unit) + ' um units'})",
               "# bond_coeff T kBT p l0 x0 m  (bond_style wlc/pow); kp is chosen by the style so that F(l0) = 0.",
               "# Define rbc_kBT rbc_p rbc_x0 rbc_m first, e.g. include potentials/rbc_params.in",
               f"# {self.command}"]
        if self.mode == "stress-free":
            out += [f"bond_coeff {n + 1} ${{rbc_kBT}} ${{rbc_p}} {_g(l)} ${{rbc_x0}} ${{rbc_m}}"
                    for n, l in enumerate(self.l0)]
        else:
            out += [f"bond_coeff 1 ${{rbc_kBT}} ${{rbc_p}} {_g(_mean(self.l0))} ${{rbc_x0}} ${{rbc_m}}"]
        return "\n".join(out) + "\n"

    def faces_text(self, stem: str) -> str:
        sf = self.mode == "stress-free"
        out = [f"# USER-RBC reference face areas for {stem}.mol ({self.mode}{self._reference_text()}; areas in "
               f"{'um^2' if self.units == 'um' else '(' + _g(self.length_unit) + ' um)^2'})",
               "# columns: face_type i j k A0_i  (i j k = atom IDs in the molecule, counter-clockwise seen from "
               "outside)",
               f"# nfaces {len(self.faces)} total_area {_g(M._fsum(self.a0))}",
               f"# {self.command}"]
        amean = _mean(self.a0)
        out += [f"{n + 1 if sf else 1} {i + 1} {j + 1} {k + 1} {_g(a if sf else amean)}"
                for n, ((i, j, k), a) in enumerate(zip(self.faces.tolist(), self.a0))]
        return "\n".join(out) + "\n"

    def _reference_text(self) -> str:
        r = self.reference_info
        if r.get("shape") == "oblate":
            return f", stress-free reference: oblate spheroid of reduced volume {_g(r['reduced_volume'])}"
        return ""

    def json_text(self, stem: str) -> str:
        meta = self.metadata()
        meta["files"] = {"molecule": stem + ".mol", "coeffs": stem + ".coeffs", "faces": stem + ".faces"}
        return json.dumps(meta, indent=2, sort_keys=True) + "\n"


def _mean(v) -> float:
    """Mean from an exactly rounded sum (the same on every CPU whatever numpy's reduction order)."""
    return M._fsum(v) / np.size(v)


def _rel_std(v) -> float:
    """Standard deviation over mean, with exactly rounded sums."""
    v = np.asarray(v, dtype=float).ravel()
    m = _mean(v)
    d = v - m
    return math.sqrt(M._fsum(d * d) / len(v)) / m


def _special_counts(edges: np.ndarray, nv: int) -> tuple:
    """Max over atoms of the number of 1-2, 1-3, 1-4 neighbours (graph distance 1, 2, 3 along bonds) and of their
    sum (what LAMMPS's extra/special/per/atom must cover)."""
    nbr = [[] for _ in range(nv)]
    for a, b in edges.tolist():
        nbr[a].append(b)
        nbr[b].append(a)
    best = [0, 0, 0, 0]
    for s in range(nv):
        dist = {s: 0}
        q = deque([s])
        while q:
            v = q.popleft()
            if dist[v] == 3:
                continue
            for w in nbr[v]:
                if w not in dist:
                    dist[w] = dist[v] + 1
                    q.append(w)
        cnt = [0, 0, 0]
        for v, dv in dist.items():
            if dv:
                cnt[dv - 1] += 1
        best = [max(x, y) for x, y in zip(best, cnt + [sum(cnt)])]
    return tuple(best)


def _command(shape, nv, units, length_unit, mode, area, atom_type, stem, stress_free_v=None) -> str:
    cmd = f"generated by: python -m userrbc template --shape {shape} --nv {nv} --units {units}"
    if units == "dpd":
        cmd += f" --length-unit {_g(length_unit)}"
    if mode != "stress-free":
        cmd += f" --mode {mode}"
    if area != M.A0_RBC:
        cmd += f" --area {_g(area)}"
    if atom_type != 1:
        cmd += f" --atom-type {atom_type}"
    if stress_free_v is not None:
        cmd += f" --stress-free-v {_g(stress_free_v)}"
    return cmd + f" -o {os.path.basename(stem)}.mol"


def build_template(shape: str = "rbc", nv: int = 500, units: str = "um", length_unit: float | None = None,
                   mode: str = "stress-free", area: float = M.A0_RBC, atom_type: int = 1,
                   stem: str = "template", stress_free_v: float | None = None) -> Template:
    """Build (in memory) the template of a ``shape`` cell with ``nv`` vertices and area ``area`` µm².

    ``stress_free_v``: None (the cell's own shape is stress-free, the seed's model) or the reduced volume of an
    oblate-spheroid stress-free reference (:func:`userrbc.mesh.oblate_reference`) that sets the rest lengths of
    the bonds and the reference face areas; the coordinates stay those of ``shape``."""
    if units not in UNITS:
        raise M.MeshError(f"unknown units '{units}': choose one of {', '.join(UNITS)}")
    if units == "um":
        if length_unit not in (None, 1, 1.0):
            raise M.MeshError("--length-unit applies to --units dpd (with --units um the length unit is 1 um)")
        length_unit = 1.0
    elif length_unit is None:
        raise M.MeshError("--units dpd needs --length-unit L (how many um one DPD length unit is)")
    mesh = M.cell_mesh(shape, nv, total_area=area)
    cmd = _command(shape, nv, units, length_unit, mode, area, atom_type, stem, stress_free_v)
    reference, info = None, None
    if stress_free_v is not None:
        reference, q = M.oblate_reference(mesh, stress_free_v)
        info = {"shape": "oblate", "reduced_volume": _num(float(stress_free_v)), "aspect_ratio": _num(q),
                "area": _num(M.area(reference, mesh.faces) / length_unit ** 2),
                "volume": _num(M.volume(reference, mesh.faces) / length_unit ** 3)}
    return Template(mesh, units=units, length_unit=length_unit, mode=mode, atom_type=atom_type, command=cmd,
                    reference=reference, reference_info=info)


def _stem(path: str) -> str:
    return path[:-4] if path.endswith(".mol") else path


def write_template(output: str, **kw) -> dict:
    """Build a template and write ``<stem>.mol/.coeffs/.faces/.json``; returns {kind: path} of the files."""
    stem = _stem(output)
    name = os.path.basename(stem)
    t = build_template(stem=stem, **kw)
    files = {"molecule": stem + ".mol", "coeffs": stem + ".coeffs", "faces": stem + ".faces",
             "json": stem + ".json"}
    texts = {"molecule": t.molecule_text(name), "coeffs": t.coeffs_text(name), "faces": t.faces_text(name),
             "json": t.json_text(name)}
    d = os.path.dirname(stem)
    if d:
        os.makedirs(d, exist_ok=True)
    for k, p in files.items():
        with open(p, "w", newline="\n") as fh:
            fh.write(texts[k])
    files["template"] = t
    return files


def write_standard(outdir: str) -> list:
    """(Re)write every template set of :data:`STANDARD_TEMPLATES` into ``outdir``."""
    out = []
    for stem, kw in STANDARD_TEMPLATES:
        out.append(write_template(os.path.join(outdir, stem + ".mol"), **kw))
    return out


def read_molecule(path: str) -> dict:
    """Minimal reader of the molecule files written here: {'coords', 'types', 'bonds', 'angles', 'dihedrals'}
    as arrays (atom indices 1-based as in the file)."""
    with open(path) as fh:
        lines = [ln.split("#")[0].strip() for ln in fh]
    sections = {}
    cur = None
    for ln in lines[1:]:
        if not ln:
            continue
        if ln in ("Coords", "Types", "Molecules", "Bonds", "Angles", "Dihedrals", "Masses", "Charges"):
            cur = ln
            sections[cur] = []
            continue
        if cur is not None:
            sections[cur].append(ln.split())
    out = {}
    if "Coords" in sections:
        out["coords"] = np.array([[float(v) for v in r[1:4]] for r in sections["Coords"]])
    for key, name in (("Types", "types"), ("Molecules", "molecules"), ("Bonds", "bonds"), ("Angles", "angles"),
                      ("Dihedrals", "dihedrals")):
        if key in sections:
            out[name] = np.array([[int(v) for v in r] for r in sections[key]], dtype=np.int64)
    return out


# ---------------------------------------------------------------------------------------------------------------
# command line
# ---------------------------------------------------------------------------------------------------------------
def register_cli(subparsers) -> None:
    p = subparsers.add_parser(
        "template", help="write a cell template (LAMMPS molecule file, bond coeffs, faces, JSON)",
        description="Write <stem>.mol, <stem>.coeffs, <stem>.faces and <stem>.json for a closed triangulated "
                    "cell (conventions: doc/templates.md).")
    p.add_argument("--shape", default="rbc", help="rbc (Evans-Fung biconcave) or sphere (default rbc)")
    p.add_argument("--nv", type=int, default=500, help="number of vertices, >= 4 (default 500)")
    p.add_argument("--units", default="um", help="um (positions in um) or dpd (positions in --length-unit)")
    p.add_argument("--length-unit", type=float, default=None,
                   help="with --units dpd: um per simulation length unit (scale factor of the coordinates)")
    p.add_argument("--mode", default="stress-free",
                   help="stress-free (one bond/angle type per edge/face, default) or uniform (all type 1)")
    p.add_argument("--area", type=float, default=M.A0_RBC, help="membrane area in um^2 (default 133)")
    p.add_argument("--atom-type", type=int, default=1, help="atom type of the vertices (default 1)")
    p.add_argument("--stress-free-v", type=float, default=None, metavar="V",
                   help="stress-free reference = oblate spheroid of reduced volume V and the same area, which sets "
                        "the bond rest lengths and reference face areas (Amoudruz et al. 2023: V = 0.95); "
                        "default: the cell's own shape is stress-free (the seed's model)")
    p.add_argument("-o", "--output", help="output molecule file <stem>.mol (other files next to it)")
    p.add_argument("--standard", metavar="DIR",
                   help="instead: regenerate every committed template set (%s) in DIR"
                        % ", ".join(s for s, _ in STANDARD_TEMPLATES))
    p.set_defaults(func=_cli_template)


def _cli_template(args) -> int:
    if args.standard:
        for files in write_standard(args.standard):
            _report(files)
        return 0
    if not args.output:
        raise M.MeshError("missing -o/--output <stem>.mol (or use --standard DIR)")
    if args.shape not in M.SHAPES:
        raise M.MeshError(f"unknown shape '{args.shape}': choose one of {', '.join(M.SHAPES)}")
    if args.mode not in MODES:
        raise M.MeshError(f"unknown mode '{args.mode}': choose one of {', '.join(MODES)}")
    files = write_template(args.output, shape=args.shape, nv=args.nv, units=args.units,
                           length_unit=args.length_unit, mode=args.mode, area=args.area, atom_type=args.atom_type,
                           stress_free_v=args.stress_free_v)
    _report(files)
    return 0


def _report(files) -> None:
    meta = files["template"].metadata()
    th = meta["theta0_deg"]
    sys.stdout.write(
        f"{files['molecule']}: {meta['shape']} nv={meta['nv']} edges={meta['n_edges']} faces={meta['n_faces']} "
        f"A={meta['area']:.6g} V={meta['volume']:.6g} V*={meta['reduced_volume']:.4f} "
        f"<l>={meta['edge_length_mean']:.4g} theta0={'n/a' if th is None else format(th, '.4f')} deg\n")
