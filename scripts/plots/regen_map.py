"""The regen torque map tau*(SOC, motor speed) of one EV config as a heat
map, with the boundaries between the regimes that bind it (motor torque
limit, battery charge-current limit, terminal-voltage limit, SOC cut-off)
drawn cell by cell from the table's own binding_constraint codes, and beside
it the limit curves (torque against speed) at two SOCs. A 3-D table over
battery temperature (issue 21) is drawn at its plane nearest 25 C, and
make_temperature() draws tau*(speed) at mid SOC for each of its temperatures."""
from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap

from .common import Figure, Series, attr, label, only_group, read, skipped, to_svg

# binding_constraint codes (the dataset's attr:codes says the same).
REGIMES = {
    0: "interior optimum",
    1: "motor torque limit",
    2: "charge-current limit",
    3: "terminal-voltage limit",
    4: "SOC above regen limit",
    5: "end of torque grid",
    6: "zero speed",
}


TEMPERATURE_AXIS = "battery_temperature_C"


def _plane(table: Series, k: int) -> Series:
    """Plane k (the k-th battery temperature) of a 3-D table."""
    return Series(table.values[k], table.unit, table.description)


def _edges(centres: np.ndarray) -> np.ndarray:
    """Cell edges of a grid given its centres (half-way points, ends mirrored)."""
    mid = 0.5 * (centres[1:] + centres[:-1])
    return np.concatenate(([centres[0] - (mid[0] - centres[0])], mid, [centres[-1] + (centres[-1] - mid[-1])]))


def _boundary_segments(code: np.ndarray, xe: np.ndarray, ye: np.ndarray):
    """Line segments on the cell edges between neighbouring cells whose codes differ."""
    segs = []
    ns, nw = code.shape
    for i in range(ns):
        for j in range(nw - 1):
            if code[i, j] != code[i, j + 1]:
                segs.append(((xe[j + 1], ye[i]), (xe[j + 1], ye[i + 1])))
    for i in range(ns - 1):
        for j in range(nw):
            if code[i, j] != code[i + 1, j]:
                segs.append(((xe[j], ye[i + 1]), (xe[j + 1], ye[i + 1])))
    return segs


def make(h5: Path, config: str) -> Figure:
    fig_id = f"regen-map-{config}"
    title = f"Regen torque map of {config}"
    if not h5.is_file():
        return skipped(fig_id, title, f"{h5.name} not found (calforge run / calforge regen build writes it)")
    from matplotlib.collections import LineCollection

    f, g = only_group(h5, config)
    with f:
        soc = read(g, "soc_pct")
        rpm = read(g, "motor_speed_rpm")
        tau = read(g, "regen_torque_opt_Nm")
        code = np.rint(read(g, "binding_constraint").values).astype(int)
        i_lim = read(g, "current_limit_torque_Nm")
        t_max = read(g, "motor_gen_torque_max_Nm")
        method = attr(g["regen_torque_opt_Nm"], "attr:method", "?")
        plane = ""
        if tau.values.ndim == 3:  # over battery temperature: the plane nearest 25 C
            temps = read(g, TEMPERATURE_AXIS).values
            k = int(np.argmin(np.abs(temps - 25.0)))
            tau, code, i_lim = _plane(tau, k), code[k], _plane(i_lim, k)
            plane = f" at battery temperature {temps[k]:g} °C (of {', '.join(f'{t:g}' for t in temps)} °C)"

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11.0, 4.3), gridspec_kw={"width_ratios": [1.35, 1.0]})
    xe, ye = _edges(rpm.values), _edges(soc.values)
    mesh = ax.pcolormesh(xe, ye, tau.values, cmap="viridis", shading="flat", rasterized=True)
    cb = fig.colorbar(mesh, ax=ax, pad=0.02)
    cb.set_label(label("optimal regen torque τ*", tau.unit))
    segs = _boundary_segments(code, xe, ye)
    ax.add_collection(LineCollection(segs, colors="white", linewidths=1.6))
    ax.add_collection(LineCollection(segs, colors="black", linewidths=0.6))
    # Name each regime at the median cell of its region (regions of one cell are left unnamed).
    for c in sorted(set(code.flat)):
        ii, jj = np.nonzero(code == c)
        if ii.size < 3 or c == 6:
            continue
        # the region's cell nearest its centroid (in cell units), so the name sits inside it
        k = int(np.argmin((ii - ii.mean()) ** 2 + ((jj - jj.mean()) / 4.0) ** 2))
        ax.text(rpm.values[jj[k]], soc.values[ii[k]], REGIMES.get(c, f"code {c}"), ha="center", va="center",
                fontsize=7.5, color="black", bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.75})
    ax.set_xlim(xe[0], xe[-1])
    ax.set_ylim(ye[0], ye[-1])
    ax.set_xlabel(label("motor speed", rpm.unit))
    ax.set_ylabel(label("battery SOC", soc.unit))
    ax.set_title(f"τ*(SOC, speed), method {method}; lines: regime boundaries" + (f"\nplane{plane}" if plane else ""),
                 fontsize=9 if plane else None)
    ax.grid(False)

    # Limit curves at two SOCs: where the charge current binds (70 %) and the terminal voltage (95 %).
    for s_target, style in ((70.0, "-"), (95.0, "--")):
        i = int(np.argmin(np.abs(soc.values - s_target)))
        ax2.plot(rpm.values, tau.values[i], style, color="#1f77b4", lw=3.0, alpha=0.6,
                 label=f"τ*, SOC {soc.values[i]:g} %")
        ax2.plot(rpm.values, i_lim.values[i], style, color="#d62728", lw=1.0,
                 label=f"charge-current limit, SOC {soc.values[i]:g} %")
        volt = code[i] == 3
        if volt.any():
            ax2.plot(rpm.values[volt], tau.values[i][volt], "o", ms=2.5, color="#ff7f0e",
                     label=f"τ* held by the terminal-voltage limit, SOC {soc.values[i]:g} %")
    ax2.plot(rpm.values, t_max.values, "-", color="black", lw=1.2, label="motor generating-torque limit")
    ax2.set_xlabel(label("motor speed", rpm.unit))
    ax2.set_ylabel(label("generating torque (magnitude)", tau.unit))
    ax2.set_ylim(bottom=0.0)
    ax2.set_xlim(rpm.values[0], rpm.values[-1])
    ax2.set_title("limit curves")
    ax2.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, framealpha=0.9)
    fig.tight_layout()
    caption = (f"Left: the optimal regen torque τ* of {config} ({h5.name}, regen_torque_opt_Nm, method {method}){plane} over "
               f"battery SOC ({soc.unit}) and motor speed ({rpm.unit}), one cell per table point. The black-on-white lines are "
               "the borders between cells whose binding constraint (binding_constraint) differs; each region is named "
               "by what stops τ* there: the motor's generating-torque limit at low speed, the battery charge-current "
               "limit above it, the terminal-voltage limit at high SOC, no regeneration above the SOC regen limit. "
               "Right: torque against speed: black, the motor generating-torque limit (motor_gen_torque_max_Nm); red, the "
               "torque at which the battery charge current reaches its limit (current_limit_torque_Nm) at SOC 70 % (solid) "
               "and 95 % (dashed); blue, τ* at those SOCs; orange dots, the cells where the terminal-voltage limit holds τ* "
               "(that limit has no table of its own, so it is shown where it binds).")
    return Figure(fig_id=fig_id, title=title, caption=caption, svg=to_svg(fig, fig_id))


