#!/usr/bin/env python3
"""calforge's offline HTML report: one static page with the figures
(scripts/plots/) and the summary tables of a folder of calforge outputs.

    scripts/report.py --tables DIR [--out DIR/report.html] [--ev-trace FILE.h5]
                      [--calforge EXE] [--calib DIR]
    scripts/report.py --check      # exit 0 when python3-matplotlib/h5py/numpy are importable, else 3

Reads only calforge's outputs in DIR (HDF5 tables, *_summary.txt,
*_experiments.txt/.json). The EV trace comes from --ev-trace, or, with
--calforge, from `calforge ev simulate --cycle ftp75 --braking active
--tables DIR/ev_thesis.h5 --trace` into a temporary folder. Figures are inline
SVG (raster layers as base64 PNG inside them): no external file, no script,
no network. Same inputs, same bytes: fixed fonts and rcParams, salted SVG ids,
no dates, sorted file order. A missing optional input skips its figure with a
note on the page. Exit codes: 0 written, 2 bad arguments, 3 modules missing.
"""
from __future__ import annotations

import argparse
import html
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

REQUIRED = ("numpy", "matplotlib", "h5py")
DEBIAN_PACKAGES = "python3-numpy python3-matplotlib python3-h5py"
EV_CONFIGS = ("ev_thesis", "ev_realistic")      # always listed; a missing one is a visible skip
SCOOTER_CONFIGS = ("scooter_paper", "scooter_rex")  # SPEC B.5: the paper's plant, the realistic one
TRACE_CONFIG, TRACE_CYCLE, TRACE_BRAKING = "ev_thesis", "ftp75", "active"


def missing_modules():
    import importlib.util
    return [m for m in REQUIRED if importlib.util.find_spec(m) is None]


# Units of the experiment JSON's keys, by suffix (longest first).
UNIT_SUFFIXES = [("_g_kWh", "g/kWh"), ("_kW_s", "kW/s"), ("_kWh", "kWh"), ("_kW", "kW"), ("_pct", "%"), ("_km", "km"),
                 ("_kJ", "kJ"), ("_J", "J"), ("_A", "A"), ("_s", "s"), ("_g", "g")]


def key_unit(key: str):
    for suf, unit in UNIT_SUFFIXES:
        if key.endswith(suf):
            return key[: -len(suf)], unit
    return key, "-"


def fmt(v) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def strategy_table(path: Path) -> str:
    """The hybrid experiment's rows of <name>_experiments.json as an HTML table, a unit under every column."""
    d = json.loads(path.read_text())
    rows = [r for r in d.get("experiment_2_hybrid", []) if isinstance(r, dict)]
    if "experiment_1_electric" in d and isinstance(d["experiment_1_electric"], dict):
        rows = [d["experiment_1_electric"]] + rows
    if not rows:
        return ""
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    head = "".join(f"<th>{html.escape(key_unit(k)[0])}<br><span class=unit>{html.escape(key_unit(k)[1])}</span></th>"
                   for k in keys)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(fmt(r.get(k, '')))}</td>" for k in keys) + "</tr>\n"
                   for r in rows)
    return (f"<h3>{html.escape(path.name)}: experiment 1 (electric) and 2 (hybrid), one row per strategy</h3>\n"
            f"<div class=wide><table>\n<tr>{head}</tr>\n{body}</table></div>\n")


def ev_trace(args, tables: Path, tmp: Path):
    """(path or None, reason when None)."""
    if args.ev_trace:
        return Path(args.ev_trace), f"{args.ev_trace} not found"
    h5 = tables / f"{TRACE_CONFIG}.h5"
    if not args.calforge:
        return None, "no EV trace given (--ev-trace FILE.h5, or --calforge EXE to simulate one)"
    cfg = Path(args.calib) / f"{TRACE_CONFIG}.toml"
    if not h5.is_file() or not cfg.is_file():
        return None, f"cannot simulate the EV trace: {h5 if not h5.is_file() else cfg} not found"
    out = tmp / f"{TRACE_CONFIG}_{TRACE_CYCLE}_{TRACE_BRAKING}_trace.h5"
    cmd = [args.calforge, "ev", "simulate", "--config", str(cfg), "--cycle", TRACE_CYCLE, "--braking", TRACE_BRAKING,
           "--tables", str(h5), "--trace", str(out)]
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        return None, f"calforge ev simulate failed (exit {r.returncode}): {r.stderr.strip()[:300]}"
    return out, ""


