"""The range-extender scooter's strategy comparison: SOC, generator power and
battery current over time per strategy (tables/<name>_traces.h5, one group
per strategy), and the fuel of every strategy as bars with the dynamic-
programming bound as a line when a `dp` row exists (<name>_experiments.json)."""
from __future__ import annotations

import json
import textwrap
from pathlib import Path

import h5py
import matplotlib.pyplot as plt
import numpy as np

from .common import Figure, attr, decimate_minmax, label, read, skipped, to_svg

ZOOM_S = 1800.0  # the detail window, s: long enough for several ECE-15 cycles (195 s each)
MEAN_S = 300.0   # whole-run view: power and current as means over consecutive windows of this length, s


def _window_means(t: np.ndarray, *ys: np.ndarray):
    """Means of each series over consecutive windows of MEAN_S (time at the window's middle)."""
    k = np.floor((t - t[0]) / MEAN_S).astype(int)
    counts = np.bincount(k)
    ok = counts > 0
    mid = (np.bincount(k, weights=t) / np.maximum(counts, 1))[ok]
    return (mid,) + tuple((np.bincount(k, weights=y) / np.maximum(counts, 1))[ok] for y in ys)


def hybrid_rows(experiments: Path):
    """The experiment-2 (hybrid) rows of the comparison, in the file's order; [] when absent."""
    if not experiments.is_file():
        return []
    d = json.loads(experiments.read_text())
    rows = d.get("experiment_2_hybrid", [])
    return [r for r in rows if isinstance(r, dict) and "strategy" in r]


def _traces(path: Path, wanted):
    """{strategy: (time, soc, genset power, battery current, units)} of the groups named in wanted (all when empty)."""
    out = {}
    with h5py.File(path, "r") as f:
        names = [n for n in wanted if n in f] if wanted else sorted(f.keys())
        for n in names:
            g = f[n]
            if not isinstance(g, h5py.Group) or "soc_pct" not in g:
                continue
            out[n] = (read(g, "time_s"), read(g, "soc_pct"), read(g, "genset_power_W"), read(g, "battery_current_A"),
                      attr(g, "description", ""))
    return out


def make_traces(traces: Path, experiments: Path, name: str):
    title = f"{name}: strategies over time"
    fig_ids = (f"{name}-traces", f"{name}-traces-zoom")
    if not traces.is_file():
        reason = f"{traces.name} not found (calforge run writes it)"
        return [skipped(fig_ids[0], title, reason), skipped(fig_ids[1], title + " (detail)", reason)]
    wanted = [r["strategy"] for r in hybrid_rows(experiments)]
    tr = _traces(traces, wanted)
    if not tr:
        reason = f"{traces.name} holds no trace of the strategies {wanted}"
        return [skipped(fig_ids[0], title, reason), skipped(fig_ids[1], title + " (detail)", reason)]
    figs = []
    for fig_id, zoom in zip(fig_ids, (False, True)):
        fig, axs = plt.subplots(3, 1, figsize=(11.0, 7.0), sharex=True)
        t_end = 0.0
        for k, (strategy, (t, soc, pg, ib, _)) in enumerate(tr.items()):
            colour = f"C{k % 8}"
            if zoom:
                sel = t.values <= ZOOM_S
                tt, sc, p, i = t.values[sel], soc.values[sel], pg.values[sel] / 1000.0, ib.values[sel]
                tp = tt
            else:
                tt, sc = decimate_minmax(t.values, soc.values, max_points=3000)
                tp, p, i = _window_means(t.values, pg.values / 1000.0, ib.values)
            t_end = max(t_end, float(tt[-1]))
            axs[0].plot(tt, sc, color=colour, lw=0.9, label=strategy, rasterized=True)
            axs[1].plot(tp, p, color=colour, lw=0.9 if zoom else 1.3, alpha=0.85, rasterized=True)
            axs[2].plot(tp, i, color=colour, lw=0.9 if zoom else 1.3, alpha=0.85, rasterized=True)
        axs[0].set_ylabel(label("SOC", soc.unit))
        axs[1].set_ylabel(label("generator power", "kW") + ("" if zoom else f"\n{MEAN_S:g} s mean"))
        axs[2].set_ylabel(label("battery current", ib.unit) + ("" if zoom else f"\n{MEAN_S:g} s mean"))
        axs[2].set_xlabel(label("time", t.unit))
        axs[2].set_xlim(0.0, t_end)
        axs[0].legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=len(tr), frameon=False)
        axs[0].set_title(f"first {ZOOM_S:g} s" if zoom else "whole run", loc="left")
        fig.align_ylabels(axs)
        fig.tight_layout()
        run = next(iter(tr.values()))[4]
        what = (f"the first {ZOOM_S:g} s (every step)" if zoom else
                f"the whole run (SOC thinned to the minimum and maximum of each time bucket for drawing, peaks kept; "
                f"power and current as means over consecutive {MEAN_S:g} s windows, the step-by-step detail is the next figure)")
        caption = (f"{run.split('(experiment')[0].strip() or name}, experiment 2 (hybrid), strategies "
                   f"{', '.join(tr)}: battery SOC ({soc.unit}), generator electrical output (kW) and battery current "
                   f"({ib.unit}, > 0 discharge), over {what}. Source: {traces.name}.")
        figs.append(Figure(fig_id=fig_id, title=title + (" (detail)" if zoom else ""), caption=caption,
                           svg=to_svg(fig, fig_id)))
    return figs


