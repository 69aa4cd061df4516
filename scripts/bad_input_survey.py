#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Tries stirdem with many bad inputs and counts how each met the contract.

The contract for bad input: exit status 2, one line of output naming what is wrong, nothing
left behind in the working directory. For each invocation this records one of:
  refused   exit 2, one line, nothing left            (the contract)
  accepted  exit 0 (the input was valid after all: a mutation that is still a sound case)
  ran       still running after the time limit (a valid case that runs; stopped, not counted
            as a fault)
  FAULT     anything else: another exit status (1 internal error, >= 128 a crash), more than
            one line, a NaN or infinity accepted, or files left behind by a refusal

    python3 scripts/bad_input_survey.py [--stirdem build/release/src/stirdem] [--limit-s 3]

The families: every key of the example cases deleted, misspelt and given each of a set of bad
values (checked with `stirdem check`); the lab tables of examples/09_lab_data mutated row by
row and cell by cell (`stirdem lab ...`); bad command lines for every subcommand.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

BAD_VALUES = ['"text"', "-1", "0", "nan", "inf", "-inf", "1e300", "1e-300", "[1, 2]", "true"]


def key_lines(text):
    """(line index, key, value) of every `key = value` line."""
    out = []
    for i, line in enumerate(text.split("\n")):
        m = re.match(r"^([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(.*?)\s*(#.*)?$", line)
        if m:
            out.append((i, m.group(1), m.group(2)))
    return out


def case_mutations(name, text):
    lines = text.split("\n")
    for i, key, _ in key_lines(text):
        deleted = lines[:i] + lines[i + 1:]
        yield f"{name}: {key} deleted", "\n".join(deleted)
        typo = lines[:i] + [lines[i].replace(key, key[:-1] + "x", 1)] + lines[i + 1:]
        yield f"{name}: {key} misspelt", "\n".join(typo)
        for v in BAD_VALUES:
            changed = lines[:i] + [f"{key} = {v}"] + lines[i + 1:]
            yield f"{name}: {key} = {v}", "\n".join(changed)
    yield f"{name}: not TOML", text.replace("[", "", 1)
    yield f"{name}: empty", ""
    yield f"{name}: binary", "\x00\xff\xfe"