def make_temperature(h5: Path, config: str) -> Figure:
    """tau*(speed) at mid SOC for each battery temperature of a 3-D table, with
    the charge-current limit torque at each, and the motor's generating limit."""
    fig_id = f"regen-temperature-{config}"
    title = f"Regen torque over battery temperature, {config}"
    if not h5.is_file():
        return skipped(fig_id, title, f"{h5.name} not found (calforge run / calforge regen build writes it)")
    f, g = only_group(h5, config)
    with f:
        if TEMPERATURE_AXIS not in g:
            return skipped(fig_id, title, f"{h5.name}: 2-D tables, built for one battery temperature "
                                          "([regen] temperature_C has one value)")
        temps = read(g, TEMPERATURE_AXIS).values
        soc = read(g, "soc_pct")
        rpm = read(g, "motor_speed_rpm")
        tau = read(g, "regen_torque_opt_Nm")
        i_lim = read(g, "current_limit_torque_Nm")
        t_max = read(g, "motor_gen_torque_max_Nm")
    socs = (50.0, 90.0)
    fig, axes = plt.subplots(1, len(socs), figsize=(11.0, 4.0), sharey=True)
    # cold blue, mid green, hot red (a sequential map for more temperatures)
    colours = ["#1f4e9c", "#2ca02c", "#c0392b"] if len(temps) == 3 else plt.cm.plasma(np.linspace(0.0, 0.85, len(temps)))
    for ax, s_target in zip(axes, socs):
        i = int(np.argmin(np.abs(soc.values - s_target)))
        for k, t in enumerate(temps):
            ax.plot(rpm.values, tau.values[k, i], "-", color=colours[k], lw=2.0, label=f"τ*, {t:g} °C")
            ax.plot(rpm.values, i_lim.values[k, i], ":", color=colours[k], lw=1.2,
                    label=f"charge-current limit, {t:g} °C")
        ax.plot(rpm.values, t_max.values, "-", color="black", lw=1.0, label="motor generating-torque limit")
        ax.set_xlabel(label("motor speed", rpm.unit))
        ax.set_title(f"SOC {soc.values[i]:g} %")
        ax.set_xlim(rpm.values[0], rpm.values[-1])
        ax.set_ylim(bottom=0.0)
    axes[0].set_ylabel(label("generating torque (magnitude)", tau.unit))
    axes[0].legend(loc="upper right", fontsize=7.5, framealpha=0.9)
    fig.tight_layout()
    caption = (f"The optimal regen torque τ* of {config} ({h5.name}, regen_torque_opt_Nm) against motor speed at SOC "
               f"{socs[0]:g} % and {socs[1]:g} %, one solid line per battery temperature of the table "
               f"({', '.join(f'{t:g}' for t in temps)} °C, cold to hot); dotted, the torque at which the "
               "charge current reaches its limit at that temperature (current_limit_torque_Nm); black, the motor's "
               "generating-torque limit. A cold pack has the higher charge resistance, so at a given current its "
               "terminal voltage is higher: the charge-current limit allows more torque, but the terminal-voltage "
               "limit binds earlier and at high SOC takes far less.")
    return Figure(fig_id=fig_id, title=title, caption=caption, svg=to_svg(fig, fig_id))
