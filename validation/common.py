"""What the validation scripts share: running stirdem and LIGGGHTS on one case, reading what
they write, the power's mean and standard error."""
import csv
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def stirdem_binary():
    """The stirdem to run: $STIRDEM, else the release build's."""
    path = Path(os.environ.get("STIRDEM", ROOT / "build/release/src/stirdem"))
    if not path.exists():
        sys.exit(f"validation: no stirdem at {path} (build it, or set STIRDEM)")
    return str(path)


def liggghts_command(processes=1):
    exe = shutil.which("liggghts")
    if exe is None:
        sys.exit("validation: LIGGGHTS is not installed (apt-get install liggghts)")
    if processes == 1:
        return [exe]
    return ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(processes), exe]


def run(cmd, cwd=None):
    done = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"validation: {' '.join(map(str, cmd))} failed ({done.returncode}):\n"
                 f"{done.stdout[-2000:]}\n{done.stderr[-2000:]}")
    return done.stdout


def run_stirdem(case, out, sets=(), threads=None):
    cmd = [stirdem_binary(), "run", str(case), "--out", str(out), "--overwrite"]
    for s in sets:
        cmd += ["--set", s]
    if threads:
        cmd += ["--threads", str(threads)]
    run(cmd)
    return Path(out)


def run_liggghts(case, out, sets=(), processes=1, extra=()):
    """Exports the case and runs the deck in LIGGGHTS; returns the deck's directory."""
    cmd = [stirdem_binary(), "export", "liggghts", str(case), str(out), "--overwrite", *extra]
    for s in sets:
        cmd += ["--set", s]
    run(cmd)
    run(liggghts_command(processes) + ["-in", "in.liggghts", "-echo", "none"], cwd=out)
    return Path(out)


def liggghts_dump(path):
    """The particles of a LIGGGHTS dump (the last snapshot), by id: dicts of the columns."""
    lines = Path(path).read_text().splitlines()
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    names = lines[start].split()[2:]
    rows = {}
    for l in lines[start + 1:]:
        values = [float(v) for v in l.split()]
        row = dict(zip(names, values))
        rows[int(row["id"])] = row
    return rows


def stirdem_final(run_dir):
    """The particles' last row of a scene's trajectory.csv, by id (0-based, as stirdem's)."""
    with open(Path(run_dir) / "trajectory.csv") as f:
        rows = list(csv.DictReader(f))
    last = rows[-1]["time_s"]
    return {int(r["id"]): {k: float(v) for k, v in r.items()} for r in rows
            if r["time_s"] == last}


def mean_and_sem(values):
    """The mean and its standard error by block averaging as stirdem's summary gives it
    (Flyvbjerg & Petersen 1989: halve by averaging neighbours while 4 or more blocks remain, the
    largest error over the levels)."""
    n = len(values)
    mean = sum(values) / n
    sem = 0.0
    blocks = list(values)
    while len(blocks) >= 4:
        m = len(blocks)
        c0 = sum((v - mean) ** 2 for v in blocks) / m
        sem = max(sem, math.sqrt(c0 / (m - 1)))
        blocks = [0.5 * (blocks[2 * k] + blocks[2 * k + 1]) for k in range(m // 2)]
    return mean, sem


def liggghts_power(deck_dir):
    """The stirrer's power series of a deck's power.txt (W), one value per power interval."""
    return [float(l.split()[1]) for l in (Path(deck_dir) / "power.txt").read_text().splitlines()
            if l.strip() and not l.startswith("#")]


def write_table(rows, out=None):
    """A Markdown table's rows to stdout and, when given, whole into the file `out`."""
    table = "\n".join(rows) + "\n"
    print(table, end="")
    if out:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(table)