def make_fuel(experiments: Path, name: str) -> Figure:
    fig_id = f"{name}-fuel"
    title = f"{name}: fuel per strategy"
    rows = hybrid_rows(experiments)
    if not rows:
        return skipped(fig_id, title, f"{experiments.name} not found or without experiment-2 rows")
    names = [r["strategy"] for r in rows]
    fuel = np.array([float(r["fuel_g"]) for r in rows])
    corr = np.array([float(r.get("fuel_soc_corrected_g", np.nan)) for r in rows])
    x = np.arange(len(rows))
    fig, ax = plt.subplots(figsize=(8.0, 3.8))
    b1 = ax.bar(x - 0.2, fuel, 0.4, label="fuel burnt (starts included)", color="#8c564b")
    b2 = ax.bar(x + 0.2, corr, 0.4, label="fuel corrected to the start SOC", color="#e0a060")
    for bars in (b1, b2):
        ax.bar_label(bars, fmt="%.0f", fontsize=7, padding=2)
    dp = next((r for r in rows if r["strategy"] == "dp"), None)
    if dp is not None:
        bound = float(dp.get("fuel_soc_corrected_g", dp["fuel_g"]))
        ax.axhline(bound, color="black", ls="--", lw=1.2, label=f"DP bound {bound:.0f} g")
    ax.set_xticks(x, names)
    ax.set_ylabel(label("fuel", "g"))
    ax.set_ylim(0.0, 1.15 * float(np.nanmax(np.concatenate([fuel, corr]))))
    ax.legend(loc="upper left", ncol=3 if dp is not None else 2, fontsize=7.5)
    r0 = rows[0]
    ax.set_title(f"experiment 2: {r0.get('repeat', '?')} × {r0.get('cycle', '?')}, grade {r0.get('grade_pct', '?')} %, "
                 f"{float(r0.get('distance_km', np.nan)):.1f} km", loc="left")
    ax.grid(axis="x", visible=False)
    fig.tight_layout()
    caption = (f"Fuel (g) of each strategy over experiment 2 ({experiments.name}): burnt (fuel_g, engine starts included) and "
               "corrected to the starting SOC (fuel_soc_corrected_g: the charge left in or taken from the battery valued "
               "at the genset's best efficiency). "
               + (f"The dashed line is the dynamic-programming optimum (dp row, corrected fuel): no causal strategy can "
                  f"do better on this cycle." if dp is not None else
                  "No dynamic-programming row in this comparison, so no bound is drawn."))
    return Figure(fig_id=fig_id, title=title, caption=caption, svg=to_svg(fig, fig_id))


