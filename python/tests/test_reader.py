"""stirdem.load_run and load_sweep read what the program wrote, number for number."""
import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

import stirdem
from conftest import ROOT, SHORT, run_stirdem


def csv_rows(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_a_run_is_its_files(mill_run):
    run = stirdem.load_run(mill_run)
    assert run.complete
    assert run.summary == json.loads((mill_run / "summary.json").read_text())
    # Every table, every row, every column (with its unit in its name) at full precision.
    for table, name in [(run.power, "power.csv"), (run.spectra, "spectra.csv"),
                        (run.wear["beads"], "wear/beads.csv"), (run.fields["lab"], "fields/lab.csv")]:
        rows = csv_rows(mill_run / name)
        assert list(table.columns) == list(rows[0].keys())
        assert len(table) == len(rows)
        for column in table.columns:
            if table[column].dtype.kind == "f":
                assert all(float(r[column] or "nan") == pytest.approx(v, rel=0, abs=0, nan_ok=True)
                           for r, v in zip(rows, table[column])), (name, column)
    assert {"time_s", "power_W", "torque_N_m", "dissipation_W"} <= set(run.power.columns)
    # The summary's mean power is the mean of power.csv's intervals.
    assert run.power.power_W.mean() == pytest.approx(run.summary["power_mean_W"], rel=1e-12)
    assert len(run.wear["beads"]) == run.summary["particles"]
    surfaces = {s["name"] for s in run.summary["surfaces"]}
    assert set(run.surfaces) == surfaces
    assert run.case["stirrer"]["speed_rpm"] == run.summary["speed_rpm"]
    assert run.energy is None and run.trajectory is None  # (a scene's)


def test_one_spectrum(mill_run):
    run = stirdem.load_run(mill_run)
    total = run.spectrum("total")
    assert set(total.measure) == {"total"} and set(total.contact_kind) == {"all"}
    assert total.class_lower_J.is_monotonic_increasing
    by_kind = [run.spectrum("total", k) for k in ["bead_bead", "bead_wall", "bead_stirrer"]]
    assert total.events.sum() == sum(k.events.sum() for k in by_kind)
    assert total.dissipation_W.sum() == pytest.approx(
        sum(k.dissipation_W.sum() for k in by_kind), rel=1e-12)
    with pytest.raises(ValueError, match="no spectrum total/nonsense"):
        run.spectrum("total", "nonsense")


def test_frames_are_listed_in_time(mill_run):
    frames = stirdem.load_run(mill_run).frames
    assert list(frames.columns) == ["time_s", "beads", "surfaces"]
    assert frames.time_s.is_monotonic_increasing and frames.time_s.is_unique
    assert all(Path(f).is_file() for f in list(frames.beads) + list(frames.surfaces))


def test_frames_read_in_vtk(mill_run):
    vtk = pytest.importorskip("vtkmodules.all", reason="VTK's Python modules (python3-vtk9)")
    from vtkmodules.util.numpy_support import vtk_to_numpy
    run = stirdem.load_run(mill_run)
    for row in run.frames.itertuples():
        beads = vtk.vtkXMLUnstructuredGridReader()
        beads.SetFileName(row.beads)
        beads.Update()
        grid = beads.GetOutput()
        assert grid.GetNumberOfPoints() == run.summary["particles"]
        assert grid.GetFieldData().GetArray("TimeValue").GetValue(0) == row.time_s
        names = grid.GetFieldData().GetAbstractArray("species_names")
        assert [names.GetValue(k) for k in range(names.GetNumberOfValues())] == \
            [s["name"] for s in run.case["species"]]
        data = grid.GetPointData()
        speed = vtk_to_numpy(data.GetArray("speed_m_s"))
        velocity = vtk_to_numpy(data.GetArray("velocity_m_s"))
        assert (abs(speed - (velocity ** 2).sum(axis=1) ** 0.5) <= 1e-15 + 1e-15 * speed).all()
        surfaces = vtk.vtkXMLPolyDataReader()
        surfaces.SetFileName(row.surfaces)
        surfaces.Update()
        poly = surfaces.GetOutput()
        named = poly.GetFieldData().GetAbstractArray("surface_names")
        assert [named.GetValue(k) for k in range(named.GetNumberOfValues())] == \
            [s["name"] for s in run.summary["surfaces"]]
        assert set(vtk_to_numpy(poly.GetCellData().GetArray("surface"))) == \
            set(range(named.GetNumberOfValues()))
    # In the sampling the beads' losses are there, and add up to about the run's dissipation.
    last = vtk.vtkXMLUnstructuredGridReader()
    last.SetFileName(run.frames.beads.iloc[-1])
    last.Update()
    losses_W = vtk_to_numpy(last.GetOutput().GetPointData().GetArray("dissipated_power_W")).sum()
    assert 0.5 < losses_W / run.summary["dissipation_W"]["total"] < 2


def test_a_sweep_is_its_table_and_its_points(tmp_path):
    r = run_stirdem("sweep", str(ROOT / "examples" / "08_small_pin_mill" / "case.toml"), "--set",
                    "contact.sliding_friction=0.2,0.4", *SHORT, "--jobs", "2", "--out",
                    str(tmp_path / "sweep"))
    assert r.returncode == 0, r.stdout + r.stderr
    sweep = stirdem.load_sweep(tmp_path / "sweep")
    assert len(sweep.table) == 2 and set(sweep.points) == {"point-000", "point-001"}
    for row in sweep.table.itertuples():
        point = sweep.points[f"point-{row.Index:03d}"]
        assert row.power_mean_W == point.summary["power_mean_W"]


def test_not_a_run_says_so(tmp_path):
    with pytest.raises(FileNotFoundError, match="not a stirdem run directory"):
        stirdem.load_run(tmp_path)
    with pytest.raises(FileNotFoundError, match="not a stirdem sweep"):
        stirdem.load_sweep(tmp_path)


def test_the_example_draws_the_figures(mill_run, tmp_path):
    pytest.importorskip("matplotlib")
    r = subprocess.run([sys.executable, str(ROOT / "python" / "examples" / "figures_of_a_run.py"),
                        str(mill_run), "--out", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for name in ["power_from_python.png", "spectrum_from_python.png"]:
        assert (tmp_path / name).stat().st_size > 10000


def test_paraview_opens_the_frames(mill_run, tmp_path):
    import shutil
    pvpython = shutil.which("pvpython")
    if pvpython is None:
        pytest.skip("no pvpython (Debian's python3-paraview)")
    command = [pvpython, str(ROOT / "python" / "stirdem_paraview.py"), str(mill_run),
               "--screenshot", str(tmp_path / "frames.png")]
    if shutil.which("xvfb-run"):  # (off-screen: a virtual display)
        command = ["xvfb-run", "-a", *command]
    for _ in range(3):  # (a virtual display that was slow to start, on a busy machine)
        r = subprocess.run(command, capture_output=True, text=True, timeout=300)
        if "bad X server connection" not in r.stdout + r.stderr:
            break
    assert r.returncode == 0, r.stdout + r.stderr
    matplotlib_image = pytest.importorskip("matplotlib.image")
    pixels = matplotlib_image.imread(tmp_path / "frames.png")[:, :, :3]
    background = pixels[0, 0]
    # The beads and the stirrer cover a good part of the picture.
    assert (abs(pixels - background).sum(axis=2) > 0.1).mean() > 0.1
