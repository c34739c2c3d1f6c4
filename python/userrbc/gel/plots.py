"""Pictures of the gel analysis (matplotlib, Agg backend; ffmpeg for movies).

* :func:`slab_snapshot` — a slab of cells seen along z, coloured by cell and shaded by the face normal, like
  seed Fig. 4(a–c) (10 µm thick, the whole xy cross-section, periodic images drawn at the edges).
* :func:`slice_with_chords` — the cross-section of the cells with a plane z = z0 and the chords measured on it,
  coloured by length (seed Supp. Fig. 1).
* :func:`pore_distributions` — pore-size probability densities of several runs (seed Supp. Fig. 2).
* :func:`series_with_error` — a time series (k) with its transient, stationary mean ± error and drift test.
* :func:`sweep_plots` — k(ε), ⟨l⟩(ε), k(⟨l⟩) with the fit k = A + B⟨l⟩², p_φ(ε), over the rows of a sweep
  table (seed Fig. 4(d–g), Fig. 6).
* :func:`movie` — join image files (e.g. LAMMPS ``dump image``) into an MP4 with ffmpeg.
"""

from __future__ import annotations

import glob
import os
import re
import shutil
import subprocess
import tempfile

import numpy as np

__all__ = ["slab_snapshot", "slice_with_chords", "pore_distributions", "sweep_plots", "movie", "cell_colours",
           "cluster_colours", "series_with_error"]


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def cell_colours(n, seed=7):
    """``n`` distinct, reproducible RGB colours."""
    import matplotlib.colors as mc

    rng = np.random.default_rng(seed)
    h = (np.arange(n) * 0.618033988749895 + rng.random()) % 1.0
    s = 0.55 + 0.35 * rng.random(n)
    v = 0.75 + 0.2 * rng.random(n)
    return mc.hsv_to_rgb(np.column_stack([h, s, v]))


def cluster_colours(labels, largest_only=False):
    """RGB per cell from cluster labels (0 = largest): the largest cluster red, the others distinct colours
    (or all grey with ``largest_only``)."""
    labels = np.asarray(labels)
    n = int(labels.max()) + 1 if len(labels) else 0
    pal = cell_colours(max(n, 1), seed=11)
    pal[0] = (0.85, 0.1, 0.1)
    if largest_only:
        pal[1:] = (0.7, 0.7, 0.7)
    return pal[labels]


def _wrap_cells(X, L):
    c = X.mean(axis=1)
    return X - (np.floor(c / L) * L)[:, None, :]


