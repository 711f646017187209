"""rameno.solve against the command-line tool, in-memory trials, errors, options."""
import csv
import pathlib
import pickle
import threading
import time

import numpy as np
import pytest

import rameno
from conftest import DATA, TRIALS, read_angles_csv, run_cli, summary_without_timings


def test_version_is_the_cli_version():
    out = run_cli("--version").stdout.strip()
    assert out == f"rameno {rameno.__version__}"


@pytest.mark.parametrize("trial", TRIALS, ids=lambda p: p.stem)
def test_python_and_cli_give_the_same_angles_to_1e_12(trial, tmp_path):
    # The CLI's angles.csv with 12 decimals holds every digit down to 5e-13 deg.
    run_cli("solve", trial, "--decimals", "12", "-o", tmp_path / "cli")
    frames, columns, cli = read_angles_csv(tmp_path / "cli" / "angles.csv")
    s = rameno.solve(trial)
    assert s.columns == columns
    assert np.array_equal(s.frames, frames)
    assert s.angles.shape == cli.shape
    assert np.nanmax(np.abs(s.angles - cli)) <= 1e-12
    assert np.array_equal(np.isnan(s.angles), np.isnan(cli))
    with open(tmp_path / "cli" / "angles.csv") as f:
        header = f.readline().strip().split(",")
        q = header.index("quality")
        assert s.quality == [line.rstrip("\n").split(",")[q] for line in f]
    # The summary is the one the CLI writes, timings aside.
    assert summary_without_timings(s.summary) == summary_without_timings(tmp_path / "cli" / "summary.json")


def test_output_writes_the_files_the_cli_writes(abd_path, tmp_path):
    args = ["--solver", "dls", "--format", "csv,mot,sites"]
    run_cli("solve", abd_path, *args, "-o", tmp_path / "cli")
    s = rameno.solve(abd_path, solver="dls", format="csv,mot,sites", output=tmp_path / "py")
    names = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert sorted(p.name for p in (tmp_path / "py").iterdir()) == names
    for name in names:
        if name == "summary.json":
            assert summary_without_timings(tmp_path / "py" / name) == summary_without_timings(tmp_path / "cli" / name)
        else:
            assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert sorted(pathlib.Path(p).name for p in s.written) == names


def _csv_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[i]) if r[i] else np.nan for r in rows[1:]]) for i, name in enumerate(rows[0])
            if name not in ("worst_marker",) and not name.endswith(".criterion") and name != "criterion"}


def test_sites_and_residuals_match_the_cli_files(abd_path, tmp_path):
    run_cli("solve", abd_path, "--format", "csv,sites", "-o", tmp_path)
    s = rameno.solve(abd_path)
    sites = _csv_columns(tmp_path / "sites.csv")
    assert len(s.site_names) * 3 + 2 == len(sites)
    for name in ("r_trigonum_spinae", "r_angulus_inferior", "r_glenohumeral_site"):  # 6 decimals (1 um)
        for k, axis in enumerate("xyz"):
            np.testing.assert_allclose(s.site(name)[:, k], sites[f"{name}.{axis}"], rtol=0, atol=5e-7)
    res = _csv_columns(tmp_path / "residuals.csv")
    for k, marker in enumerate(s.residual_names):  # 3 decimals
        np.testing.assert_allclose(s.residuals[:, k], res[f"{marker}_mm"], rtol=0, atol=5e-4)
    np.testing.assert_allclose(s.marker_rms_mm(), res["rms_mm"], rtol=0, atol=5e-4)


def _gappy_trial(tmp_path):
    """A simulated trial with gaps (NaN) in the file, made by the CLI."""
    path = tmp_path / "gappy.tsv"
    run_cli("simulate", "ABD", "--frames", "300", "--gaps", "25", "--seed", "3", "-o", path)
    return path


def test_an_array_with_nan_gaps_gives_the_answer_of_its_file(tmp_path):
    path = _gappy_trial(tmp_path)
    from_file = rameno.read_trial(path)
    assert np.isnan(from_file.markers).any(), "the simulated trial should have gaps"
    # The same trial from plain arrays, as a user's own pipeline would hand them over.
    arrays = rameno.Trial(from_file.markers.copy(), list(from_file.names), from_file.rate_hz,
                          frames=from_file.frames.copy(), times=from_file.times.copy(), axes=from_file.axes)
    a = rameno.solve(path)
    b = rameno.solve(arrays)
    assert a.columns == b.columns
    assert np.array_equal(a.angles, b.angles, equal_nan=True)
    assert np.array_equal(a.residuals, b.residuals, equal_nan=True)
    assert a.summary["convergence"] == b.summary["convergence"]


