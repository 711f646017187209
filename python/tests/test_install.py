"""cmake --install puts a working module where Debian's python3 looks, with its data."""
import os
import pathlib
import subprocess
import sys

import pytest

from conftest import ROOT


def test_the_installed_module_imports_and_finds_its_data(tmp_path):
    build = pathlib.Path(os.environ.get("RAMENO_BUILD_DIR", ROOT / "build"))
    if not (build / "CMakeCache.txt").exists():
        pytest.skip("no build tree to install from")
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", str(build), "--prefix", str(prefix)], check=True, capture_output=True)
    v = f"python{sys.version_info.major}.{sys.version_info.minor}"
    site = prefix / "lib" / v / "dist-packages"
    assert (site / "rameno" / "__init__.py").exists()
    env = {k: val for k, val in os.environ.items() if k not in ("PYTHONPATH", "RAMENO_DATA_DIR")}
    env["PYTHONPATH"] = str(site)
    code = ("import rameno; print(rameno.__version__); print(rameno.data_dir()); "
            "s = rameno.solve(rameno.data_dir() + '/trials/synthetic/FLX.tsv', frames='1:20'); "
            "print(s.summary['convergence']['converged'])")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    version, data, converged = p.stdout.split()
    assert pathlib.Path(data) == prefix / "share" / "rameno" or pathlib.Path(data).resolve() == (prefix / "share" / "rameno").resolve()
    assert converged == "20"