def table_mutations(name, text):
    rows = text.split("\n")
    header = rows[0]
    yield f"{name}: header only", header + "\n"
    yield f"{name}: empty", ""
    yield f"{name}: header deleted", "\n".join(rows[1:])
    yield f"{name}: one row", "\n".join(rows[:2]) + "\n"
    yield f"{name}: control bytes", text.replace("\t", "\t\x01\x02", 3)
    yield f"{name}: truncated mid-row", text[: len(text) // 2]
    for r in range(1, min(len(rows), 7)):
        cells = rows[r].split("\t")
        for c in range(len(cells)):
            for v in ["x", "", "nan", "inf", "1e308", "-1e308", "-5"]:
                changed = list(cells)
                changed[c] = v
                mutated = rows[:r] + ["\t".join(changed)] + rows[r + 1:]
                yield f"{name}: row {r} cell {c} = {v!r}", "\n".join(mutated)


def command_lines():
    case = os.path.join(ROOT, "examples", "08_small_pin_mill", "case.toml")
    lab = os.path.join(ROOT, "examples", "09_lab_data")
    log = os.path.join(lab, "mill_log_coarse_5kWht_excerpt.tsv")
    for args in [
        ["frobnicate"], ["run", "--threads", "0"], ["run", "--threads", "x"], ["run", "--bogus"],
        ["run", "nothere.toml"], ["run", "--resume", "nothere"], ["run", "--extend-s", "-1", "x"],
        ["run", case, "--from", "nothere"], ["run", case, "--stage", "middle"],
        ["run", case, "--set", "contact.x=1"], ["run", case, "--set", "x"],
        ["check"], ["check", case, "--set", "contact.restitution=2"],
        ["sweep", case], ["sweep", case, "--set", "contact.restitution=0.1,,0.2"],
        ["sweep", case, "--set", "contact.restitution=0.1", "--keys", "nothing"],
        ["sweep", case, "--set", "contact.restitution=0.1", "--jobs", "0"],
        ["sweep", "--collect", "nothere"],
        ["calibrate", case, "--vary", "contact.restitution=1:0", "--target", "power_mean_W=1"],
        ["calibrate", case, "--vary", "contact.restitution=0:1", "--target", "power=1"],
        ["lab", "log", log, "--mass-kg", "nan"], ["lab", "log", log, "--mass-kg", "-1"],
        ["lab", "log", log, "--no-load-torque-Nm", "inf"], ["lab", "log", log, "--steady-from-s", "nan"],
        ["lab", "log", log, "--targets-kWh-t", "a,b"], ["lab", "stress-energy", "--diameters-mm", "-1"],
        ["lab", "stress-energy", "--diameters-mm", "0"], ["compare", "--sim", "nothere"],
        ["compare", "--sim", case, "--measured-W", "0"], ["compare", "--sweep", "nothere", "--measured-W", "1"],
        ["wear", "calibrate"], ["wear", "predict", "--hours", "-1"], ["keys", "nothing"],
        ["convert", "nothere.dat"],
    ]:
        yield " ".join(args[:3]), args


def classify(stirdem, args, work, limit_s, nan_given):
    before = set(os.listdir(work))
    try:
        p = subprocess.run([stirdem] + args, cwd=work, capture_output=True, timeout=limit_s)
    except subprocess.TimeoutExpired:
        return "ran", ""
    out = (p.stdout + p.stderr).decode("utf-8", "replace")
    left = set(os.listdir(work)) - before
    lines = [line for line in out.split("\n") if line.strip()]
    if p.returncode == 0:
        return ("FAULT", "a NaN or infinity accepted") if nan_given else ("accepted", "")
    if p.returncode == 2 and len(lines) == 1 and not left:
        return "refused", ""
    why = f"exit {p.returncode}, {len(lines)} lines" + (f", left {sorted(left)}" if left else "")
    return "FAULT", why + ": " + (lines[0][:160] if lines else "")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--stirdem", default=os.path.join(ROOT, "build", "release", "src", "stirdem"))
    ap.add_argument("--limit-s", type=float, default=3.0)
    o = ap.parse_args()
    counts = {}
    faults = []

    def record(family, label, result, why):
        counts.setdefault(family, {}).setdefault(result, 0)
        counts[family][result] += 1
        if result == "FAULT":
            faults.append(f"{family}: {label}: {why}")

    examples = os.path.join(ROOT, "examples")
    with tempfile.TemporaryDirectory() as tmp:
        for ex in ["01_hertz_sphere_pair", "03_oblique_sliding", "08_small_pin_mill"]:
            text = open(os.path.join(examples, ex, "case.toml"), encoding="utf-8").read()
            for label, mutated in case_mutations(ex, text):
                work = tempfile.mkdtemp(dir=tmp)
                with open(os.path.join(work, "case.toml"), "w", encoding="utf-8", errors="surrogateescape") as f:
                    f.write(mutated)
                before = os.listdir(work)
                nan = any(v in label for v in ("= nan", "= inf", "= -inf"))
                result, why = classify(o.stirdem, ["check", "case.toml"], work, o.limit_s, nan)
                record("case keys (check)", label, result, why)
                shutil.rmtree(work)
        lab = os.path.join(examples, "09_lab_data")
        for kind, file in [("log", "mill_log_coarse_5kWht_excerpt.tsv"),
                           ("sieve", "sieve_analysis_tests1-6.tsv"),
                           ("wear", "bead_wear_example.tsv")]:
            text = open(os.path.join(lab, file), encoding="utf-8", errors="surrogateescape").read()
            for label, mutated in table_mutations(file, text):
                work = tempfile.mkdtemp(dir=tmp)
                with open(os.path.join(work, "t.tsv"), "w", encoding="utf-8", errors="surrogateescape") as f:
                    f.write(mutated)
                result, why = classify(o.stirdem, ["lab", kind, "t.tsv", "--out", "out", "--no-figures"],
                                       work, o.limit_s, False)
                # A table still sound after the mutation gives a whole directory.
                if result == "accepted" and not os.path.exists(os.path.join(work, "out", "summary.json")):
                    result, why = "FAULT", "exit 0 without a whole directory"
                record(f"lab {kind} tables", label, result, why)
                shutil.rmtree(work)
        for label, args in command_lines():
            work = tempfile.mkdtemp(dir=tmp)
            nan = any(a in ("nan", "inf") for a in args)
            result, why = classify(o.stirdem, args, work, o.limit_s, nan)
            record("command lines", label, result, why)
            shutil.rmtree(work)

    total = {}
    for family, c in counts.items():
        print(f"{family}: " + ", ".join(f"{k} {v}" for k, v in sorted(c.items())))
        for k, v in c.items():
            total[k] = total.get(k, 0) + v
    print("all: " + ", ".join(f"{k} {v}" for k, v in sorted(total.items())))
    for f in faults:
        print("  " + f)
    return 1 if faults else 0


if __name__ == "__main__":
    sys.exit(main())
