"""The scooter's fuzzy energy manager: its membership functions (SOC and motor
power, triangular strong partitions on their peaks), output singletons and
control surface P_ba(SOC, P_m), for the config's system (tables/<name>.h5) and,
when tables/<name>_fuzzy.h5 exists, the tuned one beside it."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from .common import Figure, label, only_group, skipped, to_svg

SOC_SETS = ["ON", "TW", "TH", "FO", "FI", "SI", "SE"]
OUT_SETS = ["NLS", "NVS", "NSM", "NMD", "NLM", "NBG", "ZE", "PBG", "PLM", "PMD", "PSM", "PVS", "PLS"]  # as src/ems/fuzzy.cpp


@dataclass
class System:
    soc_peaks: np.ndarray   # %, 7 increasing
    pm_peaks: np.ndarray    # kW, 6 increasing
    singletons: np.ndarray  # kW, 13 increasing
    rules: np.ndarray       # 7 x 6 output indices
    source: str


def _first(g, *names):
    for n in names:
        if n in g:
            return np.asarray(g[n][()], dtype=float)
    raise KeyError(f"none of {names} in {g.file.filename}")


def load(path: Path, group: str) -> System:
    """A fuzzy system from a calforge TableSet: the scooter's own tables (peaks as
    the map's axes) or the tuned system's file (peaks as tables of their own)."""
    f, g = only_group(path, group)
    with f:
        return System(soc_peaks=_first(g, "fuzzy_soc_peaks_pct", "fuzzy_soc_pct"),
                      pm_peaks=_first(g, "fuzzy_pm_peaks_kW", "fuzzy_motor_power_kW"),
                      singletons=_first(g, "fuzzy_singletons_kW"),
                      rules=np.rint(_first(g, "fuzzy_rule_consequent")).astype(int).reshape(7, 6),
                      source=path.name)


def membership(peaks: np.ndarray, i: int, x: np.ndarray) -> np.ndarray:
    """Set i of the strong triangular partition on peaks (input clamped to the end
    peaks; the end sets are shoulders), as in src/ems/fuzzy.cpp."""
    xc = np.clip(x, peaks[0], peaks[-1])
    return np.interp(xc, peaks, np.eye(peaks.size)[i])


def surface(s: System, soc: np.ndarray, pm: np.ndarray) -> np.ndarray:
    """P_ba (kW) by the rule form: product inference, centre average (SPEC B.3 eq 15)."""
    mu_s = np.stack([membership(s.soc_peaks, i, soc) for i in range(7)])   # 7 x nsoc
    mu_p = np.stack([membership(s.pm_peaks, j, pm) for j in range(6)])     # 6 x npm
    y = s.singletons[s.rules]                                              # 7 x 6
    num = np.einsum("is,jp,ij->sp", mu_s, mu_p, y)
    den = np.einsum("is,jp->sp", mu_s, mu_p)
    return num / den


def make(default_h5: Path, tuned_h5: Path, name: str) -> Figure:
    fig_id = f"{name}-fuzzy"
    title = f"{name}: fuzzy energy manager"
    if not default_h5.is_file():
        return skipped(fig_id, title, f"{default_h5.name} not found (calforge run writes it)")
    systems = [("config's system", load(default_h5, name))]
    if tuned_h5.is_file():
        systems.append(("tuned", load(tuned_h5, name + "_fuzzy")))
    soc = np.linspace(0.0, 100.0, 201)  # the surface: SOC's physical range, %
    # The sets are drawn over every peak (a tuned peak may lie outside 0..100 %: the input is clamped to the end
    # peaks, so such a set only shapes the others' slopes inside the range).
    lo = min(0.0, min(float(s.soc_peaks[0]) for _, s in systems))
    hi = max(100.0, max(float(s.soc_peaks[-1]) for _, s in systems))
    soc_sets = np.linspace(lo, hi, 401)
    pm_hi = max(float(s.pm_peaks[-1]) for _, s in systems) * 1.2
    pm = np.linspace(0.0, pm_hi, 121)
    surfaces = [surface(s, soc, pm) for _, s in systems]
    vmax = max(float(np.abs(z).max()) for z in surfaces)
    ncol = len(systems)
    fig, axs = plt.subplots(4, ncol, figsize=(5.6 * ncol, 10.5), squeeze=False,
                            gridspec_kw={"height_ratios": [1.0, 1.0, 0.9, 2.2]})
    for c, ((what, s), z) in enumerate(zip(systems, surfaces)):
        a = axs[0, c]
        for i in range(7):
            a.plot(soc_sets, membership(s.soc_peaks, i, soc_sets), lw=1.2, label=SOC_SETS[i])
        if lo < 0.0 or hi > 100.0:
            a.axvspan(0.0, 100.0, color="0.85", alpha=0.5, lw=0, label=None)
        a.set_xlabel(label("SOC", "%"))
        a.set_ylabel(label("membership", "-"))
        a.set_title(f"{what} ({s.source}): SOC sets", loc="left")
        a.legend(ncol=7, loc="lower center", bbox_to_anchor=(0.5, 1.12), fontsize=7, frameon=False)
        a = axs[1, c]
        for j in range(6):
            a.plot(pm, membership(s.pm_peaks, j, pm), lw=1.2, label=f"P{j}")
        a.set_xlabel(label("motor power P_m", "kW"))
        a.set_ylabel(label("membership", "-"))
        a.set_title("motor-power sets", loc="left")
        a.legend(ncol=6, loc="center right", fontsize=7)
        a = axs[2, c]
        a.stem(np.arange(13), s.singletons, basefmt="k-")
        a.set_xticks(np.arange(13), OUT_SETS, fontsize=6.5)
        a.set_ylabel(label("singleton P_ba", "kW"))
        a.set_title("output singletons", loc="left")
        a = axs[3, c]
        mesh = a.pcolormesh(pm, soc, z, cmap="RdBu_r", vmin=-vmax, vmax=vmax, shading="nearest", rasterized=True)
        cs = a.contour(pm, soc, z, levels=np.arange(-6.0, 6.01, 1.0), colors="black", linewidths=0.5)
        a.clabel(cs, fmt="%g", fontsize=6.5)
        a.plot(*np.meshgrid(s.pm_peaks, s.soc_peaks), "k.", ms=3)
        a.set_ylim(0.0, 100.0)
        a.set_xlim(0.0, pm_hi)
        a.set_xlabel(label("motor power P_m", "kW"))
        a.set_ylabel(label("SOC", "%"))
        a.set_title("control surface P_ba(SOC, P_m); dots: rule peaks", loc="left")
        a.grid(False)
        cb = fig.colorbar(mesh, ax=a, pad=0.02, fraction=0.06)  # one scale for every column (vmin/vmax shared)
        cb.set_label(label("battery power P_ba (> 0 discharge)", "kW"))
    fig.subplots_adjust(hspace=0.55, wspace=0.3)
    after = ("Right column: the tuned system (" + tuned_h5.name + ")." if len(systems) > 1 else
             f"No tuned system ({tuned_h5.name} not found), so only the config's system is drawn.")
    outside = [f"{what}: " + ", ".join(f"{v:.4g}" for v in s.soc_peaks if v < 0.0 or v > 100.0)
               for what, s in systems if ((s.soc_peaks < 0.0) | (s.soc_peaks > 100.0)).any()]
    after += (" SOC peaks outside 0..100 % (" + "; ".join(outside) + " %): the grey band of the SOC-set panel "
              "is the physical range; the surface is drawn over it." if outside else "")
    caption = ("The scooter's zero-order Sugeno energy manager: triangular membership functions of SOC (%) and of the "
               "traction drive's electrical power P_m (kW), each a strong partition on its peaks (inputs clamped to "
               "the end peaks); the 13 output singletons (battery power, kW); and the control surface P_ba(SOC, P_m) in kW "
               "(> 0 the battery discharges; the generator supplies P_m − P_ba), evaluated by product inference and "
               "centre average from the rule table, with 1 kW contour lines. Left column: the config's system "
               f"({default_h5.name}). " + after)
    return Figure(fig_id=fig_id, title=title, caption=caption, svg=to_svg(fig, fig_id))
