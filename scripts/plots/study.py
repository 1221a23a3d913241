"""Study results: every metric of a `calforge study` output against the varied
parameters. The file's /cases group holds one 1-D dataset per column (one row
per case), each with string attributes `unit` and `role` ("parameter" or
"metric"; calforge's writer names it `attr:role`, and a parameter's dotted
config key `attr:key`), and /cases/case_id."""
from __future__ import annotations

from pathlib import Path

import h5py
import matplotlib.pyplot as plt
import numpy as np

from .common import Figure, attr, label, skipped, to_svg

MAX_METRICS = 6    # rows drawn; a larger study lists the rest in the caption
MAX_LINES = 8      # a second parameter with at most this many values is drawn as one line per value


def is_study(path: Path) -> bool:
    try:
        with h5py.File(path, "r") as f:
            return isinstance(f.get("cases"), h5py.Group)
    except OSError:
        return False


def read_cases(path: Path):
    """(parameters, metrics): lists of (name, values, unit), sorted by name; rows ordered by case_id."""
    with h5py.File(path, "r") as f:
        g = f["cases"]
        ids = np.asarray(g["case_id"][()]) if "case_id" in g else None
        cols = {}
        for name in sorted(g.keys()):
            d = g[name]
            if name == "case_id" or not isinstance(d, h5py.Dataset) or d.ndim != 1:
                continue
            # calforge's TableSet writer stores extra attributes as "attr:<name>"; plain names accepted too.
            role = attr(d, "role", "") or attr(d, "attr:role", "")
            if role not in ("parameter", "metric") or d.dtype.kind not in "fiu":
                continue
            shown = attr(d, "attr:key", "") or attr(d, "key", "") or name  # the dotted config key of a parameter
            cols[shown] = (role, np.asarray(d[()], dtype=float), attr(d, "unit", "-"))
    n = {v[1].size for v in cols.values()} | ({ids.size} if ids is not None else set())
    if len(n) > 1:
        raise ValueError(f"{path.name}: /cases columns differ in length {sorted(n)}")
    order = np.argsort(ids, kind="stable") if ids is not None else slice(None)
    params = [(k, v[1][order], v[2]) for k, v in cols.items() if v[0] == "parameter"]
    metrics = [(k, v[1][order], v[2]) for k, v in cols.items() if v[0] == "metric"]
    return params, metrics


def make(path: Path) -> Figure:
    fig_id = "study-" + path.stem
    title = f"Study {path.stem}"
    params, metrics = read_cases(path)
    if not params or not metrics:
        return skipped(fig_id, title, f"{path.name}: /cases has {len(params)} parameter and {len(metrics)} metric columns")
    ncases = params[0][1].size
    # x axis: the parameter with the most distinct values; lines or colour: the next one (ties by name).
    params = sorted(params, key=lambda p: (-np.unique(p[1]).size, p[0]))
    x_name, x, x_unit = params[0]
    other = params[1] if len(params) > 1 else None
    shown = metrics[:MAX_METRICS]
    ncol = 2 if len(shown) > 1 else 1
    nrow = (len(shown) + ncol - 1) // ncol
    fig, axs = plt.subplots(nrow, ncol, figsize=(5.4 * ncol, 3.3 * nrow), squeeze=False)
    for k, (m_name, m, m_unit) in enumerate(shown):
        a = axs[k // ncol, k % ncol]
        if other is not None and np.unique(other[1]).size <= MAX_LINES:
            for j, val in enumerate(np.unique(other[1])):
                sel = other[1] == val
                o = np.argsort(x[sel], kind="stable")
                a.plot(x[sel][o], m[sel][o], "o-", ms=3.5, lw=1.2, color=f"C{j % 8}",
                       label=f"{other[0]} = {val:g} {other[2]}")
            a.legend(fontsize=7)
        elif other is not None:
            sc = a.scatter(x, m, c=other[1], s=14, cmap="viridis")
            fig.colorbar(sc, ax=a).set_label(label(other[0], other[2]))
        else:
            o = np.argsort(x, kind="stable")
            a.plot(x[o], m[o], "o-", ms=3.5, lw=1.2)
        a.set_xlabel(label(x_name, x_unit))
        a.set_ylabel(label(m_name, m_unit))
    for k in range(len(shown), nrow * ncol):
        axs[k // ncol, k % ncol].set_visible(False)
    fig.tight_layout()
    rest = [p[0] for p in params[2:]]
    caption = (f"{path.name}: {ncases} cases; every result metric (one panel each) against the varied parameter "
               f"{x_name} ({x_unit})"
               + (f", one line per value of {other[0]} ({other[2]})" if other is not None and np.unique(other[1]).size <= MAX_LINES
                  else f", colour: {other[0]} ({other[2]})" if other is not None else "")
               + (f"; further parameters not separated in the picture: {', '.join(rest)}" if rest else "")
               + (f"; metrics not drawn: {', '.join(m[0] for m in metrics[MAX_METRICS:])}" if len(metrics) > MAX_METRICS else "")
               + ". Columns read from /cases with their unit attributes.")
    return Figure(fig_id=fig_id, title=title, caption=caption, svg=to_svg(fig, fig_id))
