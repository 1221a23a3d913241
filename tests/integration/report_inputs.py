"""Test inputs for scripts/report.py that a clean clone does not have (the
committed tables/ hold text only; their *.h5 are written by calforge run):
small HDF5 files in calforge's layouts, written with h5py into DIR.

  for each scooter config (scooter_paper, scooter_rex):
  - <scooter>.h5: the SPEC B.5 default fuzzy system (peaks, singletons, rules,
    the 7 x 6 map), as calforge's scooter tables hold it;
  - <scooter>_fuzzy.h5: a tuned system (peaks and singletons moved), the
    layout of calforge's tuned-system TableSet;
  - <scooter>_traces.h5: 600 s of SOC, generator power and battery current of
    every strategy named in DIR/<scooter>_experiments.json;
  - <scooter>_comparison.json (when not copied in): the tuner's training and
    validation runs with a dp row each;
  - study_small.h5: a /cases table of a 3 x 4 study (parameters and metrics
    with unit and role attributes), and studies/study_tableset.h5, the same
    table the way calforge study writes it (attr:role, attr:key, byte strings,
    real case_id, rows out of case order).

usage: report_inputs.py DIR [--no-tuned] [--no-study]
"""
import json
import sys
from pathlib import Path

import h5py
import numpy as np

SCOOTERS = ("scooter_paper", "scooter_rex")  # SPEC B.5: the paper's plant and the realistic one
# SPEC B.5 default rule table: offsets from ZE, rows SOC ON..SE, columns P_m 0..5 kW.
RULE_OFFSETS = [[-4, -4, -4, -3, -3, -3], [-3, -3, -3, -2, -2, -2], [-2, -2, -2, -1, -1, -1], [-1, -1, -1, 0, 0, 0],
                [0, 0, 0, 1, 1, 1], [0, 1, 1, 2, 2, 2], [1, 2, 3, 4, 5, 5]]


def units(d, unit, desc):
    d.attrs["unit"] = unit
    d.attrs["description"] = desc


def default_fuzzy(g):
    soc = np.linspace(0.0, 100.0, 7)
    pm = np.arange(6, dtype=float)
    sing = np.arange(-6.0, 7.0)
    rules = np.array(RULE_OFFSETS, float) + 6
    units(g.create_dataset("fuzzy_soc_pct", data=soc), "%", "SOC set centres (ON .. SE)")
    units(g.create_dataset("fuzzy_motor_power_kW", data=pm), "kW", "motor electrical power set centres")
    units(g.create_dataset("fuzzy_singletons_kW", data=sing), "kW", "output singletons NLS .. PLS (battery power)")
    units(g.create_dataset("fuzzy_rule_consequent", data=rules), "-", "rule table")
    units(g.create_dataset("fuzzy_battery_power_kW", data=sing[rules.astype(int)]), "kW", "battery power P_ba(SOC, P_m)")
    return soc, pm, sing, rules


def scooter(out: Path, SCOOTER: str):
    with h5py.File(out / f"{SCOOTER}.h5", "w") as f:
        soc, pm, sing, rules = default_fuzzy(f.create_group(SCOOTER))
    if "--no-tuned" not in sys.argv:
        with h5py.File(out / f"{SCOOTER}_fuzzy.h5", "w") as f:
            g = f.create_group(f"{SCOOTER}_fuzzy")
            units(g.create_dataset("fuzzy_soc_peaks_pct", data=np.array([0, 28, 44, 55, 63, 76, 100.0])), "%", "SOC peaks")
            units(g.create_dataset("fuzzy_pm_peaks_kW", data=np.array([0, 0.6, 1.7, 2.6, 3.7, 5.2])), "kW", "P_m peaks")
            units(g.create_dataset("fuzzy_singletons_kW", data=0.85 * sing + 0.2), "kW", "singletons")
            units(g.create_dataset("fuzzy_rule_consequent", data=rules), "-", "rule table")
    exp = out / f"{SCOOTER}_experiments.json"
    strategies = [r["strategy"] for r in json.loads(exp.read_text())["experiment_2_hybrid"]] if exp.is_file() else []
    comp = out / f"{SCOOTER}_comparison.json"
    if not comp.is_file():  # the tuner's comparison (training/validation runs, a dp row each), unless copied in
        def run(label, base):
            return {"run": label, "strategies": [
                {"strategy": s, "fuel_g": base * f, "fuel_soc_corrected_g": base * f * 0.99}
                for s, f in (("thermostat", 1.05), ("fuzzy", 1.2), ("fuzzy_tuned", 1.03), ("dp", 1.0))]}
        comp.write_text(json.dumps({"training": [run("ece15 x 20", 400.0)], "validation": [run("wmtc x 5", 700.0)]}))
    t = np.arange(1.0, 601.0)
    with h5py.File(out / f"{SCOOTER}_traces.h5", "w") as f:
        for k, s in enumerate(strategies):
            g = f.create_group(s)
            g.attrs["description"] = "Scooter EMS time series (test input) (experiment 2)"
            units(g.create_dataset("time_s", data=t), "s", "time at the end of each step")
            units(g.create_dataset("soc_pct", data=65 + (3 + k) * np.sin(t / (60.0 + 10 * k))), "%", "SOC")
            units(g.create_dataset("genset_power_W", data=np.where(np.sin(t / 40.0 + k) > 0, 2000.0 + 300 * k, 0.0)),
                  "W", "generator electrical output")
            units(g.create_dataset("battery_current_A", data=30 * np.sin(t / 13.0 + k)), "A", "battery current")


def main():
    out = Path(sys.argv[1])
    for name in SCOOTERS:
        scooter(out, name)
    if "--no-study" not in sys.argv:
        m = np.repeat([1200.0, 1600.0, 2000.0], 4)
        i = np.tile([100.0, 150.0, 200.0, 250.0], 3)
        cols = (("vehicle.mass_kg", m, "kg", "parameter"),
                ("battery.charge_current_max_A", i, "A", "parameter"),
                ("err_ftp75_pct", 12 + 0.002 * m * np.minimum(i, 180) / 180, "%", "metric"),
                ("e_reg_ftp75_kJ", 0.9 * m * np.minimum(i, 180) / 180, "kJ", "metric"))
        # The layout of the issue: plain `unit` and `role` attributes, integer case_id ...
        with h5py.File(out / "study_small.h5", "w") as f:
            g = f.create_group("cases")
            g["case_id"] = np.arange(m.size, dtype=np.int64)
            for name, v, unit, role in cols:
                g[name] = v
                g[name].attrs["unit"] = unit
                g[name].attrs["role"] = role
        # ... and the one calforge study writes (TableSet: `attr:role`, `attr:key`, byte strings, real case_id),
        # rows stored out of case order.
        perm = np.roll(np.arange(m.size), 5)
        (out / "studies").mkdir(exist_ok=True)
        with h5py.File(out / "studies" / "study_tableset.h5", "w") as f:
            g = f.create_group("cases")
            g["case_id"] = perm.astype(float)
            for name, v, unit, role in cols:
                ds = g.create_dataset(name.replace(".", "_"), data=v[perm])
                ds.attrs["unit"] = np.bytes_(unit)
                ds.attrs["attr:role"] = np.bytes_(role)
                if role == "parameter":
                    ds.attrs["attr:key"] = np.bytes_(name)


if __name__ == "__main__":
    main()
