"""Figures of the ESR tools (matplotlib, Agg backend): Figs. 2, 3, 5 analogues."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

__all__ = ["plot_model", "plot_fits", "plot_parameter_table", "plot_network_summary", "plot_predictions",
           "plot_cuvette_heights"]


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_model(model, t, h_closed, h_ode, path):
    """Delta h/h0 (closed form, ODE, asymptotes) against t and speed against phi."""
    h0 = model.phys.h0
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.plot(t / 60, (h0 - h_closed) / h0, "-", label="closed form (FinalEq)")
    a.plot(t[::max(1, t.size // 40)] / 60, ((h0 - h_ode) / h0)[::max(1, t.size // 40)], "o", ms=3, mfc="none",
           label="ODE (VelOne)")
    late = t > model.gel.t0
    a.plot(t[late] / 60, model.dh_short(t[late]) / h0, ":", label="short-time (dilute) asymptote")
    a.plot(t[late] / 60, (h0 - model.h_m - model.dh_long(t[late])) / h0, "--", label="long-time asymptote")
    a.axhline(1 - model.h_m / h0, color="gray", lw=0.5)
    a.set_ylim(-0.02, 1.05 * (1 - model.h_m / h0) + 0.02)
    a.set_xlabel("t (min)")
    a.set_ylabel(r"$\Delta h/h_0$")
    a.legend(fontsize=7)
    phi = np.linspace(model.phys.phi0, model.gel.phim, 200)
    b.plot(phi, 1e6 * model.velocity(phi))
    b.plot([model.phys.phi0], [1e6 * model.v0], "o", label=f"v0 = {1e6 * model.v0:.3g} um/s")
    b.set_xlabel(r"$\phi$")
    b.set_ylabel(r"$-dh/dt$ (um/s)")
    b.set_yscale("log")
    b.legend(fontsize=7)
    fig.suptitle(f"gamma={model.gel.gamma:g}, phi_m={model.gel.phim:g}, t0={model.gel.t0:g} s, "
                 f"h0={1e3 * h0:g} mm", fontsize=9)
    _save(fig, path)


def plot_fits(series, fits, speeds, path):
    """Fig. 2: (a) data and fitted Delta h/h0 vs t, (b) spline speed and model speed vs phi."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for k, (s, r, sp) in enumerate(zip(series, fits, speeds)):
        col = f"C{k % 10}"
        h0 = 1e3 * r.h0
        lab = s.name + (f" ({r.fibrinogen:g} mg/dl)" if r.fibrinogen is not None else "")
        a.plot(s.t_s / 60, (h0 - s.h_mm) / h0, ".", ms=3, color=col, label=lab)
        tt = np.linspace(s.t_s[0], s.t_s[-1], 400)
        a.plot(tt / 60, (h0 - 1e3 * r.model().height(tt)) / h0, "-", color=col, lw=1.2)
        if sp is not None:
            b.plot(sp["phi"], 1e6 * sp["v_spline"], "o", ms=2.5, mfc="none", color=col)
            b.plot(sp["phi"], 1e6 * sp["v_model"], "-", color=col)
    a.set_xlabel("t (min)")
    a.set_ylabel(r"$\Delta h/h_0$")
    a.legend(fontsize=7)
    b.set_xlabel(r"$\phi = \phi_0 h_0/h$")
    b.set_ylabel(r"$-dh/dt$ (um/s)")
    b.set_yscale("log")
    b.set_title("symbols: smoothing spline of data; lines: Eq. VelOne with fit", fontsize=8)
    _save(fig, path)


