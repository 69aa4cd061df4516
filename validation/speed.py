#!/usr/bin/env python3
"""stirdem's speed beside LIGGGHTS's on one stirred state. RUNDIR is a finished `stirdem run` of the
mill case CASE: its last state is timed by stirdem-bench (`--sizes 0 --state
RUNDIR/checkpoint.bin`, the sampling stage as `stirdem run` steps it, on --threads threads) and, in
the deck `stirdem export liggghts CASE --from RUNDIR --steps N` writes (the same particles, the
stirrer where it stood), by LIGGGHTS on as many MPI ranks, the two alternating for --rounds rounds
so that both see the same machine. Writes a Markdown table (stdout, and --out FILE): each round's
particle-steps per second in each code, their ratio, the contacts a bead in each; then the
ratio's mean and spread.

    python3 validation/speed.py CASE RUNDIR [--rounds 3] [--steps 10000] [--particle-steps P]
                                [--threads 2] [--spin-up-s S] [--deck DIR] [--out FILE]

stirdem-bench is $STIRDEM_BENCH, else the release build's; stirdem is $STIRDEM, else the release
build's. Both codes time their window alone: stirdem-bench after 500 untimed steps, LIGGGHTS its
sampling run (the "Loop time" of the deck's last `run`), after the deck's spin-up (the case's least,
or --spin-up-s). By default both time the same work: P = N x the beads."""
import argparse
import json
import math
import os
import re
import sys
import tempfile
from pathlib import Path

from common import ROOT, liggghts_command, run, stirdem_binary, write_table

# LIGGGHTS's line after each run: "Loop time of T on P procs [(M MPI x K OpenMP)] for N steps with
# A atoms" (its finish.cpp; with or without OpenMP).
LOOP = re.compile(r"^Loop time of (\S+) on (\d+) procs(?: \([^)]*\))? for (\d+) steps with (\d+) "
                  r"atoms", re.M)


def bench_binary():
    """The stirdem-bench to run: $STIRDEM_BENCH, else the release build's."""
    path = Path(os.environ.get("STIRDEM_BENCH", ROOT / "build/release/bench/stirdem-bench"))
    if not path.exists():
        sys.exit(f"validation: no stirdem-bench at {path} (build it, or set STIRDEM_BENCH)")
    return str(path)


def export_deck(case, rundir, deck, steps, spin_up_s):
    """The deck that continues RUNDIR's state, its sampling `steps` steps; its bead count."""
    cmd = [stirdem_binary(), "export", "liggghts", str(case), str(deck), "--overwrite",
           "--from", str(rundir), "--steps", str(steps)]
    if spin_up_s is not None:
        cmd += ["--spin-up-s", repr(spin_up_s)]
    out = run(cmd)
    found = re.search(r"\((\d+) particles", out)
    if not found:
        sys.exit(f"validation: no particle count in the export's report:\n{out}")
    return int(found.group(1))


def stirdem_round(rundir, threads, particle_steps):
    """stirdem-bench on the run's state: (particle-steps/s, contacts a bead, beads, steps)."""
    out = run([bench_binary(), "--sizes", "0", "--state", str(Path(rundir) / "checkpoint.bin"),
               "--threads", str(threads), "--particle-steps", repr(float(particle_steps)),
               "--repeat", "1", "--json"])
    # (With --json stdout is the JSON array alone.)
    results = [r for r in json.loads(out) if r.get("grow") == "a run's state"]
    if len(results) != 1:
        sys.exit(f"validation: stirdem-bench gave {len(results)} measurements of the state:\n{out}")
    r = results[0]
    return r["particle_steps_per_second"], r["contacts_per_bead"], r["beads"], r["steps"]


def liggghts_log(text):
    """The deck's last run in a LIGGGHTS log: (particle-steps/s, steps, atoms, the mean
    contacts per atom at its end, or None where the thermo output has no `contacts` column)."""
    loops = list(LOOP.finditer(text))
    if not loops:
        sys.exit("validation: no 'Loop time' line in LIGGGHTS's log")
    last = loops[-1]
    seconds, steps, atoms = float(last.group(1)), int(last.group(3)), int(last.group(4))
    # The thermo block of that run: its header ("Step Time Atoms ... contacts"; a compute's column
    # is headed by its id's first 8 characters), then a row per thermo step up to the loop line.
    block = text[:last.start()].splitlines()
    header = max(i for i, l in enumerate(block) if l.split()[:1] == ["Step"])
    columns = block[header].split()
    contacts = None
    if "contacts" in columns:
        k = columns.index("contacts")
        rows = []
        for line in block[header + 1:]:
            fields = line.split()
            try:
                rows.append([float(f) for f in fields])
            except ValueError:
                continue  # (a warning between the rows)
        rows = [r for r in rows if len(r) == len(columns)]
        if rows:
            contacts = rows[-1][k]
    return steps * atoms / seconds if seconds > 0 else math.inf, steps, atoms, contacts


