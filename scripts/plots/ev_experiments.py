"""The thesis's EV experiments (<name>_experiments.json of `calforge ev
experiments`, SPEC A.11): the active/passive ratio of recovered energy on
every stop and cycle, and what the optimal regen table buys over the motor's
generating-torque curve alone (recovered energy and the battery's largest
charge current against its limit)."""
from __future__ import annotations

import json
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from .common import Figure, label, skipped, to_svg


def _rows(experiments: Path):
    if not experiments.is_file():
        raise OSError(f"{experiments.name} not found")
    d = json.loads(experiments.read_text())
    return d.get("stops", []), d.get("cycles", []), d.get("table_value", [])


def make(experiments: Path, name: str) -> Figure:
    fig_id = f"ev-experiments-{name}"
    title = f"{name}: active vs passive braking, and what the regen table buys"
    try:
        stops, cycles, value = _rows(experiments)
    except OSError as e:
        return skipped(fig_id, title, str(e))
    if not stops or not value:
        return skipped(fig_id, title, f"{experiments.name}: no stop rows or no table_value rows "
                                      "(written by an older calforge?)")
    # Ratio per experiment: one value per (stop) pair and per cycle (both rows carry it).
    names, ratio = [], []
    for r in stops:
        if r["braking"] == "active":
            names.append(f"{r['from_speed_kmh']:.0f} km/h, {r['stop_duration_s']:.0f} s")
            ratio.append(np.nan if r["e_reg_active_over_passive"] is None else float(r["e_reg_active_over_passive"]))
    for r in cycles:
        if r["braking"] == "active":
            names.append(r["cycle"])
            ratio.append(np.nan if r["e_reg_active_over_passive"] is None else float(r["e_reg_active_over_passive"]))
    runs = [r["run"] for r in value if r["limit"] == "regen_table"]

    def col(limit, key):
        return np.array([float(r[key]) for r in value if r["limit"] == limit])

    fig, (a0, a1, a2) = plt.subplots(1, 3, figsize=(13.0, 3.8), gridspec_kw={"width_ratios": [1.6, 1.0, 1.0]})
    x = np.arange(len(names))
    bars = a0.bar(x, ratio, 0.6, color="#1f77b4")
    a0.bar_label(bars, fmt="%.1f", fontsize=7, padding=2)
    a0.set_xticks(x, names, fontsize=6.5, rotation=40, ha="right")
    a0.set_ylabel(label("E_reg active / passive", "-"))
    a0.set_ylim(0.0, 1.18 * float(np.nanmax(ratio)) if np.isfinite(np.nanmax(ratio)) else 1.0)
    a0.set_title("recovered energy, active / passive", loc="left")
    a0.grid(axis="x", visible=False)

    xr = np.arange(len(runs))
    short = [r.replace("_capped_", " capped ").replace("stop_", "stop ").replace("kmh_", " km/h, ").replace("kmh", " km/h")
             for r in runs]
    for ax, key, unit, what in ((a1, "e_reg_J", "kJ", "E_reg"), (a2, "charge_current_max_A", "A", "largest charge current")):
        scale = 1e-3 if unit == "kJ" else 1.0
        t = col("regen_table", key) * scale
        c = col("generating_curve", key) * scale
        ax.bar(xr - 0.2, t, 0.4, label="regen table", color="#2ca02c")
        ax.bar(xr + 0.2, c, 0.4, label="generating curve alone", color="#d62728")
        ax.set_xticks(xr, short, fontsize=6.5, rotation=40, ha="right")
        ax.set_ylabel(label(what, unit))
        ax.grid(axis="x", visible=False)
    limit = float(value[0]["charge_current_limit_A"])
    a2.axhline(limit, color="black", ls="--", lw=1.0, label=f"charge-current limit {limit:.0f} A")
    over = col("generating_curve", "over_charge_current_s")
    for i, s in enumerate(over):
        if s > 0:
            a2.annotate(f"{s:.2f} s over", (i + 0.2, col("generating_curve", "charge_current_max_A")[i]),
                        ha="center", va="bottom", fontsize=6.5)
    a1.set_title("what the table buys: E_reg", loc="left")
    a2.set_title("... and the battery's charge current", loc="left")
    a2.set_ylim(0.0, 1.25 * max(limit, float(np.max(col("generating_curve", "charge_current_max_A")))))
    a2.legend(loc="upper right", fontsize=6.5)
    fig.tight_layout()
    caption = (f"From {experiments.name}. Left: energy recovered with active (regen first) braking over passive "
               "braking (the fixed brake power ratio of SPEC A.6) on every constant-slope stop (energy over the "
               "stop) and drive cycle (whole cycle). Middle and right: active braking limited by the optimal "
               "regen table or by the motor's generating-torque curve alone (what a controller without the table "
               "knows): recovered energy and the battery's largest charge current. Where the two recover the same "
               "the battery limits do not bind; where the curve recovers more it does so by charging above the "
               "limit (dashed line) for the time marked.")
    return Figure(fig_id=fig_id, title=title, caption=caption, svg=to_svg(fig, fig_id))