def plot_parameter_table(rows, path):
    """Fig. 3: v0, gamma, phi_m, t0 against fibrinogen with 1-sigma error bars."""
    fig, axs = plt.subplots(2, 2, figsize=(8, 6))
    x = np.array([np.nan if r["fibrinogen_mgdl"] is None else r["fibrinogen_mgdl"] for r in rows], float)
    if np.all(np.isnan(x)):
        x = np.arange(len(rows), dtype=float)
        xl = "sample index (no fibrinogen given)"
    else:
        xl = "fibrinogen (mg/dl)"
    for ax, (key, skey, lab) in zip(axs.ravel(), [("v0_um_s", "sigma_v0_um_s", "v0 (um/s)"),
                                                  ("gamma", "sigma_gamma", r"$\gamma$"),
                                                  ("phim", "sigma_phim", r"$\phi_m$"),
                                                  ("t0_s", "sigma_t0_s", "t0 (s)")]):
        ax.errorbar(x, [r[key] for r in rows], yerr=[r[skey] for r in rows], fmt="o", capsize=3)
        ax.set_xlabel(xl)
        ax.set_ylabel(lab)
    _save(fig, path)


def plot_network_summary(rows, results, path):
    """Fig. 5: mean pore size against fibrinogen, bars = SD between images."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    fib = [np.nan if r["fibrinogen_mgdl"] is None else r["fibrinogen_mgdl"] for r in rows]
    sd = [0 if not np.isfinite(r["sd_between_images_um"]) else r["sd_between_images_um"] for r in rows]
    a.errorbar(fib, [r["mean_size_um"] for r in rows], yerr=sd, fmt="o", capsize=3)
    a.set_xlabel("fibrinogen (mg/dl)")
    a.set_ylabel("mean pore size sqrt(area) (um)")
    for res in results:
        b.hist(res.sizes_um, bins=20, histtype="step", label=res.name)
    b.set_xlabel("pore size (um)")
    b.set_ylabel("count")
    if len(results) <= 8:
        b.legend(fontsize=6)
    _save(fig, path)


def plot_predictions(preds, path, paper=None, title=None):
    """Predicted plasma-layer height against time for several fibrinogen levels; with ``paper`` (the
    PhysicalParams of the predictions) also the h(t) of the paper's fitted parameters, dashed."""
    from .model import CollapseModel, PAPER_SETS
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for n, p in enumerate(preds):
        c = f"C{n % 10}"
        ax.plot(p["t_s"] / 60, p["h0_mm"] - p["h_mm"], color=c,
                label=f"{p['fibrinogen_mgdl']:g} mg/dl: eps={p['eps_kbt']:.2f} kBT, gamma={p['gamma']:.3g}, "
                      f"ESR={p['westergren_1h_mm']:.1f} mm/h")
    if paper is not None:
        t = preds[0]["t_s"] if preds else np.linspace(0.0, 3 * 3600.0, 181)
        same = {float(p["fibrinogen_mgdl"]): n for n, p in enumerate(preds)}
        for n, fib in enumerate(sorted(PAPER_SETS)):
            m = CollapseModel(PAPER_SETS[fib], paper)
            c = f"C{same[float(fib)] % 10}" if float(fib) in same else f"C{(n + len(preds)) % 10}"
            ax.plot(t / 60, 1e3 * (m.phys.h0 - m.height(t)), color=c, ls="--", lw=1.2,
                    label=f"paper fit {fib} mg/dl: gamma={PAPER_SETS[fib].gamma:g}, phi_m={PAPER_SETS[fib].phim:g}, "
                          f"ESR={m.westergren_mm(3600.0):.1f} mm/h")
    ax.axvline(60, color="gray", lw=0.6, ls="--")
    ax.set_xlabel("t (min)")
    ax.set_ylabel(r"plasma layer $\Delta h$ (mm)")
    if title:
        ax.set_title(title, fontsize=7)
    ax.legend(fontsize=6.5)
    _save(fig, path)


def plot_cuvette_heights(seq, path):
    fig, ax = plt.subplots(figsize=(6, 4))
    for k in range(seq.h_mm.shape[1]):
        ax.plot(seq.t_s / 60, seq.h_mm[:, k], ".-", ms=3, label=f"cuvette {k + 1}")
    ax.set_xlabel("t (min)")
    ax.set_ylabel("interface height h (mm)")
    ax.legend(fontsize=7)
    _save(fig, path)