def figure_html(f) -> str:
    head = f"<h3 id=\"{html.escape(f.fig_id)}\">{html.escape(f.title)}</h3>\n"
    if f.svg is None:
        return head + f"<p class=skipped>Figure skipped: {html.escape(f.skipped)}</p>\n"
    return head + f"<figure>\n{f.svg}<figcaption>{html.escape(f.caption)}</figcaption>\n</figure>\n"


CSS = """body{font-family:"DejaVu Sans",sans-serif;max-width:1200px;margin:1em auto;padding:0 1em;color:#222}
h1{font-size:1.5em}h2{border-bottom:1px solid #ccc;margin-top:2em}h3{font-size:1.05em}
figure{margin:0.5em 0}figure svg{max-width:100%;height:auto}figcaption{font-size:0.85em;color:#444;max-width:60em}
.skipped{background:#fff4d6;border-left:4px solid #e0a000;padding:0.4em 0.8em}
pre{background:#f6f6f6;padding:0.6em;overflow-x:auto;font-size:0.78em}
table{border-collapse:collapse;font-size:0.78em}td,th{border:1px solid #ccc;padding:2px 5px;text-align:right}
th{background:#eee}.unit{font-weight:normal;color:#555}.wide{overflow-x:auto}"""


def safe(fn, fig_id, title, *a):
    """One figure; an unreadable input becomes a visible skip (and a line on stderr), not a lost report."""
    from plots.common import skipped
    try:
        return fn(*a)
    except (OSError, KeyError, ValueError) as e:
        print(f"report: {fig_id}: {e}", file=sys.stderr)
        return skipped(fig_id, title, f"could not read its input: {e}")


