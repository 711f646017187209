"""rameno.calibrate and rameno.simulate against the command-line tool."""
import numpy as np
import pytest

import rameno
from conftest import DATA, run_cli


def test_simulate_in_memory_is_the_file_the_cli_writes(tmp_path):
    run_cli("simulate", "FLX", "--frames", "120", "--seed", "5", "--gaps", "3", "-o", tmp_path / "cli" / "FLX.tsv")
    sim = rameno.simulate("FLX", frames=120, seed=5, gaps=3)
    assert sim.truth_csv == (tmp_path / "cli" / "FLX.truth.csv").read_text().replace(
        "# subject=FLX.subject.x3d\n", "")
    from_file = rameno.read_trial(tmp_path / "cli" / "FLX.tsv")
    assert from_file.names == sim.trial.names
    # The TSV holds millimetres with 3 decimals: 0.5 um.
    np.testing.assert_allclose(from_file.markers, sim.trial.markers, rtol=0, atol=5e-7)
    assert np.array_equal(np.isnan(from_file.markers), np.isnan(sim.trial.markers))
    assert sim.written == []


def test_simulate_with_output_writes_the_cli_files(tmp_path):
    run_cli("simulate", "ABD", "--frames", "80", "-o", tmp_path / "cli" / "ABD.tsv")
    sim = rameno.simulate("ABD", frames=80, output=tmp_path / "py" / "ABD.tsv")
    for name in ("ABD.tsv", "ABD.truth.csv", "ABD.subject.x3d"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert len(sim.written) == 3


def test_simulate_errors_are_usage_errors():
    with pytest.raises(rameno.UsageError, match="unknown motion"):
        rameno.simulate("NOPE")
    with pytest.raises(rameno.UsageError, match="--height"):
        rameno.simulate("ABD", height=4.0)


def test_the_simulated_truth_is_what_a_solve_is_measured_against():
    sim = rameno.simulate("ABD", frames=300, seed=7, sta=0)
    s = rameno.solve(sim.trial, frames="1:300")
    col = "r_shoulder.y" if "r_shoulder.y" in s.columns else s.columns[-1]
    assert col in sim.truth
    # The solve follows the truth it was simulated from (a few degrees at most for a GH DOF).
    err = np.abs(s.angle(col) - sim.truth[col])
    assert np.nanmedian(err) < 5.0


def test_calibrate_writes_the_subject_the_cli_writes(tmp_path):
    static = tmp_path / "STATIC.tsv"
    run_cli("simulate", "STATIC", "--frames", "60", "--seed", "4", "-o", static)
    run_cli("calibrate", static, "-o", tmp_path / "cli" / "subject.x3d")
    c = rameno.calibrate(static, tmp_path / "py" / "subject.x3d")
    assert (tmp_path / "py" / "subject.x3d").read_bytes() == (tmp_path / "cli" / "subject.x3d").read_bytes()
    assert c.subject_path == str(tmp_path / "py" / "subject.x3d")
    assert c.summary["format"] == "rameno-calibration"
    assert c.summary == __import__("json").loads((tmp_path / "cli" / "subject.calibration.json").read_text()
                                                 .replace(str(tmp_path / "cli"), str(tmp_path / "py")))
    # The subject model solves like any model.
    s = rameno.solve(static, model=c.subject_path, frames="1:20")
    assert s.summary["convergence"]["converged"] == 20


def test_calibrate_options_are_checked():
    with pytest.raises(rameno.UsageError, match="--frames"):
        rameno.CalibrateOptions(frames="x:y")


def test_models_and_marker_sets_read_as_the_cli_lists_them():
    m = rameno.read_model()
    info = run_cli("info", m.path, "--json").stdout
    import json
    counts = json.loads(info)
    assert len(m.joints) == counts["joints"] and len(m.sites) == counts["sites"]
    gh = m.joint("r_shoulder")
    assert gh["parent"] == "r_acromioclavicular"
    assert gh["center"].shape == (3,)
    ts = m.site("r_trigonum_spinae")
    assert ts["joint"] == "r_acromioclavicular"
    s = rameno.read_marker_set("thesis")
    assert {e["site"] for e in s.markers} >= {"r_elbow_lat", "r_elbow_med", "r_deltoid"}
    with pytest.raises(rameno.Error):
        rameno.read_marker_set(DATA / "models" / "rameno-humanoid.x3d")
