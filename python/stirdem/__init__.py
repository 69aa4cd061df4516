"""Reads what stirdem writes: a run directory (`load_run`) and a sweep (`load_sweep`).

Every table is a pandas DataFrame whose column names carry their unit, as in the files
(`power_W`, `torque_N_m`, `class_lower_J`); the summary is the dict of summary.json.
"""

from .reader import Run, Sweep, load_run, load_sweep

__all__ = ["Run", "Sweep", "load_run", "load_sweep"]
__version__ = "0.4.0"
