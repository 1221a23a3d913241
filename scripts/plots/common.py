"""Shared helpers of calforge's figures: fixed matplotlib settings, HDF5
reading with units, and deterministic SVG rendering.

Every figure module exposes `make(...) -> Figure`; a figure whose input is
missing comes back with `svg = None` and a `skipped` reason that the report
prints instead of the picture.
"""
from __future__ import annotations

import io
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import matplotlib

matplotlib.use("Agg")  # no display; the report is written headless
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import h5py  # noqa: E402

# Fixed look: the same fonts, sizes and raster resolution on every machine
# (Debian's matplotlib ships DejaVu Sans), so the same data gives the same bytes.
RC = {
    "font.family": "DejaVu Sans",
    "font.size": 9.0,
    "axes.titlesize": 10.0,
    "axes.labelsize": 9.0,
    "legend.fontsize": 8.0,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "figure.dpi": 100.0,
    "savefig.dpi": 110.0,       # resolution of the rasterised data layers, px/inch
    "svg.fonttype": "none",     # text stays text (small, searchable); the browser draws it
    "svg.image_inline": True,   # raster layers embedded as base64 PNG: one self-contained page
    "path.simplify": True,
    "axes.prop_cycle": matplotlib.cycler(color=[
        "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"]),
}
plt.rcParams.update(RC)


@dataclass
class Figure:
    fig_id: str                 # HTML anchor, also salts the SVG ids so figures never share an id
    title: str
    caption: str = ""
    svg: Optional[str] = None   # inline <svg> element, None when skipped
    skipped: str = ""           # why the figure is not drawn


def skipped(fig_id: str, title: str, reason: str) -> Figure:
    return Figure(fig_id=fig_id, title=title, skipped=reason)


def to_svg(fig, fig_id: str) -> str:
    """The figure as an <svg> element for inline use: no XML prolog, no
    DOCTYPE, no date; element ids salted by fig_id (deterministic and unique
    across the page)."""
    with plt.rc_context({"svg.hashsalt": "calforge-" + fig_id}):
        buf = io.StringIO()
        fig.savefig(buf, format="svg", bbox_inches="tight",
                    metadata={"Date": None, "Creator": "calforge report", "Format": None, "Type": None})
    plt.close(fig)
    text = buf.getvalue()
    start = text.find("<svg")
    if start < 0:
        raise RuntimeError("matplotlib produced no <svg> element")
    text = text[start:]
    # Comments (matplotlib writes its own version in one) carry nothing the page needs.
    text = re.sub(r"<!--.*?-->", "", text, flags=re.S)
    return text.strip() + "\n"


def decode(v) -> str:
    if isinstance(v, bytes):
        return v.decode("utf-8")
    if isinstance(v, np.ndarray) and v.dtype.kind in "SO":
        return decode(v.flat[0])
    return str(v)


def attr(obj, name: str, default: str = "") -> str:
    return decode(obj.attrs[name]) if name in obj.attrs else default


@dataclass
class Series:
    values: np.ndarray
    unit: str
    description: str


def read(group, name: str) -> Series:
    """A dataset with its `unit` and `description` attributes; KeyError if absent."""
    d = group[name]
    return Series(np.asarray(d[()], dtype=float), attr(d, "unit", "-"), attr(d, "description", name))


def label(name: str, unit: str) -> str:
    return f"{name} ({unit})" if unit and unit != "-" else f"{name} (-)"


def only_group(path: Path, preferred: Optional[str] = None):
    """Opens a calforge TableSet file and returns (file, group): the group named
    `preferred` when present, else the only top-level group."""
    f = h5py.File(path, "r")
    names = sorted(k for k in f.keys() if isinstance(f[k], h5py.Group))
    if preferred is not None and preferred in names:
        return f, f[preferred]
    if len(names) != 1:
        f.close()
        raise ValueError(f"{path}: expected one table group, found {names}")
    return f, f[names[0]]


def decimate_minmax(t: np.ndarray, *ys: np.ndarray, max_points: int = 4000):
    """Thins long time series for drawing without hiding peaks: each of
    max_points/2 buckets keeps its minimum and maximum sample of every series
    (their union, time-sorted). Short series are returned as they are."""
    n = t.size
    if n <= max_points:
        return (t,) + ys
    buckets = max_points // 2
    edges = np.linspace(0, n, buckets + 1).astype(int)
    keep = np.zeros(n, dtype=bool)
    keep[0] = keep[-1] = True
    for y in ys:
        for a, b in zip(edges[:-1], edges[1:]):
            if b > a:
                seg = y[a:b]
                keep[a + int(np.argmin(seg))] = True
                keep[a + int(np.argmax(seg))] = True
    idx = np.nonzero(keep)[0]
    return (t[idx],) + tuple(y[idx] for y in ys)
