#!/usr/bin/env python3
"""The paper's figures from a running geardyn service, through geardyn-client.

    pip install ./clients/python matplotlib
    cargo run --bin geardyn &            # or point --url at a running service
    python examples/paper_figures.py     # writes examples/output/*.png

Figures (the paper preset: ζ = 0.02, fm = 0.1, fah = 0.2, ε = 1.68, a = 0.116, b = 0.414):
  omega_bifurcation.png  Poincaré x against Ω from 0.7 to 1.7 (coloured by impact state)
  zeta_bifurcation.png   Poincaré x against ζ from 0.01 to 0.1 at Ω = 1.4
  phase_portrait.png     x–v phase portrait at Ω (default 0.7) with its Poincaré points, and
                         the amplitude spectrum of x
  impact_map.png         impact states over initial states x0 ∈ [−2, 2], v0 ∈ [−2, 1]

`--quick` uses coarse settings (a few seconds); the defaults take minutes on a laptop.
matplotlib is needed by this example only, not by the client.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time

from geardyn_client import GeardynClient, arrays

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap
except ImportError:  # pragma: no cover - depends on the environment
    sys.exit("this example draws with matplotlib: pip install matplotlib")

# Impact-state colours, in the order of arrays.IMPACT_STATES, then unbounded (code −1).
STATE_COLOURS = ["#4c72b0", "#55a868", "#c44e52", "#8172b2"]
UNBOUNDED_COLOUR = "#999999"
STATE_LABELS = list(arrays.IMPACT_STATES)


def settings(quick: bool) -> dict:
    if quick:
        return {
            "sweep": {"transient_periods": 150, "record_periods": 16, "max_period": 8},
            "omega_points": 41,
            "zeta_points": 19,
            "grid": [24, 18],
            "map": {"transient_periods": 100, "record_periods": 16, "max_period": 8},
            "portrait": {"transient_periods": 300, "record_periods": 32, "max_period": 16},
        }
    return {
        "sweep": {"transient_periods": 300, "record_periods": 64, "max_period": 32},
        "omega_points": 401,
        "zeta_points": 181,
        "grid": [100, 100],
        "map": {"transient_periods": 300, "record_periods": 64, "max_period": 32},
        "portrait": {"transient_periods": 600, "record_periods": 128, "max_period": 32},
    }


def streamed_sweep(gd: GeardynClient, spec: dict, label: str) -> arrays.SweepArrays:
    """A sweep read line by line, with progress as the points arrive."""
    lines = []
    total = spec["points"]
    t0 = time.monotonic()
    with gd.sweep(spec) as stream:
        for line in stream:
            lines.append(line)
            if line.type_ == "point" and (line.index + 1) % max(1, total // 10) == 0:
                print(
                    f"  {label}: {line.index + 1}/{total} points, {time.monotonic() - t0:.1f} s", flush=True
                )
    return arrays.sweep_arrays(lines)


def bifurcation_figure(a: arrays.SweepArrays, xlabel: str, title: str, path: pathlib.Path) -> None:
    # Every Poincaré point of every sweep point, coloured by that point's impact state.
    colours = [STATE_COLOURS[c] if c >= 0 else UNBOUNDED_COLOUR for c in a.diagram_impact]
    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=130)
    ax.scatter(a.diagram_value, a.diagram_x, s=1.5, c=colours, linewidths=0)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("Poincaré x")
    ax.set_title(title)
    for colour, label in zip(STATE_COLOURS, STATE_LABELS):
        ax.scatter([], [], s=12, c=colour, label=label)
    ax.legend(loc="best", fontsize=7, markerscale=1.5)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def phase_portrait_figure(gd: GeardynClient, omega: float, run: dict, path: pathlib.Path) -> None:
    r = gd.simulate(model={"omega": omega}, initial=[0, 0], samples_per_period=64, spectrum=True, **run)
    ts = arrays.time_series(r)
    p = arrays.poincare(r)
    sp = arrays.spectrum(r)
    motion = f"period {r.motion.period}" if r.motion.kind == "periodic" else r.motion.kind
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4.2), dpi=130)
    left.plot(ts.x, ts.v, lw=0.6, color="#4c72b0")
    left.scatter(p[:, 0], p[:, 1], s=18, color="#c44e52", zorder=3, label="Poincaré points")
    for b in (-1, 1):
        left.axvline(b, color="#999", lw=0.6, ls="--")
    left.set_xlabel("x")
    left.set_ylabel("v = dx/dτ")
    left.set_title(f"Phase portrait, Ω = {omega} ({motion}, {r.impact})")
    left.legend(fontsize=7)
    right.semilogy(sp.frequency[1:], sp.amplitude[1:], lw=0.8, color="#4c72b0")
    right.set_xlim(0, min(4, sp.frequency[-1]))
    right.set_xlabel("frequency / Ω")
    right.set_ylabel("amplitude of x")
    right.set_title("Spectrum")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def impact_map_figure(gd: GeardynClient, grid: list, run: dict, path: pathlib.Path) -> None:
    rows = []
    t0 = time.monotonic()
    with gd.impact_map_rows(x_range=[-2, 2], v_range=[-2, 1], grid=grid, **run) as stream:
        for line in stream:
            if line.type_ == "row":
                rows.append(line)
                if (line.index + 1) % max(1, grid[1] // 5) == 0:
                    print(
                        f"  impact map: {line.index + 1}/{grid[1]} rows, {time.monotonic() - t0:.1f} s",
                        flush=True,
                    )
            else:
                summary = line
    g = arrays.impact_grid(summary, rows)
    # Codes −1 … 3 → colours; the unbounded state first.
    cmap = ListedColormap([UNBOUNDED_COLOUR, *STATE_COLOURS])
    dx = (g.x0[1] - g.x0[0]) / 2 if len(g.x0) > 1 else 0.5
    dv = (g.v0[1] - g.v0[0]) / 2 if len(g.v0) > 1 else 0.5
    fig, ax = plt.subplots(figsize=(7.5, 5), dpi=130)
    ax.imshow(
        g.impact + 1,
        origin="lower",
        cmap=cmap,
        vmin=0,
        vmax=len(STATE_COLOURS),
        extent=(g.x0[0] - dx, g.x0[-1] + dx, g.v0[0] - dv, g.v0[-1] + dv),
        aspect="auto",
        interpolation="nearest",
    )
    for colour, label in zip([UNBOUNDED_COLOUR, *STATE_COLOURS], ["unbounded", *STATE_LABELS]):
        ax.scatter([], [], marker="s", c=colour, label=label)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1))
    ax.set_xlabel("x0")
    ax.set_ylabel("v0")
    counts = summary.counts.to_dict()
    ax.set_title("Impact map, Ω = 0.7: " + ", ".join(f"{k} {v}" for k, v in counts.items() if v))
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--url", default="http://127.0.0.1:8080", help="the geardyn service")
    ap.add_argument(
        "--out", default=str(pathlib.Path(__file__).resolve().parent / "output"), help="where to write"
    )
    ap.add_argument("--quick", action="store_true", help="coarse settings, a few seconds")
    ap.add_argument("--omega", type=float, default=0.7, help="Ω of the phase portrait")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    s = settings(args.quick)
    with GeardynClient(args.url) as gd:
        print(f"geardyn {gd.health().version} at {args.url}")
        a = streamed_sweep(
            gd,
            {"parameter": "omega", "start": 0.7, "stop": 1.7, "points": s["omega_points"], **s["sweep"]},
            "Ω sweep",
        )
        bifurcation_figure(
            a,
            "Ω (mesh frequency / natural frequency)",
            "Bifurcation diagram over Ω (paper preset)",
            out / "omega_bifurcation.png",
        )
        a = streamed_sweep(
            gd,
            {
                "model": {"omega": 1.4},
                "parameter": "zeta",
                "start": 0.01,
                "stop": 0.1,
                "points": s["zeta_points"],
                **s["sweep"],
            },
            "ζ sweep",
        )
        bifurcation_figure(
            a, "ζ (damping ratio)", "Bifurcation diagram over ζ at Ω = 1.4", out / "zeta_bifurcation.png"
        )
        phase_portrait_figure(gd, args.omega, s["portrait"], out / "phase_portrait.png")
        impact_map_figure(gd, s["grid"], s["map"], out / "impact_map.png")
    for name in ("omega_bifurcation", "zeta_bifurcation", "phase_portrait", "impact_map"):
        print(f"wrote {out / (name + '.png')}")


if __name__ == "__main__":
    main()
