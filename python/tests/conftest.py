"""Shared set-up of the Python tests: the CLI built next to the module, the bundled trials."""
import csv
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "data"
TRIALS = sorted((DATA / "trials" / "synthetic").glob("*.tsv"))


def cli_path():
    cli = os.environ.get("RAMENO_CLI")
    if not cli:
        cli = str(pathlib.Path(os.environ.get("RAMENO_BUILD_DIR", ROOT / "build")) / "bin" / "rameno")
    return cli


def run_cli(*args, check=True):
    """Runs the command-line tool; returns the completed process."""
    p = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"rameno {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}")
    return p


def read_angles_csv(path):
    """angles.csv as (frames, DOF column names, frames x DOFs array); the quality column left out."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    keep = [i for i, h in enumerate(header) if h != "quality"]
    data = np.array([[float(r[i]) if r[i] else np.nan for i in keep] for r in rows[1:]])
    return data[:, 0].astype(np.int64), [header[i] for i in keep][2:], data[:, 2:]


def summary_without_timings(path_or_dict):
    s = path_or_dict if isinstance(path_or_dict, dict) else json.loads(pathlib.Path(path_or_dict).read_text())
    for key in ("solve_seconds", "frames_per_second"):
        s.get("timing", {}).pop(key, None)
        s.pop(key, None)
    return s


@pytest.fixture(scope="session")
def abd_path():
    return DATA / "trials" / "synthetic" / "ABD.tsv"