def _comparison_runs(comparison: Path):
    """The runs of <name>_comparison.json as (part, run) pairs, training first,
    and the causal strategies in first-seen order (DP excluded); or a reason
    the figure is skipped (the third value, empty when the runs are there)."""
    if not comparison.is_file():
        return [], [], f"{comparison.name} not found (calforge run writes it with the tuned system)"
    d = json.loads(comparison.read_text())
    runs = [(part, r) for part in ("training", "validation") for r in d.get(part, [])
            if isinstance(r, dict) and r.get("strategies")]
    if not runs:
        return [], [], f"{comparison.name} has no training or validation runs"
    strategies = []
    for _, r in runs:
        strategies += [s["strategy"] for s in r["strategies"] if s["strategy"] != "dp" and s["strategy"] not in strategies]
    return runs, strategies, ""


def make_comparison_fuel(comparison: Path, name: str) -> Figure:
    """<name>_comparison.json (the tuner's training and validation runs, every
    strategy on each): SOC-corrected fuel per strategy and run, the DP optimum
    of each run as a dashed line over its group."""
    fig_id = f"{name}-comparison-fuel"
    title = f"{name}: fuel per strategy on the tuning runs"
    runs, strategies, missing = _comparison_runs(comparison)
    if missing:
        return skipped(fig_id, title, missing)
    width = 0.8 / max(1, len(strategies))
    fig, ax = plt.subplots(figsize=(max(8.0, 1.6 * len(runs) + 3.0), 4.2))
    dp_drawn = False
    for g, (part, r) in enumerate(runs):
        by = {s["strategy"]: s for s in r["strategies"]}
        for k, s in enumerate(strategies):
            if s in by:
                v = float(by[s].get("fuel_soc_corrected_g", by[s].get("fuel_g", np.nan)))
                xk = g - 0.4 + width * (k + 0.5)
                unmet = float(by[s].get("unmet_energy_J", 0.0) or 0.0)
                if unmet > 0:
                    # The run did not deliver its demand (e.g. battery-only, flat
                    # battery): its fuel is not comparable with the DP bound.
                    # Drawn hollow and hatched, with the undelivered energy.
                    ax.bar(xk, v, width, facecolor="none", edgecolor=f"C{k % 8}", hatch="///",
                           label=(s + " (demand not met)") if g == 0 else None)
                    amount = f"{unmet / 3.6e6:.1f} kWh" if unmet >= 3.6e5 else f"{unmet / 1e3:.1f} kJ"
                    ax.annotate(f"{amount}\nnot delivered", (xk, v), textcoords="offset points",
                                xytext=(0, 3), ha="center", fontsize=6)
                else:
                    ax.bar(xk, v, width, color=f"C{k % 8}", label=s if g == 0 else None)
        if "dp" in by:
            v = float(by["dp"].get("fuel_soc_corrected_g", by["dp"].get("fuel_g", np.nan)))
            ax.hlines(v, g - 0.45, g + 0.45, colors="black", linestyles="--", lw=1.4,
                      label="DP optimum" if not dp_drawn else None)
            dp_drawn = True
    # Run descriptions are long ("30 x wmtc_part1, grade 2 %, ..."): wrapped
    # at the commas so neighbouring tick labels do not run into each other.
    ax.set_xticks(np.arange(len(runs)),
                  [part + "\n" + "\n".join(textwrap.wrap(r.get("run", ""), 28)) for part, r in runs], fontsize=7)
    ax.set_ylabel(label("SOC-corrected fuel", "g"))
    ax.grid(axis="x", visible=False)
    ax.legend(fontsize=7.5, ncol=min(6, len(strategies) + 1), loc="lower center", bbox_to_anchor=(0.5, 1.0),
              frameon=False)
    fig.tight_layout()
    caption = (f"SOC-corrected fuel (g) of every strategy on each of the tuner's runs ({comparison.name}: training runs, "
               "the tuner's objective, and validation runs it never saw). "
               + ("The dashed line over each group is that run's dynamic-programming optimum, the bound no causal "
                  "strategy can beat." if dp_drawn else "No DP row in this file, so no bound is drawn."))
    return Figure(fig_id=fig_id, title=title, caption=caption, svg=to_svg(fig, fig_id))


