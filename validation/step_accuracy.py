#!/usr/bin/env python3
"""The answer's bias against the step: one developed state of a case continued at several
steps per contact over windows of the same length, each against the finest (docs/performance.md,
"The step chosen by accuracy", issue 39).

    python3 validation/step_accuracy.py CASE --from DEVELOPED --out DIR
        [--steps 8,10,12,15,20,30,40] [--sampling-s 10] [--spin-up-revolutions 1]
        [--jobs 2] [--threads 1] [--set KEY=VALUE ...]

DEVELOPED is a run directory whose checkpoint holds a developed flow of CASE (a cold run of
it). Every point continues it with its own spin-up (`--stage stirred`) and samples a fixed
window; the power's standard error is Geyer's initial sequence (run.standard_error). Prints a
markdown table: the step, the wall time, the mean power and its difference from the finest
step's with the combined standard error, the normal share of the dissipation, the spectrum's
dissipation-weighted median energy, the tangential dashpot's loss (what grows first as the step
nears the dashpot's stability limit) and the energy balance's residual.
"""
import argparse
import csv
import json
import math
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import run, stirdem_binary  # noqa: E402


def point(args, steps):
    out = Path(args.out) / f"spc_{steps:g}"
    if not (out / "summary.json").exists():
        cmd = [stirdem_binary(), "run", args.case, "--from", args.from_dir, "--stage", "stirred",
               "--out", str(out), "--overwrite", "--threads", str(args.threads),
               "--set", f"run.steps_per_contact={steps:g}",
               "--set", f"run.spin_up_revolutions={args.spin_up_revolutions:g}",
               "--set", f"run.sampling_s={args.sampling_s:g}",
               "--set", "run.standard_error=initial_sequence",
               "--set", "run.allow_any_step=true"]
        for s in args.set:
            cmd += ["--set", s]
        run(cmd)
    return out


def median_energy_J(spectra_csv):
    """The energy below which half the normal dissipation of all the media's events falls,
    interpolated in log energy within its class."""
    rows = []
    with open(spectra_csv) as f:
        for r in csv.DictReader(f):
            if (r["measure"], r["species"], r["size_class"]) == ("normal", "all", "all") and \
                    float(r["class_lower_J"]) > 0.0:
                rows.append((float(r["class_lower_J"]), float(r["class_upper_J"]),
                             float(r["dissipation_W"])))
    by_class = {}
    for lo, hi, w in rows:  # every contact kind's row of a class, summed
        by_class[(lo, hi)] = by_class.get((lo, hi), 0.0) + w
    classes = sorted(by_class.items())
    total = sum(w for _, w in classes)
    if total <= 0.0:
        return float("nan")
    seen = 0.0
    for (lo, hi), w in classes:
        if seen + w >= 0.5 * total:
            frac = (0.5 * total - seen) / w
            return math.exp(math.log(lo) + frac * (math.log(hi) - math.log(lo)))
        seen += w
    return classes[-1][0][1]


def summary(out):
    s = json.loads((out / "summary.json").read_text())
    stirred = [st for st in s["stages"] if st["name"] in ("spin-up", "sampling")]
    return {
        "dt": s["time_step_s"],
        "wall": sum(st["wall_s"] for st in stirred) if s["complete"] else float("nan"),
        "P": s["power_mean_W"], "P_sem": s["power_sem_W"],
        "normal": s["normal_share_of_dissipation"], "normal_sem": s["normal_share_sem"],
        "median": median_energy_J(out / "spectra.csv"),
        "tangential": sum(k["tangential_damping"] for k in s["dissipation_by_kind_W"].values()),
        "residual": s["energy_balance_error_rel"],
        # A run the watchdog stopped: its window as far as it got.
        "stopped": "" if s["complete"] else
        f" (stopped after {s['sampling_s']:.1f} s: {s['stopped_by'].split(':')[0]})",
    }


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("case")
    p.add_argument("--from", dest="from_dir", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--steps", default="8,10,12,15,20,30,40")
    p.add_argument("--sampling-s", type=float, default=10.0)
    p.add_argument("--spin-up-revolutions", type=float, default=1.0)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--set", action="append", default=[])
    args = p.parse_args()
    steps = [float(x) for x in args.steps.split(",")]
    with ThreadPoolExecutor(args.jobs) as pool:  # the costliest first
        outs = dict(zip(sorted(steps, reverse=True),
                        pool.map(lambda n: point(args, n), sorted(steps, reverse=True))))
    rows = {n: summary(outs[n]) for n in steps}
    ref = rows[max(steps)]
    print(f"| steps per contact | time step (s) | wall, spin-up and window (s) | power (W) | "
          f"against {max(steps):g} steps | normal share | tangential dashpot (W) | "
          f"median normal event (J) | balance residual |")
    print("|---|---|---|---|---|---|---|---|---|")
    for n in steps:
        r = rows[n]
        d = r["P"] / ref["P"] - 1.0
        err = math.hypot(r["P_sem"], ref["P_sem"]) / ref["P"]
        print(f"| {n:g} | {r['dt']:.4g} | {r['wall']:.0f} | {r['P']:.1f} +- {r['P_sem']:.1f} | "
              f"{100 * d:+.1f} +- {100 * err:.1f} % | {r['normal']:.4f} +- {r['normal_sem']:.4f} "
              f"| {r['tangential']:.1f} | {r['median']:.3g} | {100 * r['residual']:.2f} %{r['stopped']} |")


if __name__ == "__main__":
    main()