def slab_snapshot(X, faces, L, path, z0=None, thickness=10.0, title=None, dpi=150, whole_cells=True, colours=None):
    """PNG of a slab [z0, z0 + thickness) (periodic) seen from +z, projected on xy: the whole cells whose
    centroid lies in the slab (``whole_cells``), or only the triangles whose centroid does.  ``colours``: one RGB
    per cell (default: a distinct colour per cell; see :func:`cluster_colours`)."""
    plt = _plt()
    from matplotlib.collections import PolyCollection

    L = np.broadcast_to(np.asarray(L, float), (3,))
    X = _wrap_cells(np.asarray(X, float), L)
    if z0 is None:
        z0 = 0.5 * (L[2] - thickness)
    nc = len(X)
    col = cell_colours(nc) if colours is None else np.asarray(colours, float)
    polys, cols, depth = [], [], []
    for c in range(nc):
        T = X[c][faces]
        cz = T[:, :, 2].mean(axis=1)
        zc = float(X[c][:, 2].mean())
        for sz in (-1, 0, 1):
            z = cz + sz * L[2]
            if whole_cells:
                inside = z0 <= zc + sz * L[2] < z0 + thickness
                sel = np.full(len(z), inside)
            else:
                sel = (z >= z0) & (z < z0 + thickness)
            if not sel.any():
                continue
            Ts = T[sel]
            n = np.cross(Ts[:, 1] - Ts[:, 0], Ts[:, 2] - Ts[:, 0])
            n /= np.linalg.norm(n, axis=1, keepdims=True)
            up = n[:, 2] > 0                      # seen from +z: outward normal towards the viewer
            shade = 0.35 + 0.65 * np.abs(n[:, 2])
            for sx in (-1, 0, 1):
                for sy in (-1, 0, 1):
                    P = Ts[:, :, :2] + np.array([sx * L[0], sy * L[1]])
                    lo, hi = P.min(axis=1), P.max(axis=1)
                    vis = up & (hi[:, 0] > 0) & (lo[:, 0] < L[0]) & (hi[:, 1] > 0) & (lo[:, 1] < L[1])
                    if not vis.any():
                        continue
                    polys.extend(P[vis])
                    cols.extend(col[c][None, :] * shade[vis, None])
                    depth.extend(z[sel][vis])
    fig, ax = plt.subplots(figsize=(6, 6))
    if polys:
        order = np.argsort(depth)
        pc = PolyCollection([polys[i] for i in order], facecolors=[cols[i] for i in order], edgecolors="none",
                            antialiased=False)
        ax.add_collection(pc)
    ax.set_xlim(0, L[0])
    ax.set_ylim(0, L[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x (µm)")
    ax.set_ylabel("y (µm)")
    ax.set_title(title or f"cells with z in [{z0:.3g}, {z0 + thickness:.3g}) µm", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def slice_with_chords(X, faces, L, z0, path, n_lines=40, title=None, dpi=150, gap=None):
    """PNG of the section z = z0 with the chords (pores) of ``n_lines`` lines along x and along y drawn on it,
    coloured by length; the parts of the lines in contact gaps (not pores, :mod:`userrbc.gel.pores`) in red,
    lines that meet no cell thin grey."""
    plt = _plt()
    from matplotlib.collections import LineCollection
    from . import pores

    L = np.broadcast_to(np.asarray(L, float), (3,))
    X = np.asarray(X, float)
    seg, owner = pores.slice_sections(X, faces, L, z0)
    ps = pores.pore_chords(X, faces, L, z_values=[z0], n_lines=n_lines, gap=gap)
    raw = pores.pore_chords(X, faces, L, z_values=[z0], n_lines=n_lines, gap=0) if ps.gap > 0 else None
    fig, ax = plt.subplots(figsize=(6.6, 6))
    col = cell_colours(len(X))
    if len(seg):
        for sx in (-1, 0, 1):
            for sy in (-1, 0, 1):
                ax.add_collection(LineCollection(seg + np.array([sx * L[0], sy * L[1]]), colors=col[owner],
                                                 linewidths=1.5))
    # chords, split where they wrap around the box
    def pieces_of(sample, keep):
        out = []
        for l, d, pos, st in zip(sample.length[keep], sample.direction[keep], sample.line_pos[keep],
                                 sample.start[keep]):
            a = int(d)
            for p0, p1 in [(st, min(st + l, L[a]))] + ([(0.0, st + l - L[a])] if st + l > L[a] else []):
                out.append([(p0, pos), (p1, pos)] if a == 0 else [(pos, p0), (pos, p1)])
        return out

    if raw is not None:        # the cells-only chords under the pores: what shows red is contact gap
        empty = {(int(d), round(float(p), 9)) for d, p in zip(ps.direction[ps.spanning], ps.line_pos[ps.spanning])}
        keep = np.array([not (sp and (int(d), round(float(p), 9)) in empty)
                         for d, p, sp in zip(raw.direction, raw.line_pos, raw.spanning)], bool)
        ax.add_collection(LineCollection(pieces_of(raw, keep), colors="red", linewidths=1.2, alpha=0.9))
    if ps.spanning.any():
        ax.add_collection(LineCollection(pieces_of(ps, ps.spanning), colors="0.75", linewidths=0.4))
    lines, lens = [], []
    fin = ~ps.spanning
    for l, d, pos, st in zip(ps.length[fin], ps.direction[fin], ps.line_pos[fin], ps.start[fin]):
        a = int(d)
        Lx = L[a]
        pieces = [(st, min(st + l, Lx))]
        if st + l > Lx:
            pieces.append((0.0, st + l - Lx))
        for p0, p1 in pieces:
            if a == 0:
                lines.append([(p0, pos), (p1, pos)])
            else:
                lines.append([(pos, p0), (pos, p1)])
            lens.append(l)
    if lines:
        import matplotlib as mpl
        norm = mpl.colors.Normalize(vmin=0, vmax=max(1e-9, float(np.percentile(ps.length[fin], 95))))
        lc = LineCollection(lines, cmap="viridis", norm=norm, linewidths=0.8, alpha=0.85)
        lc.set_array(np.array(lens))
        ax.add_collection(lc)
        fig.colorbar(lc, ax=ax, label="chord length l (µm)", fraction=0.046, pad=0.04)
    ax.set_xlim(0, L[0])
    ax.set_ylim(0, L[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x (µm)")
    ax.set_ylabel("y (µm)")
    ax.set_title(title or f"slice z = {z0:.3g} µm: {int(fin.sum())} chords, <l> = {ps.mean():.3g} µm, "
                          f"{int(ps.spanning.sum())} lines meet no cell; red: contact gaps", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def series_with_error(x, y, stats, path, xlabel="step", ylabel="", title=None, dpi=150):
    """PNG of a time series with what :func:`userrbc.gel.stats.series_error` made of it: the transient cut
    (grey), the mean of the rest ± its error (band), and whether it still drifts."""
    plt = _plt()
    x, y = np.asarray(x, float), np.asarray(y, float)
    fig, ax = plt.subplots(figsize=(6, 3.6))
    t0 = int(stats.get("t0", 0))
    ax.plot(x[:t0 + 1], y[:t0 + 1], color="0.6", lw=0.8, label="transient (MSER)")
    ax.plot(x[t0:], y[t0:], color="C0", lw=0.8, label="kept")
    m, e = stats.get("mean", np.nan), stats.get("sem", np.nan)
    if np.isfinite(m) and len(x) > t0:
        ax.axhline(m, color="C3", lw=1, label=f"mean {m:.4g} ± {e:.2g}")
        if np.isfinite(e):
            ax.fill_between([x[t0], x[-1]], m - e, m + e, color="C3", alpha=0.25, lw=0)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title or f"tau_int = {stats.get('tau_int', np.nan):.3g} samples, n_eff = "
                          f"{stats.get('n_eff', np.nan):.3g}, drift p = {stats.get('drift_p', np.nan):.2g}"
                          + (" (DRIFTING)" if stats.get("drifting") else ""), fontsize=8)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def pore_distributions(series: dict, path, bins=None, title="pore-size distributions", logy=True, dpi=150):
    """PNG of chord-length densities: ``series`` = {label: lengths}."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4.2))
    allmax = max([float(np.max(v)) for v in series.values() if len(v)] + [1.0])
    if bins is None:
        bins = np.linspace(0, allmax, 60)
    for lab, v in series.items():
        if len(v) == 0:
            continue
        h, e = np.histogram(v, bins=bins, density=True)
        c = 0.5 * (e[1:] + e[:-1])
        ax.plot(c[h > 0], h[h > 0], "-o", ms=2.5, lw=1, label=f"{lab} (<l> = {np.mean(v):.2f} µm)")
    ax.set_xlabel("pore size l (µm)")
    ax.set_ylabel("probability density (1/µm)")
    if logy:
        ax.set_yscale("log")
    ax.set_title(title)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def _series(rows, x, y, yerr=None, group="group"):
    """{group: (x, y, error bar)}; the error bar is the 95 % interval over replicas (``<y>_ci95``) when there is
    one, else the within-run error ``yerr``."""
    out = {}
    for r in rows:
        if r.get(x) is None or r.get(y) is None:
            continue
        if not (np.isfinite(r[x]) and np.isfinite(r[y])):
            continue
        ci = r.get(y + "_ci95", np.nan)
        e = ci if isinstance(ci, (int, float)) and np.isfinite(ci) else (r.get(yerr, np.nan) if yerr else np.nan)
        out.setdefault(r.get(group, ""), []).append((r[x], r[y], e))
    return {k: np.array(sorted(v)) for k, v in out.items()}


def _errplot(ax, data, xlabel, ylabel, fit=None):
    for lab, a in sorted(data.items()):
        err = a[:, 2] if np.isfinite(a[:, 2]).any() else None
        ax.errorbar(a[:, 0], a[:, 1], yerr=err, fmt="-o", ms=4, capsize=2, label=lab)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if data:
        ax.legend(fontsize=7)


def sweep_plots(rows, outdir, fits=None, dpi=150):
    """Figures over a sweep table (list of dicts with group, eps, k, k_err, mean_l, sem_l, p_phi, ...)."""
    plt = _plt()
    os.makedirs(outdir, exist_ok=True)
    made = {}
    specs = [("k_eps.png", "eps", "k", "k_err", "ε (kBT)", "permeability k (µm²)"),
             ("l_eps.png", "eps", "mean_l", "sem_l", "ε (kBT)", "<l> (µm)"),
             ("l_oblique_eps.png", "eps", "mean_l_oblique", "sem_l_oblique", "ε (kBT)",
              "<l> on oblique lines (µm)"),
             ("pphi_eps.png", "eps", "p_phi", "p_phi_sem", "ε (kBT)", "percolation probability p_φ"),
             ("xi_eps.png", "eps", "correlation_length", None, "ε (kBT)", "void correlation length ξ (µm)")]
    for name, x, y, ye, xl, yl in specs:
        data = _series(rows, x, y, ye)
        if not data:
            continue
        fig, ax = plt.subplots(figsize=(5, 3.8))
        _errplot(ax, data, xl, yl)
        fig.tight_layout()
        p = os.path.join(outdir, name)
        fig.savefig(p, dpi=dpi)
        plt.close(fig)
        made[name] = p
    data = _series(rows, "mean_l", "k", "k_err")
    if data:
        fig, ax = plt.subplots(figsize=(5, 3.8))
        _errplot(ax, data, "<l> (µm)", "permeability k (µm²)")
        notes = []
        for lab, f in (fits or {}).items():
            if lab in data and np.isfinite(f.get("B", np.nan)):
                l = np.linspace(0, 1.1 * data[lab][:, 0].max(), 100)
                ax.plot(l, f["A"] + f["B"] * l ** 2, "--", lw=1,
                        label=f"{lab}: k = {f['A']:.3g}±{f['A_err']:.2g} + ({f['B']:.3g}±{f['B_err']:.2g}) <l>²")
            elif lab in data and f.get("refused"):
                notes.append(f"{lab}: no fit ({f['refused'][:70]}...)" if len(f["refused"]) > 70
                             else f"{lab}: no fit ({f['refused']})")
        if notes:
            ax.text(0.02, 0.02, "\n".join(notes), transform=ax.transAxes, fontsize=6, va="bottom")
        ax.legend(fontsize=7)
        fig.tight_layout()
        p = os.path.join(outdir, "k_l.png")
        fig.savefig(p, dpi=dpi)
        plt.close(fig)
        made["k_l.png"] = p
    return made


def movie(frames, out, fps=10, ffmpeg=None):
    """Join image files into an H.264 MP4.  ``frames``: a glob pattern or a list of paths, ordered by the last
    number in the file name (LAMMPS ``dump image`` writes the step there).  Returns ``out`` or raises
    FileNotFoundError when there are no frames or no ffmpeg."""
    files = sorted(glob.glob(frames)) if isinstance(frames, str) else list(frames)
    if not files:
        raise FileNotFoundError(f"no image frames match {frames}")

    def key(p):
        m = re.findall(r"(\d+)", os.path.basename(p))
        return int(m[-1]) if m else 0

    files.sort(key=key)
    exe = ffmpeg or shutil.which("ffmpeg") or ("/usr/bin/ffmpeg" if os.path.exists("/usr/bin/ffmpeg") else None)
    if exe is None:
        raise FileNotFoundError("ffmpeg not found (Debian: /usr/bin/ffmpeg)")
    ext = os.path.splitext(files[0])[1]
    with tempfile.TemporaryDirectory() as tmp:
        for i, f in enumerate(files):
            os.symlink(os.path.abspath(f), os.path.join(tmp, f"frame{i:06d}{ext}"))
        cmd = [exe, "-y", "-loglevel", "error", "-framerate", str(fps), "-i", os.path.join(tmp, f"frame%06d{ext}"),
               "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p", out]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise OSError(f"ffmpeg failed: {r.stderr.strip()[:300]}")
    return out
