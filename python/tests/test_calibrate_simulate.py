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


def gh_rotation(x, y, z):
    """The glenohumeral rotation of its DOFs x, y, z (degrees) in the joint's anatomical frame: the
    sequence y, z, x (anatomy/shoulder.cpp), the first innermost (SPEC §8.1.1): R = R_x R_z R_y. The
    angle between two such rotations does not depend on the frame they are written in."""
    def about(axis, a):
        c, s = np.cos(np.radians(a)), np.sin(np.radians(a))
        r = np.zeros((len(a), 3, 3))
        i, j = [(1, 2), (2, 0), (0, 1)][axis]
        r[:, axis, axis] = 1
        r[:, i, i], r[:, j, j], r[:, i, j], r[:, j, i] = c, c, -s, s
        return r
    return about(0, x) @ about(2, z) @ about(1, y)


def test_the_simulated_truth_is_what_a_solve_is_measured_against():
    sim = rameno.simulate("ABD", frames=300, seed=7, sta=0)
    s = rameno.solve(sim.trial, frames="1:300")
    cols = ["r_shoulder.x", "r_shoulder.y", "r_shoulder.z"]
    assert all(c in s.columns and c in sim.truth for c in cols)
    # The solve follows the truth it was simulated from: the glenohumeral orientation within a few
    # degrees. (Its Euler angles themselves need not match: the abduction takes the GH's middle
    # angle, z, through 90 degrees, where y and x stand for one rotation together.)
    solved = gh_rotation(*(s.angle(c) for c in cols))
    truth = gh_rotation(*(np.asarray(sim.truth[c]) for c in cols))
    cos = (np.einsum("fij,fij->f", solved, truth) - 1) / 2
    err = np.degrees(np.arccos(np.clip(cos, -1, 1)))
    assert np.nanmedian(err) < 5.0
    # Until the arm first nears the GH's gimbal the Euler angles themselves follow the truth, each
    # within a few degrees (median); past it they may stay on the other branch.
    z = np.abs(np.asarray(sim.truth["r_shoulder.z"]))
    first = int(np.argmax(z >= 60)) if np.any(z >= 60) else len(z)
    below = np.arange(len(z)) < first
    assert below.sum() > 50
    for c in cols:
        assert np.nanmedian(np.abs(s.angle(c) - np.asarray(sim.truth[c]))[below]) < 5.0, c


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
