"""An EV run's time series (the HDF5 of `calforge ev simulate --trace`):
reference and actual speed, regenerative and friction braking force, SOC."""
from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt

from .common import Figure, attr, decimate_minmax, label, only_group, read, skipped, to_svg


def make(trace: Path | None, why_missing: str = "") -> Figure:
    fig_id = "ev-trace"
    title = "EV run on a drive cycle"
    if trace is None or not trace.is_file():
        return skipped(fig_id, title, why_missing or "no EV trace file (calforge ev simulate --trace FILE.h5)")
    f, g = only_group(trace, "ev_trace")
    with f:
        t = read(g, "time_s")
        v_ref = read(g, "speed_ref_kmh")
        v = read(g, "speed_kmh")
        f_reg = read(g, "regen_force_N")
        f_fr = read(g, "friction_force_N")
        soc = read(g, "soc_pct")
        run = attr(g, "description", "")
    # A run of ~190 000 steps of 10 ms: thinned to bucket min/max for drawing, peaks kept.
    tt, vr, va, fr, ff, sc, err = decimate_minmax(t.values, v_ref.values, v.values, f_reg.values, f_fr.values,
                                                  soc.values, v.values - v_ref.values)
    fig, axs = plt.subplots(4, 1, figsize=(11.0, 7.6), sharex=True,
                            gridspec_kw={"height_ratios": [2.2, 0.9, 1.8, 1.2]})
    axs[0].plot(tt, vr, color="black", lw=1.8, label="reference (cycle)", rasterized=True)
    axs[0].plot(tt, va, color="#ff7f0e", lw=0.8, label="actual", rasterized=True)
    axs[0].set_ylabel(label("speed", v.unit))
    axs[0].legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=2, frameon=False)
    axs[1].plot(tt, err, color="#9467bd", lw=0.7, rasterized=True)
    axs[1].set_ylabel(label("actual − ref.", v.unit))
    axs[2].plot(tt, fr, color="#2ca02c", lw=0.8, label="regenerative", rasterized=True)
    axs[2].plot(tt, ff, color="#d62728", lw=0.8, label="friction", rasterized=True)
    axs[2].set_ylabel(label("braking force at wheels", f_reg.unit))
    axs[2].legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=2, frameon=False)
    axs[3].plot(tt, sc, color="#1f77b4", lw=1.0, rasterized=True)
    axs[3].set_ylabel(label("SOC", soc.unit))
    axs[3].set_xlabel(label("time", t.unit))
    axs[3].set_xlim(t.values[0], t.values[-1])
    axs[0].set_title(run.split(";")[0] if run else trace.name, loc="left")
    fig.align_ylabels(axs)
    fig.tight_layout()
    e_max = float(abs(v.values - v_ref.values).max())
    fr_max, ff_max = float(f_reg.values.max()), float(f_fr.values.max())
    caption = (f"{run or trace.name}. Top: the cycle's reference speed and the vehicle's actual speed ({v.unit}); "
               f"below it their difference (largest |error| {e_max:.3g} {v.unit}). Middle: the braking force at the "
               f"wheels ({f_reg.unit}) split into its regenerative part (the motor, limited by the regen table τ*) and the "
               f"friction brakes' part (largest: regenerative {fr_max:.4g} {f_reg.unit}, friction {ff_max:.4g} {f_fr.unit}). Bottom: battery SOC ({soc.unit}) from {soc.values[0]:.2f} to {soc.values[-1]:.2f} %. "
               "Series thinned to the minimum and maximum of each of 2000 time buckets for drawing (peaks kept).")
    return Figure(fig_id=fig_id, title=title, caption=caption, svg=to_svg(fig, fig_id))