def make_temperature(experiments: Path, name: str) -> Figure:
    """Items 5 and 6 of the experiments (issue 21): the pack's heat and
    temperature rise at 0 / 25 / 41 C ambient, and what the regen table's
    temperature axis buys on a cold pack at high SOC."""
    fig_id = f"ev-temperature-{name}"
    title = f"{name}: battery temperature, and what the table's temperature axis buys"
    if not experiments.is_file():
        return skipped(fig_id, title, f"{experiments.name} not found")
    d = json.loads(experiments.read_text())
    rows, axis = d.get("battery_temperature", []), d.get("temperature_axis_value", [])
    if not rows:
        return skipped(fig_id, title, f"{experiments.name}: no battery_temperature rows (a cell file without a "
                                      "thermal model, or an older calforge)")
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(12.0, 3.9))
    runs = sorted({r["run"] for r in rows}, key=lambda s: (not s.startswith("ftp"), s))
    ambients = sorted({float(r["ambient_C"]) for r in rows})
    width = 0.8 / (2 * len(runs))
    for i, run in enumerate(runs):
        for j, thermal in enumerate(("off", "on")):
            v = [next(float(r["e_battery_i2r_loss_J"]) / 1e3 for r in rows
                      if r["run"] == run and r["thermal_model"] == thermal and float(r["ambient_C"]) == a)
                 for a in ambients]
            x = np.arange(len(ambients)) + (2 * i + j - len(runs) + 0.5) * width
            bars = a0.bar(x, v, width, label=f"{run.replace('_capped_', ' capped ')}, thermal {thermal}",
                          color=["#9ecae1", "#3182bd", "#fdae6b", "#e6550d"][(2 * i + j) % 4])
            if thermal == "on":
                rise = [next(float(r["battery_temperature_rise_K"]) for r in rows
                             if r["run"] == run and r["thermal_model"] == "on" and float(r["ambient_C"]) == a)
                        for a in ambients]
                a0.bar_label(bars, labels=[f"+{t:.2f} K" for t in rise], fontsize=6.5, padding=2)
    a0.set_xticks(np.arange(len(ambients)), [f"{a:g} °C ambient" for a in ambients])
    a0.set_ylabel(label("battery I²R heat", "kJ"))
    a0.set_title("the pack's heat (labels: its temperature rise)", loc="left")
    a0.legend(fontsize=6.5, loc="upper right")
    a0.grid(axis="x", visible=False)
    if axis:
        cases = [(r["run"], float(r["ambient_C"])) for r in axis if r["limit"] == "3-D table"]
        xs = np.arange(len(cases))
        for k, (lim, colour, dx) in enumerate((("3-D table", "#2ca02c", -0.2), (None, "#d62728", 0.2))):
            sel = [r for r in axis if (r["limit"] == "3-D table") == (lim is not None)]
            v = [float(r["terminal_voltage_max_V"]) for r in sel]
            bars = a1.bar(xs + dx, v, 0.4, color=colour, label=sel[0]["limit"])
            over = [float(r["over_voltage_s"]) for r in sel]
            a1.bar_label(bars, labels=[f"{s:.2f} s over" if s > 0 else "" for s in over], fontsize=6.5, padding=2)
        vlim = float(axis[0]["voltage_limit_V"])
        a1.axhline(vlim, color="black", ls="--", lw=1.0, label=f"terminal-voltage limit {vlim:.1f} V")
        a1.set_xticks(xs, [f"{run.replace('_capped_', ' capped ')}, {amb:g} °C" for run, amb in cases], fontsize=6.5,
                      rotation=30, ha="right")
        lo = min(float(r["terminal_voltage_max_V"]) for r in axis)
        hi = max(float(r["terminal_voltage_max_V"]) for r in axis)
        a1.set_ylim(lo - 0.3 * (hi - lo + 1.0), hi + 0.4 * (hi - lo + 1.0))
        a1.set_ylabel(label("highest terminal voltage", "V"))
        soc = float(axis[0]["soc_start_pct"])
        a1.set_title(f"from {soc:g} % SOC: the 3-D table vs its {axis[1]['limit'].replace('plane at ', '')} plane",
                     loc="left")
        a1.legend(fontsize=6.5, loc="upper right")
        a1.grid(axis="x", visible=False)
    else:
        a1.axis("off")
        a1.text(0.5, 0.5, "2-D regen table: no temperature axis to compare", ha="center", va="center")
    fig.tight_layout()
    caption = (f"From {experiments.name}. Left: the battery's I²R heat on each run, active braking, the pack soaked "
               "at the ambient, with the thermal model off (the pack stays at the ambient) and on (it warms; the "
               "labels give its temperature rise over the run). Right: the same cycles from a high SOC, where the "
               "terminal-voltage limit binds, limited by the 3-D regen table looked up at the pack's temperature or "
               "by its plane at the config's battery temperature alone (the map a calibration without the "
               "temperature axis would flash): the highest terminal voltage against the limit (dashed), with the "
               "time spent above it.")
    return Figure(fig_id=fig_id, title=title, caption=caption, svg=to_svg(fig, fig_id))
