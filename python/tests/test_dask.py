"""docs/PYTHON.md's cluster example on a LocalCluster of 2 workers: the command line's answers."""
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT, TRIALS, read_angles_csv, run_cli

pytest.importorskip("distributed")


def test_the_cluster_example_gives_the_cli_results(tmp_path):
    block = re.findall(r"```python\n(.*?)```", (ROOT / "docs" / "PYTHON.md").read_text(), flags=re.S)[1]
    assert "LocalCluster(n_workers=2" in block
    # The example as written, then the solutions saved for the comparison below.
    script = tmp_path / "cluster.py"
    script.write_text(block + "\n    import pickle\n    pickle.dump({n: (s.columns, s.angles) for n, s in solutions.items()},"
                      " open('solutions.pkl', 'wb'))\n")
    p = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=600,
                       env={**os.environ})
    assert p.returncode == 0, p.stderr[-3000:]
    import pickle
    solutions = pickle.load(open(tmp_path / "solutions.pkl", "rb"))
    assert sorted(solutions) == sorted(t.name for t in TRIALS)
    for trial in TRIALS:
        out = tmp_path / "cli" / trial.stem
        run_cli("solve", trial, "--frames", "1:1400", "--decimals", "12", "-o", out)
        _, columns, cli = read_angles_csv(out / "angles.csv")
        cols, angles = solutions[trial.name]
        assert cols == columns
        assert np.nanmax(np.abs(angles - cli)) <= 1e-12, trial.name
    assert p.stdout.count("frames converged") == len(TRIALS)
