#!/usr/bin/env python3
"""Runs the scene examples and the small pin mill (1 and 2 threads; dry, and wet with each closure
of the slurry: films with their shear, and the wet restitution) with two stirdem builds and
compares what they wrote, value for value as text (so bitwise for the numbers written):
  * CSV files column by column, for every column the old run wrote (new columns are allowed);
  * summary.json key by key, for every key the old run wrote, leaving out the timings (wall
    times, rates, phase shares);
  * the legacy layouts (legacy/) number for number;
  * any other file byte for byte, but for the SVG figures (matplotlib writes a date and random
    ids into each; their data is in the figures' JSON) and the checkpoints (which hold the
    runs' wall times, and whose format may change on purpose).
A key or column the new build dropped is listed; a value that differs fails. Names renamed on
purpose are in RENAMED.

  python3 scripts/same_results.py OLD_STIRDEM NEW_STIRDEM [--work DIR]
"""
import argparse
import csv
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CASES = [("01_hertz_sphere_pair", [1]), ("02_restitution_on_plane", [1]),
         ("03_oblique_sliding", [1]), ("04_stirred_box", [1]), ("08_small_pin_mill", [1, 2])]
# The small pin mill wet: its case with a [slurry] table added (example 10's slurry, by density
# and viscosity), with the films (and their shear) and with the wet restitution.
WET = {
    "lubrication": 'density_kg_m3 = 1453\nviscosity_Pa_s = 0.00248\nflow = "solid_body"\n'
                   'rotational_drag = true\nclosure = "lubrication"\ntangential_films = true\n',
    "restitution": 'density_kg_m3 = 1453\nviscosity_Pa_s = 0.00248\nflow = "solid_body"\n'
                   'closure = "restitution"\ndrag = "schiller_naumann"\n',
}
# Names changed on purpose (old -> new), in keys, columns and text values.
RENAMED = {"bead_moving_shape": "bead_stirrer"}
TIMING = ("wall_time_s", "sampling_wall_time_s", "particle_steps_per_second", "phase_share",
          "wall_s")


def renamed(text):
    for old, new in RENAMED.items():
        text = text.replace(old, new)
    return text


def flatten(value, prefix=""):
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            out.update(flatten(v, f"{prefix}{renamed(k)}."))
        return out
    if isinstance(value, list) and any(isinstance(v, dict) for v in value):
        out = {}
        for k, v in enumerate(value):
            out.update(flatten(v, f"{prefix}{k}."))
        return out
    return {prefix[:-1]: renamed(value) if isinstance(value, str) else value}


def columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {renamed(name): [renamed(r[k]) for r in rows[1:]] for k, name in enumerate(rows[0])} \
        if rows else {}


def numbers(path):
    out = []
    for field in path.read_text().replace("\n", ",").split(","):
        try:
            out.append(float(field))
        except ValueError:
            pass
    return out


def compare(old, new, label):
    differ, missing = [], []
    for a in sorted(p for p in old.rglob("*") if p.is_file()):
        if a.suffix in (".svg", ".checkpoint") or a.name == "checkpoint.bin":
            continue
        rel = a.relative_to(old)
        b = new / rel
        if not b.exists():
            missing.append(f"{label}: {rel}")
            continue
        if a.name == "summary.json":
            fa, fb = flatten(json.loads(a.read_text())), flatten(json.loads(b.read_text()))
            for k, v in fa.items():
                if any(part in TIMING for part in k.split(".")):
                    continue
                if k not in fb:
                    missing.append(f"{label}: {rel} {k}")
                elif fb[k] != v:
                    differ.append(f"{label}: {rel} {k}: {v} -> {fb[k]}")
        elif a.parent.name == "legacy":
            # The legacy layouts' numbers, as numbers (their exponent width and the seed's
            # header spelling changed on purpose).
            if numbers(a) != numbers(b):
                differ.append(f"{label}: {rel} numbers differ")
        elif a.suffix == ".csv":
            ca, cb = columns(a), columns(b)
            for k, v in ca.items():
                if k not in cb:
                    missing.append(f"{label}: {rel} column {k}")
                elif cb[k] != v:
                    differ.append(f"{label}: {rel} column {k} differs")
        elif a.read_bytes() != b.read_bytes():
            differ.append(f"{label}: {rel} differs")
    return differ, missing


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--work", default=None)
    args = ap.parse_args()
    work = Path(args.work or tempfile.mkdtemp())
    differ, missing = [], []
    runs = [(case, ROOT / "examples" / case / "case.toml", threads) for case, threads in CASES]
    work.mkdir(parents=True, exist_ok=True)
    for closure, table in WET.items():
        wet = work / f"08_small_pin_mill_wet_{closure}.toml"
        wet.write_text((ROOT / "examples" / "08_small_pin_mill" / "case.toml").read_text() +
                       "\n[slurry]\n" + table)
        runs.append((f"08_small_pin_mill wet ({closure})", wet, [1, 2]))
    for case, path, threads in runs:
        for t in threads:
            dirs = {}
            for side, exe in (("old", args.old), ("new", args.new)):
                dirs[side] = work / side / f"{path.stem}-{t}"
                subprocess.run([exe, "run", str(path), "--threads", str(t), "--out",
                                str(dirs[side]), "--overwrite"],
                               check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            d, m = compare(dirs["old"], dirs["new"], f"{case} ({t} thread{'s' if t > 1 else ''})")
            differ += d
            missing += m
    for line in missing:
        print("not in the new run:", line)
    for line in differ:
        print("DIFFERS:", line)
    if not differ:
        print(f"same results: every value the old build wrote, {len(runs)} cases "
              "(the small pin mill dry and wet on 1 and 2 threads)")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
