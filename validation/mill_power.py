#!/usr/bin/env python3
"""The demo mill's power in stirdem and in LIGGGHTS (through `stirdem export liggghts`): with each
code's defaults, with stirdem following LIGGGHTS's conventions (contact.convention), with the two
laws made the same (no tangential dashpot, the normal force held
>= 0) at stirdem's step and at half of it, and so at friction 0.1 and 0.3. Both codes sample the
same window (the case's most); mean +- standard error by block averaging in both; and stirdem
with the deck's faceted stirrer (examples/11 with the deck's STL) against the same deck. Writes a
Markdown table (stdout, and --out FILE). Takes about 40 minutes on 2 cores.

    python3 validation/mill_power.py [--out validation/results/mill_power.md] [--only NAME]"""
import argparse
import json
import math
import re
import tempfile
from pathlib import Path

from common import (ROOT, liggghts_power, mean_and_sem, run, run_liggghts, run_stirdem,
                    stirdem_binary, write_table)

CASE = ROOT / "examples/05_lab_mill_demo/case.toml"
SAME = ["contact.tangential_damping=ratio", "contact.tangential_damping_ratio=0",
        "contact.limit_normal_force=true"]


def configurations(dt, deck_stl):
    """name -> (stirdem's case, its --set values, the deck's --set values)."""
    mesh = ROOT / "examples/11_lab_mill_stl_stirrer/case.toml"
    same = (CASE, SAME, SAME)
    return {
        "each code's defaults": (CASE, [], []),
        "LIGGGHTS's conventions in stirdem": (CASE, ['contact.convention="liggghts"'], []),
        "same law": same,
        "same law, half the step": (CASE, SAME + [f"run.time_step_s={dt / 2!r}"],
                                    SAME + [f"run.time_step_s={dt / 2!r}"]),
        "same law, stirdem's stirrer the deck's STL": (mesh, SAME + [f'stirrer.file="{deck_stl}"'],
                                                       SAME),
        "same law, mu = 0.1": (CASE, SAME + ["contact.sliding_friction=0.1"],
                               SAME + ["contact.sliding_friction=0.1"]),
        "same law, mu = 0.3": (CASE, SAME + ["contact.sliding_friction=0.3"],
                               SAME + ["contact.sliding_friction=0.3"]),
        # Another fill (the seed orders the beads on the lattice): the spread of the two codes'
        # difference from the start alone.
        "same law, mu = 0.3, seed 2": (CASE, SAME + ["contact.sliding_friction=0.3", "run.seed=2"],
                                       SAME + ["contact.sliding_friction=0.3", "run.seed=2"]),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path)
    ap.add_argument("--only", action="append",
                    help="run only the configuration of this name (repeat for more)")
    args = ap.parse_args()
    rows = ["| configuration | stirdem (W) | LIGGGHTS (W) | LIGGGHTS - stirdem | "
            "/ combined SEM |", "|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        # The step stirdem picks for the case, as the deck has it (every digit).
        run([stirdem_binary(), "export", "liggghts", str(CASE), str(tmp / "probe")])
        dt = float(re.search(r"\ntimestep (\S+)", (tmp / "probe/in.liggghts").read_text()).group(1))
        decks = {}  # the LIGGGHTS runs by their --set values: each run once
        for name, (case, stirdem_sets, deck_sets) in configurations(
                dt, tmp / "probe/stirrer_steel.stl").items():
            if args.only and name not in args.only:
                continue
            s = json.loads((run_stirdem(case, tmp / "s", stirdem_sets, threads=2) /
                            "summary.json").read_text())
            key = tuple(deck_sets)
            if key not in decks:
                deck = run_liggghts(CASE, tmp / f"l{len(decks)}", deck_sets, processes=2)
                decks[key] = mean_and_sem(liggghts_power(deck))
            mean, sem = decks[key]
            diff = mean - s["power_mean_W"]
            combined = math.hypot(sem, s["power_sem_W"])
            rows.append(f"| {name} | {s['power_mean_W']:.1f} +- {s['power_sem_W']:.1f} | "
                        f"{mean:.1f} +- {sem:.1f} | {diff:+.1f} | {diff / combined:+.1f} |")
            print(rows[-1], flush=True)
    write_table(rows, args.out)


if __name__ == "__main__":
    main()
