"""The run and sweep directories of stirdem, read into a dict and DataFrames."""

from __future__ import annotations

import json
import tomllib
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd


@dataclass
class Run:
    """One run directory. A table the run did not write is None (a dict: empty)."""

    path: Path
    summary: dict
    case: dict  # case.resolved.toml: every option as the run used it
    power: pd.DataFrame | None = None  # power.csv, a row per sampling interval (mill runs)
    spectra: pd.DataFrame | None = None  # spectra.csv, a row per energy class (mill runs)
    energy: pd.DataFrame | None = None  # energy.csv (scene runs)
    trajectory: pd.DataFrame | None = None  # trajectory.csv (scene runs)
    contacts: pd.DataFrame | None = None  # contacts.csv (scene runs)
    fields: dict[str, pd.DataFrame] = field(default_factory=dict)  # fields/<frame>.csv
    surfaces: dict[str, pd.DataFrame] = field(default_factory=dict)  # surfaces/<surface>.csv
    wear: dict[str, pd.DataFrame] = field(default_factory=dict)  # wear/beads.csv, classes.csv
    frames: pd.DataFrame | None = None  # frames.pvd: time_s, beads and surfaces file per frame

    @property
    def complete(self) -> bool:
        return bool(self.summary.get("complete", False))

    def spectrum(self, measure: str = "total", contact_kind: str | None = None,
                 species: str = "all", size_class: str = "all") -> pd.DataFrame:
        """One spectrum of spectra.csv, a row per energy class: measure normal, tangential or
        total; contact_kind bead_bead, bead_wall or bead_stirrer, or None for their sum; a
        species and size class, or "all"."""
        if self.spectra is None:
            raise ValueError(f"{self.path}: no spectra.csv (a scene run has none)")
        s = self.spectra
        rows = s[(s.measure == measure) & (s.species == species) & (s.size_class == size_class)]
        if contact_kind is not None:
            rows = rows[rows.contact_kind == contact_kind]
        if rows.empty:
            raise ValueError(f"{self.path}: no spectrum {measure}/{contact_kind or 'any kind'}/"
                             f"{species}/{size_class} in spectra.csv")
        if contact_kind is None:  # the kinds share the classes: sum them class by class
            rows = (rows.groupby(["class_lower_J", "class_upper_J"], as_index=False)
                    [["events", "dissipated_J", "events_per_s", "dissipation_W"]].sum())
            rows.insert(0, "measure", measure)
            rows.insert(1, "contact_kind", "all")
        return rows.sort_values("class_lower_J").reset_index(drop=True)


@dataclass
class Sweep:
    """A sweep directory: its table (sweep.csv) and each point's run, by point name."""

    path: Path
    table: pd.DataFrame
    points: dict[str, Run]


def _read_csv(path: Path) -> pd.DataFrame:
    # (stirdem writes the shortest text that reads back to the same double: keep it so)
    return pd.read_csv(path, float_precision="round_trip")


def _table(path: Path) -> pd.DataFrame | None:
    return _read_csv(path) if path.is_file() else None


def _tables(folder: Path) -> dict[str, pd.DataFrame]:
    if not folder.is_dir():
        return {}
    return {p.stem: _read_csv(p) for p in sorted(folder.glob("*.csv"))}


def _frames(pvd: Path) -> pd.DataFrame | None:
    if not pvd.is_file():
        return None
    by_time: dict[float, dict] = {}
    for ds in ElementTree.parse(pvd).getroot().iter("DataSet"):
        t = float(ds.get("timestep"))
        row = by_time.setdefault(t, {"time_s": t})
        row[ds.get("name", "beads")] = str(pvd.parent / ds.get("file"))
    return pd.DataFrame(sorted(by_time.values(), key=lambda r: r["time_s"]))


def load_run(path) -> Run:
    """Reads a run directory (a finished run, or one stopped early: see Run.complete)."""
    path = Path(path)
    summary_file = path / "summary.json"
    if not summary_file.is_file():
        raise FileNotFoundError(f"{path}: not a stirdem run directory (no summary.json)")
    case_file = path / "case.resolved.toml"
    return Run(
        path=path,
        summary=json.loads(summary_file.read_text()),
        case=tomllib.loads(case_file.read_text()) if case_file.is_file() else {},
        power=_table(path / "power.csv"),
        spectra=_table(path / "spectra.csv"),
        energy=_table(path / "energy.csv"),
        trajectory=_table(path / "trajectory.csv"),
        contacts=_table(path / "contacts.csv"),
        fields=_tables(path / "fields"),
        surfaces=_tables(path / "surfaces"),
        wear=_tables(path / "wear"),
        frames=_frames(path / "frames.pvd"),
    )


def load_sweep(path) -> Sweep:
    """Reads a sweep directory: sweep.csv and every point directory that holds a run."""
    path = Path(path)
    table = path / "sweep.csv"
    if not table.is_file():
        raise FileNotFoundError(f"{path}: not a stirdem sweep (no sweep.csv; stirdem sweep "
                                f"--collect {path} writes it)")
    points = {p.name: load_run(p) for p in sorted(path.glob("point-*"))
              if (p / "summary.json").is_file()}
    return Sweep(path=path, table=_read_csv(table), points=points)