def liggghts_round(deck, processes):
    run(liggghts_command(processes) + ["-in", "in.liggghts", "-echo", "none"], cwd=deck)
    return liggghts_log((Path(deck) / "log.liggghts").read_text())


def spread(values):
    """The mean, the sample standard deviation (0 for one value), the least and the most."""
    mean = sum(values) / len(values)
    sd = (math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1))
          if len(values) > 1 else 0.0)
    return mean, sd, min(values), max(values)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", type=Path, help="the mill case (TOML) RUNDIR ran")
    ap.add_argument("rundir", type=Path, help="a finished `stirdem run` of it (its checkpoint.bin)")
    ap.add_argument("--rounds", type=int, default=3, help="rounds of both codes (default 3)")
    ap.add_argument("--steps", type=int, default=10000,
                    help="LIGGGHTS's timed steps, the deck's sampling (default 10000)")
    ap.add_argument("--particle-steps", type=float,
                    help="stirdem-bench's work per round (default: --steps x the beads)")
    ap.add_argument("--threads", type=int, default=2,
                    help="stirdem's threads and LIGGGHTS's MPI ranks (default 2)")
    ap.add_argument("--spin-up-s", type=float,
                    help="the deck's spin-up before its timed sampling (default: the case's least)")
    ap.add_argument("--deck", type=Path, help="write the deck here (default: a temporary folder)")
    ap.add_argument("--out", type=Path, help="also write the table into this file")
    args = ap.parse_args()
    if args.rounds < 1 or args.steps < 1 or args.threads < 1:
        ap.error("--rounds, --steps and --threads take positive numbers")
    if not (args.rundir / "checkpoint.bin").exists():
        sys.exit(f"validation: {args.rundir / 'checkpoint.bin'}: no such state (RUNDIR is a "
                 "finished `stirdem run` directory)")

    with tempfile.TemporaryDirectory() as tmp:
        deck = args.deck or Path(tmp) / "deck"
        beads = export_deck(args.case, args.rundir, deck, args.steps, args.spin_up_s)
        particle_steps = args.particle_steps or float(args.steps) * beads
        rows = [f"| round | stirdem (particle-steps/s) | LIGGGHTS (particle-steps/s) | "
                f"stirdem / LIGGGHTS | stirdem contacts/bead | LIGGGHTS contacts/bead |",
                "|---|---|---|---|---|---|"]
        ratios = []
        notes = []
        for k in range(1, args.rounds + 1):
            s_rate, s_contacts, s_beads, s_steps = stirdem_round(args.rundir, args.threads,
                                                                  particle_steps)
            l_rate, l_steps, l_atoms, l_contacts = liggghts_round(deck, args.threads)
            if l_atoms != beads:
                notes.append(f"round {k}: LIGGGHTS ended with {l_atoms} of the {beads} beads "
                             "(lost from its box)")
            ratio = s_rate / l_rate
            ratios.append(ratio)
            # LIGGGHTS's contact/atom counts a touching pair for both beads: halved, a pair once
            # as stirdem-bench counts it (stirdem's also counts each wall or facet contact).
            lig = f"{l_contacts / 2:.2f}" if l_contacts is not None else "-"
            rows.append(f"| {k} | {s_rate:.4g} | {l_rate:.4g} | {ratio:.3g} | {s_contacts:.2f} | "
                        f"{lig} |")
            windows = (s_steps, l_steps)
            print(rows[-1], file=sys.stderr, flush=True)
        mean, sd, lo, hi = spread(ratios)
        rows += ["",
                 f"stirdem / LIGGGHTS over {len(ratios)} rounds: mean {mean:.3g}, standard "
                 f"deviation {sd:.2g} ({100 * sd / mean:.1f} % of the mean), {lo:.3g} to {hi:.3g}; "
                 f"{beads} beads, windows of {windows[0]} steps (stirdem) and {windows[1]} "
                 f"(LIGGGHTS), stirdem on {args.threads} threads, LIGGGHTS on {args.threads} MPI "
                 "ranks.",
                 "",
                 "Contacts a bead: stirdem-bench's, open contacts (each touching pair once, each "
                 "wall or facet contact) over the beads at the end of its window; LIGGGHTS's, "
                 "half the mean of `compute contact/atom` (each touching pair once, walls not "
                 "counted) at the end of its sampling."]
        rows += [f"Note: {n}." for n in notes]
        write_table(rows, args.out)


if __name__ == "__main__":
    main()
