"""Runs stirdem once, on the small pin mill shortened, with the fields, the wear and frames
recorded, for every test to read (STIRDEM_EXECUTABLE names the program; CTest sets it)."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))


def stirdem_executable() -> str:
    exe = os.environ.get("STIRDEM_EXECUTABLE", str(ROOT / "build" / "release" / "src" / "stirdem"))
    if not Path(exe).is_file():
        pytest.skip(f"no stirdem program at {exe} (build it, or set STIRDEM_EXECUTABLE)")
    return exe


def run_stirdem(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([stirdem_executable(), *args], cwd=cwd, capture_output=True, text=True)


SHORT = ["--set", "run.spin_up_revolutions=1", "--set", "run.sampling_revolutions=2"]


@pytest.fixture(scope="session")
def mill_run(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("mill") / "run"
    r = run_stirdem("run", str(ROOT / "examples" / "08_small_pin_mill" / "case.toml"), "--out",
                    str(out), *SHORT, "--set", "fields.record=true", "--set", "wear.record=true",
                    "--set", "output.frame_interval_s=0.05", "--set",
                    'output.frame_stages=["spin_up", "sampling"]')
    assert r.returncode == 0, r.stdout + r.stderr
    return out