def build(args) -> str:
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from plots import ev_experiments, ev_trace as ev_plot, fuzzy, regen_map, scooter, study

    tables = Path(args.tables)
    ev = list(EV_CONFIGS)
    sc = list(SCOOTER_CONFIGS)
    sections = []

    figs = [safe(regen_map.make, f"regen-map-{c}", f"Regen torque map of {c}", tables / f"{c}.h5", c) for c in ev]
    figs += [safe(regen_map.make_temperature, f"regen-temperature-{c}", f"Regen torque over battery temperature, {c}",
                  tables / f"{c}.h5", c) for c in ev]
    sections.append(("Regenerative braking tables", figs))

    with tempfile.TemporaryDirectory(prefix="calforge-report-") as tmp:
        trace, why = ev_trace(args, tables, Path(tmp))
        sections.append(("EV run", [safe(ev_plot.make, "ev-trace", "EV run on a drive cycle", trace, why)]))
    sections.append(("EV experiments (the thesis's, and what the regen table buys)",
                     [safe(ev_experiments.make, f"ev-experiments-{c}", f"{c}: EV experiments",
                           tables / f"{c}_experiments.json", c) for c in ev] +
                     [safe(ev_experiments.make_temperature, f"ev-temperature-{c}", f"{c}: battery temperature",
                           tables / f"{c}_experiments.json", c) for c in ev]))

    for c in sc:
        exp = tables / f"{c}_experiments.json"
        try:
            figs = scooter.make_traces(tables / f"{c}_traces.h5", exp, c)
        except (OSError, KeyError, ValueError) as e:
            from plots.common import skipped
            print(f"report: {c}-traces: {e}", file=sys.stderr)
            figs = [skipped(f"{c}-traces", f"{c}: strategies over time", f"could not read its input: {e}")]
        figs.append(safe(scooter.make_fuel, f"{c}-fuel", f"{c}: fuel per strategy", exp, c))
        figs.append(safe(scooter.make_comparison_fuel, f"{c}-comparison-fuel", f"{c}: fuel per strategy on the tuning runs",
                         tables / f"{c}_comparison.json", c))
        figs.append(safe(scooter.make_comparison_gap, f"{c}-comparison-gap",
                         f"{c}: gap to the DP optimum per run and strategy", tables / f"{c}_comparison.json", c))
        figs.append(safe(fuzzy.make, f"{c}-fuzzy", f"{c}: fuzzy energy manager", tables / f"{c}.h5",
                         tables / f"{c}_fuzzy.h5", c))
        sections.append((f"Range-extender scooter {c}", figs))

    # A study output is any HDF5 file with a /cases group, in DIR or a folder below it (sorted paths).
    studies = sorted((p for p in tables.rglob("*.h5") if study.is_study(p)), key=lambda p: p.relative_to(tables).as_posix())
    if studies:
        figs = [safe(study.make, "study-" + p.stem, f"Study {p.stem}", p) for p in studies]
    else:
        from plots.common import skipped
        figs = [skipped("study", "Study results", f"no study output (an HDF5 file with a /cases group) in {tables.name}/")]
    sections.append(("Parameter studies", figs))

    out = ["<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n",
           "<title>calforge report</title>\n<style>\n", CSS, "\n</style>\n</head>\n<body>\n",
           "<h1>calforge report</h1>\n",
           f"<p>Figures and summary tables of the calforge outputs in <code>{html.escape(tables.name)}/</code>. "
           "Every picture is drawn from calforge's HDF5 outputs by scripts/plots/; the text tables are the "
           "outputs themselves.</p>\n<ul>\n"]
    for title, figs in sections:
        for f in figs:
            out.append(f"<li><a href=\"#{html.escape(f.fig_id)}\">{html.escape(f.title)}</a>"
                       + (" (skipped)" if f.svg is None else "") + "</li>\n")
    out.append("<li><a href=\"#summaries\">Summary tables</a></li>\n</ul>\n")
    for title, figs in sections:
        out.append(f"<h2>{html.escape(title)}</h2>\n")
        out += [figure_html(f) for f in figs]

    out.append("<h2 id=\"summaries\">Summary tables</h2>\n")
    for c in sc:
        exp = tables / f"{c}_experiments.json"
        if exp.is_file():
            out.append(strategy_table(exp))
    texts = sorted(p for p in tables.glob("*.txt") if p.is_file())
    if not texts:
        out.append("<p class=skipped>No summary text files (*_summary.txt, *_experiments.txt) found.</p>\n")
    for p in texts:
        out.append(f"<h3>{html.escape(p.name)}</h3>\n<pre>{html.escape(p.read_text())}</pre>\n")
    out.append("</body>\n</html>\n")
    return "".join(out)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tables", help="folder of calforge outputs (calforge run --out DIR)")
    ap.add_argument("--out", help="HTML file to write (default DIR/report.html)")
    ap.add_argument("--ev-trace", help="HDF5 of calforge ev simulate --trace to draw")
    ap.add_argument("--calforge", help="calforge executable, to simulate the EV trace when --ev-trace is not given")
    ap.add_argument("--calib", default=os.environ.get("CALFORGE_CALIB_DIR") or
                    str(Path(__file__).resolve().parent.parent / "calib"),
                    help="calib folder of the EV config for the trace (default $CALFORGE_CALIB_DIR or ../calib)")
    ap.add_argument("--check", action="store_true", help="only check that the Python modules are present")
    args = ap.parse_args()
    miss = missing_modules()
    if miss:
        print(f"report skipped: python module(s) {', '.join(miss)} missing in {sys.executable} "
              f"(Debian: apt-get install {DEBIAN_PACKAGES})", file=sys.stderr)
        return 3
    if args.check:
        return 0
    if not args.tables or not Path(args.tables).is_dir():
        print(f"report: --tables: {args.tables!r} is not a folder", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else Path(args.tables) / "report.html"
    page = build(args)
    # Atomic: a temporary file in the same folder, then rename; no partial report.
    fd, tmp = tempfile.mkstemp(prefix="." + out.name + ".", dir=str(out.parent))
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(page)
        os.chmod(tmp, 0o644)
        os.replace(tmp, out)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:  # calforge run forwards Ctrl-C/SIGTERM as SIGINT and says so itself
        sys.exit(130)  # the temporary files are removed by now (the finally/except blocks ran)
