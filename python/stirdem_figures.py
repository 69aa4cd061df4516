# SPDX-License-Identifier: MIT
"""Draws stirdem's figures with matplotlib.

stirdem writes a figure as JSON (title, panels, series) and runs
    python3 stirdem_figures.py FIGURE.json OUT_STEM [FIGURE.json OUT_STEM ...]
which writes OUT_STEM.png and OUT_STEM.svg for each. The one home of the plotting style.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def draw_map(fig, ax, m):
    nx, ny = len(m["x_edges"]) - 1, len(m["y_edges"]) - 1
    values = [m["values"][j * nx:(j + 1) * nx] for j in range(ny)]
    mesh = ax.pcolormesh(m["x_edges"], m["y_edges"], values, cmap="inferno", shading="flat")
    fig.colorbar(mesh, ax=ax, label=m.get("colour_label", ""))
    if m.get("equal_aspect"):
        ax.set_aspect("equal")


def draw(spec, stem):
    panels = spec["panels"]
    has_map = any("map" in p for p in panels)
    height = 4.2 if has_map else 3.0 if any(p.get("categories") for p in panels) else 2.6
    fig, axes = plt.subplots(len(panels), 1, figsize=(7.0, height * len(panels) + 0.6),
                             squeeze=False)
    for ax, panel in zip(axes[:, 0], panels):
        if "map" in panel:
            draw_map(fig, ax, panel["map"])
        categories = panel.get("categories") or []
        bars = [s for s in panel["series"] if s.get("style") == "bars"]
        for k, series in enumerate(bars):
            width = 0.8 / len(bars)
            x = [i - 0.4 + width * (k + 0.5) for i in range(len(categories))]
            ax.bar(x, series["y"], width, yerr=series.get("y_error") or None, capsize=3,
                   label=series.get("label") or None)
        if categories:
            ax.set_xticks(range(len(categories)))
            ax.set_xticklabels(categories, rotation=30 if len(categories) > 4 else 0,
                               ha="right" if len(categories) > 4 else "center", fontsize=8)
            ax.axhline(0.0, color="k", linewidth=0.6)
        for series in panel["series"]:
            style = series.get("style", "line")
            if style == "bars":
                continue
            kwargs = {"label": series.get("label") or None}
            if series.get("y_error"):
                ax.errorbar(series["x"], series["y"], yerr=series["y_error"],
                            fmt="o" if style == "points" else "o-", markersize=4, capsize=3,
                            linewidth=1.2, **kwargs)
            elif style == "points":
                ax.plot(series["x"], series["y"], "o", markersize=4, **kwargs)
            elif style == "line_points":
                ax.plot(series["x"], series["y"], "o-", markersize=4, linewidth=1.2, **kwargs)
            else:
                ax.plot(series["x"], series["y"], "-", linewidth=1.2, **kwargs)
        if panel.get("log_x"):
            ax.set_xscale("log")
        if panel.get("log_y"):
            ax.set_yscale("log")
        ax.set_xlabel(panel.get("x_label", ""))
        ax.set_ylabel(panel.get("y_label", ""))
        if "map" not in panel:
            ax.grid(True, which="both", alpha=0.3)
        if any(s.get("label") for s in panel["series"]):
            ax.legend(fontsize=8)
    fig.suptitle(spec.get("title", ""))
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(f"{stem}.{ext}", dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) < 3 or len(sys.argv) % 2 != 1:
        sys.exit("usage: stirdem_figures.py FIGURE.json OUT_STEM [FIGURE.json OUT_STEM ...]")
    for spec, stem in zip(sys.argv[1::2], sys.argv[2::2]):
        with open(spec, encoding="utf-8") as f:
            draw(json.load(f), stem)