def make_comparison_gap(comparison: Path, name: str) -> Figure:
    """<name>_comparison.json: the gap to the DP optimum (%, SOC-corrected fuel)
    of every causal strategy on every training and validation run, as a
    heat map (runs x strategies) with the numbers written in the cells; the
    best causal strategy of each run is framed. A strategy that did not
    deliver all of its run's demand (battery only; a battery current limit
    with the generator off) is not
    comparable with the bound: their cells are hatched, the number marked
    with * and never framed as the best."""
    fig_id = f"{name}-comparison-gap"
    title = f"{name}: gap to the DP optimum per run and strategy"
    runs, strategies, missing = _comparison_runs(comparison)
    if missing:
        return skipped(fig_id, title, missing)
    gap = np.full((len(runs), len(strategies)), np.nan)
    unmet = np.zeros((len(runs), len(strategies)), dtype=bool)
    for i, (_, r) in enumerate(runs):
        for s in r["strategies"]:
            if s["strategy"] in strategies:
                k = strategies.index(s["strategy"])
                gap[i, k] = float(s.get("gap_to_dp_pct", np.nan))
                unmet[i, k] = float(s.get("unmet_energy_J", 0.0) or 0.0) > 0
    fig, ax = plt.subplots(figsize=(max(7.0, 0.9 * len(strategies) + 3.5), 0.55 * len(runs) + 1.8))
    # Colour saturates at 20 %: the interesting differences are a few per cent.
    im = ax.imshow(np.clip(gap, 0, 20), cmap="viridis_r", vmin=0, vmax=20, aspect="auto")
    for i in range(len(runs)):
        row = np.where(unmet[i], np.nan, gap[i])
        best = int(np.nanargmin(row)) if np.isfinite(row).any() else -1
        for k in range(len(strategies)):
            if not np.isfinite(gap[i, k]):
                continue
            if unmet[i, k]:
                ax.add_patch(plt.Rectangle((k - 0.5, i - 0.5), 1, 1, facecolor="white", edgecolor="grey",
                                           hatch="///", lw=0))
            ax.text(k, i, f"{gap[i, k]:+.1f}" + ("*" if unmet[i, k] else ""), ha="center", va="center", fontsize=7,
                    color="white" if gap[i, k] > 10 and not unmet[i, k] else "black")
        if best >= 0:
            ax.add_patch(plt.Rectangle((best - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="red", lw=1.6))
    ax.set_xticks(np.arange(len(strategies)), strategies, fontsize=7.5, rotation=30, ha="right")
    ax.set_yticks(np.arange(len(runs)), [f"{part}: {r.get('run', '')[:44]}" for part, r in runs], fontsize=7)
    ax.grid(False)
    fig.colorbar(im, ax=ax, label=label("gap to DP", "%"), shrink=0.9)
    fig.tight_layout()
    caption = (f"Gap to the dynamic-programming optimum, 100 (fuel - fuel_DP) / fuel_DP on SOC-corrected fuel, of every "
               f"causal strategy on each of the tuner's runs ({comparison.name}; training runs are the tuner's "
               "objective, validation runs it never saw). The red frame marks each run's best causal strategy; "
               "hatched cells marked * did not deliver all of the run's demand (battery only, or a battery current "
               "limit while the generator was off), so their fuel is not comparable with the bound. "
               "Colours saturate at 20 %.")
    return Figure(fig_id=fig_id, title=title, caption=caption, svg=to_svg(fig, fig_id))