def test_gaps_in_the_array_are_gaps_to_the_solver(tmp_path):
    trial = rameno.read_trial(DATA / "trials" / "synthetic" / "ABD.tsv")
    markers = trial.markers.copy()
    markers[100:140, trial.names.index("r_elbow_lat"), :] = np.nan
    s = rameno.solve(rameno.Trial(markers, trial.names, trial.rate_hz, trial.frames, trial.times, trial.axes),
                     no_clean=True, fill="none")
    el = s.residual_names.index("r_elbow_lat")
    assert np.isnan(s.residuals[100:140, el]).all()
    assert np.isfinite(s.residuals[:100, el]).all()


@pytest.mark.parametrize("shape", [(10, 4), (10, 2, 2), (10, 3, 3, 1)])
def test_a_bad_array_shape_raises_a_clear_error(shape):
    with pytest.raises(rameno.UsageError, match=r"frames x markers x 3"):
        rameno.Trial(np.zeros(shape), ["A", "B"], 100.0)


def test_names_that_do_not_fit_the_array_raise():
    with pytest.raises(rameno.UsageError, match=r"3 markers .* names has 2"):
        rameno.Trial(np.zeros((5, 3, 3)), ["A", "B"], 100.0)
    with pytest.raises(rameno.UsageError, match="rate_hz"):
        rameno.Trial(np.zeros((5, 2, 3)), ["A", "B"], 0.0)


def test_a_bad_file_raises_an_error_with_its_file_and_line(tmp_path):
    bad = tmp_path / "bad.trc"
    bad.write_text("PathFileType\t4\t(X/Y/Z)\tbad.trc\nDataRate\tCameraRate\tNumFrames\nnot numbers\n")
    with pytest.raises(rameno.Error) as e:
        rameno.read_trial(bad)
    assert e.value.file == str(bad)
    assert e.value.line > 0
    assert str(bad) in str(e.value)
    assert not isinstance(e.value, rameno.UsageError)


def test_a_missing_file_names_it():
    with pytest.raises(rameno.Error, match="no-such-trial.tsv"):
        rameno.solve("no-such-trial.tsv")


def test_options_are_checked_as_the_cli_checks_them():
    with pytest.raises(rameno.UsageError, match="--solver must be ccd, dls, jt or lm"):
        rameno.SolveOptions(solver="nope")
    with pytest.raises(rameno.UsageError, match="--loss is an option of --solver lm"):
        rameno.solve(DATA / "trials" / "synthetic" / "ABD.tsv", solver="dls", loss="huber")
    with pytest.raises(rameno.UsageError):
        rameno.SolveOptions(no_such_option=1)


def test_options_pickle_and_mean_the_same(abd_path):
    o = rameno.SolveOptions(solver="dls", rhythm=0.2, frames="1:200")
    back = pickle.loads(pickle.dumps(o))
    assert back == o and back.arguments() == ["--solver", "dls", "--rhythm", "0.2", "--frames", "1:200"]
    a = rameno.solve(abd_path, options=o)
    b = rameno.solve(abd_path, options=back)
    assert np.array_equal(a.angles, b.angles)
    assert a.angles.shape[0] == 200


def test_solution_and_trial_pickle(abd_path):
    t = rameno.read_trial(abd_path)
    s = rameno.solve(t, frames="1:50")
    t2, s2 = pickle.loads(pickle.dumps((t, s)))
    assert np.array_equal(t2.markers, t.markers, equal_nan=True) and t2.names == t.names
    assert np.array_equal(s2.angles, s.angles) and s2.summary == s.summary


def test_the_gil_is_released_while_solving(abd_path):
    # While one thread solves, this one must keep running: with the GIL held through the C++
    # solve it would stall for the whole solve.
    trial = rameno.read_trial(abd_path)
    result = {}

    def work():
        t0 = time.perf_counter()
        result["s"] = rameno.solve(trial)
        result["seconds"] = time.perf_counter() - t0

    th = threading.Thread(target=work)
    stamps = []
    th.start()
    while th.is_alive():
        stamps.append(time.perf_counter())
        time.sleep(0.001)
    th.join()
    gaps = np.diff(stamps)
    assert result["s"].angles.shape[0] == trial.frame_count
    assert len(stamps) > 10
    assert gaps.max() < 0.5 * result["seconds"], (gaps.max(), result["seconds"])


def test_threads_solve_trials_in_parallel_with_the_serial_answer():
    paths = TRIALS[:2]
    serial = [rameno.solve(p).angles for p in paths]
    out = [None] * len(paths)

    def work(i):
        out[i] = rameno.solve(paths[i]).angles

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(paths))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(serial, out):
        assert np.array_equal(a, b)
