#!/usr/bin/env python3
"""Draws a run's power over the sampling window (with its mean and the standard error's band)
and its total collision energy spectrum, from the run directory, with stirdem.load_run:

    python3 python/examples/figures_of_a_run.py RUN_DIR [--out DIR]

It writes power_from_python.png and spectrum_from_python.png (into --out, default RUN_DIR).
"""
import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
import stirdem  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run")
    parser.add_argument("--out")
    args = parser.parse_args()
    run = stirdem.load_run(args.run)
    out = Path(args.out or args.run)
    out.mkdir(parents=True, exist_ok=True)
    s = run.summary

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(run.power.time_s, run.power.power_W, lw=0.8, label="power per interval")
    mean, sem = s["power_mean_W"], s["power_sem_W"]
    ax.axhline(mean, color="k", label=f"mean {mean:.4g} W")
    ax.axhspan(mean - sem, mean + sem, color="k", alpha=0.15, label=f"standard error {sem:.2g} W")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("stirrer power (W)")
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(out / "power_from_python.png", dpi=120)

    spectrum = run.spectrum("total")
    spectrum = spectrum[(spectrum.class_upper_J > 0) & (spectrum.events_per_s > 0)]
    middle_J = (spectrum.class_lower_J * spectrum.class_upper_J) ** 0.5
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.loglog(middle_J, spectrum.events_per_s, "o-", ms=3, label="events")
    ax.set_xlabel("energy dissipated per contact (J)")
    ax.set_ylabel("events per second per class")
    twin = ax.twinx()
    twin.loglog(middle_J, spectrum.dissipation_W.clip(lower=1e-300), "s--", ms=3, color="C1",
                label="dissipation")
    twin.set_ylabel("dissipation per class (W)")
    fig.tight_layout()
    fig.savefig(out / "spectrum_from_python.png", dpi=120)
    print(f"{out / 'power_from_python.png'}, {out / 'spectrum_from_python.png'}")


if __name__ == "__main__":
    main()
