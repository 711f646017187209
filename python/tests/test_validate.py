"""rameno validate (CLI and Python) on a simulated subject whose scapula markers are measured:
the reported errors are the ones computed independently from the files."""
import json

import numpy as np
import pytest

import rameno
from conftest import run_cli

SCAPULA = ["r_angulus_acromialis", "r_trigonum_spinae", "r_angulus_inferior"]


@pytest.fixture(scope="module")
def subject(tmp_path_factory):
    d = tmp_path_factory.mktemp("validate")
    run_cli("simulate", "STATIC", "--scapula-markers", "--frames", "60", "--seed", "3", "-o", d / "static.tsv")
    run_cli("simulate", "ABD", "--scapula-markers", "--frames", "500", "--seed", "3", "-o", d / "abd.tsv")
    return d


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def test_validate_reports_the_error_computed_from_its_files(subject, tmp_path):
    out = tmp_path / "cli"
    p = run_cli("validate", subject / "abd.tsv", "--static", subject / "static.tsv", "--markers", "thesis-scapula",
                "--hold-out", ",".join(SCAPULA), "--format", "csv,sites", "-o", out)
    v = json.loads((out / "validation.json").read_text())
    assert set(v["held_out"]) == set(SCAPULA)
    # Independently: the measured markers (the trial file) against the solved Sites (sites.csv).
    trial = rameno.read_trial(subject / "abd.tsv")
    names = open(out / "sites.csv").readline().strip().split(",")
    sites = np.loadtxt(out / "sites.csv", delimiter=",", skiprows=1)
    for m in SCAPULA:
        measured = trial.marker(m)
        k = names.index(f"{m}.x")
        solved = sites[:, k:k + 3]
        d = np.linalg.norm(measured - solved, axis=1) * 1000
        # sites.csv holds 1 um, the trial 1 um: the RMS agrees to a few thousandths of a millimetre.
        assert abs(np.sqrt(np.mean(d ** 2)) - v["held_out"][m]["rms_mm"]) < 0.01, m
        assert abs(d.max() - v["held_out"][m]["max_mm"]) < 0.01, m
        assert v["held_out"][m]["frames"] == len(d)
    # The rigid floor: the three Sites (one rigid scapula: their geometry in any solved frame) fitted
    # to the three measured markers frame by frame, by Kabsch here.
    geometry = np.stack([sites[0, names.index(f"{m}.x"):names.index(f"{m}.x") + 3] for m in SCAPULA])
    measured = np.stack([trial.marker(m) for m in SCAPULA], axis=1)  # frames x 3 x 3
    residual = []
    for q in measured:
        pc, qc = geometry.mean(0), q.mean(0)
        u, _, vt = np.linalg.svd((geometry - pc).T @ (q - qc))
        d = np.sign(np.linalg.det(vt.T @ u.T))
        r = vt.T @ np.diag([1, 1, d]) @ u.T
        residual.append(np.linalg.norm((geometry - pc) @ r.T + qc - q, axis=1) * 1000)
    residual = np.array(residual)
    for k, m in enumerate(SCAPULA):
        floor = v["held_out"][m]["rigid_floor"]
        assert abs(np.sqrt(np.mean(residual[:, k] ** 2)) - floor["rms_mm"]) < 0.01, m
        # Bone-fixed markers with 1 mm of noise: what is left after a rigid fit is the noise.
        assert floor["rms_mm"] < 2.0, m
    # No rigid pose of the scapula fits its markers better than the best one.
    assert sum(v["held_out"][m]["rigid_floor"]["rms_mm"] ** 2 for m in SCAPULA) <= \
        sum(v["held_out"][m]["rms_mm"] ** 2 for m in SCAPULA)
    # The scapula's angles are compared, with bins of 30 deg that cover every solved frame.
    assert set(v["scapula_deg"]) == {"internal_rotation", "upward_rotation", "posterior_tilt"}
    assert sum(b["frames"] for b in v["elevation_bins"]) == v["solve"]["frames"] == 500
    assert all(b["elevation_to_deg"] - b["elevation_from_deg"] == pytest.approx(30) for b in v["elevation_bins"])
    assert (out / "validation.svg").read_text().startswith("<svg")
    assert "held-out markers" in p.stdout


def test_the_scapula_angles_match_an_independent_isb_computation(subject, tmp_path):
    # The measured scapula's ISB angles relative to the thorax, computed here from the markers and
    # the solved thorax Sites, against what validate reports for the solved scapula (from sites.csv).
    out = tmp_path / "py"
    val = rameno.validate(subject / "abd.tsv", subject / "static.tsv", SCAPULA, out, markers="thesis-scapula",
                          format="csv,sites")
    names = open(out / "sites.csv").readline().strip().split(",")
    sites = np.loadtxt(out / "sites.csv", delimiter=",", skiprows=1)
    trial = rameno.read_trial(subject / "abd.tsv")
    axes = np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]], dtype=float)  # lab (Z up) -> model (Y up), "x,z,-y"

    def site(n):
        k = names.index(f"{n}.x")
        return sites[:, k:k + 3] @ axes.T

    def marker(n):
        return trial.marker(n) @ axes.T

    ij, px, c7, t8 = (site(n) for n in ("incisura_jugularis", "processus_xiphoideus", "c7_spinous", "t8_spinous"))
    y_t = unit((ij + c7) / 2 - (px + t8) / 2)
    z_t = unit(np.cross(c7 - ij, (px + t8) / 2 - ij))
    z_t *= np.sign(np.sum(z_t * np.array([-1.0, 0, 0]), axis=1))[:, None]  # the subject's right is model -X
    x_t = np.cross(y_t, z_t)
    thorax = np.stack([x_t, y_t, z_t], axis=-1)

    def scapula(aa, ts, ai):
        z = unit(aa - ts)
        x = unit(np.cross(ai - aa, ts - aa))
        x *= np.sign(np.sum(x * x_t, axis=1))[:, None]  # forward
        y = np.cross(z, x)
        return np.stack([x, y, z], axis=-1)

    def yxz(r):
        # R = Ry(a) Rx(b) Rz(c): b = asin(-r12), a = atan2(r02, r22), c = atan2(r10, r11)
        b = np.arcsin(np.clip(-r[:, 1, 2], -1, 1))
        a = np.arctan2(r[:, 0, 2], r[:, 2, 2])
        c = np.arctan2(r[:, 1, 0], r[:, 1, 1])
        return np.degrees(np.stack([a, -b, c], axis=1))  # internal rotation, upward rotation, posterior tilt

    rel = lambda s: np.einsum("fji,fjk->fik", thorax, s)
    measured = yxz(rel(scapula(*(marker(n) for n in SCAPULA))))
    solved = yxz(rel(scapula(*(site(n) for n in SCAPULA))))
    diff = solved - measured
    rms = np.sqrt(np.mean(diff ** 2, axis=0))
    rep = val.summary["scapula_deg"]
    # The thorax here is built from the solved Sites of four vertebrae and the sternum, the report's
    # is the sternum segment's rest frame carried by it: they differ by the spine's bending, which
    # the difference solved - measured cancels to first order.
    for k, name in enumerate(("internal_rotation", "upward_rotation", "posterior_tilt")):
        assert abs(rms[k] - rep[name]["rms"]) < 0.05, (name, rms[k], rep[name]["rms"])
    assert val.held_out_rms_mm().keys() == set(SCAPULA)
    assert any(w.endswith("validation.svg") for w in val.written)
    # validation.csv, frame by frame: the report's figures come from it, and its differences are the
    # ones computed here.
    header = open(out / "validation.csv").readlines()[1].strip().split(",")
    rows = np.loadtxt(out / "validation.csv", delimiter=",", skiprows=2)
    assert len(rows) == rep["internal_rotation"]["frames"] == len(diff)
    for k, name in enumerate(("internal_rotation", "upward_rotation", "posterior_tilt")):
        d = rows[:, header.index(f"solved.{name}")] - rows[:, header.index(f"measured.{name}")]
        assert abs(np.sqrt(np.mean(d ** 2)) - rep[name]["rms"]) < 0.01, name
        assert np.sqrt(np.mean((d - diff[:, k]) ** 2)) < 0.1, name
    assert np.all(np.diff(rows[:, 0]) > 0) and np.all((rows[:, 2] >= 0) & (rows[:, 2] <= 180))


def test_validate_needs_held_out_markers(subject, tmp_path):
    with pytest.raises(rameno.UsageError, match="--hold-out"):
        rameno.validate(subject / "abd.tsv", subject / "static.tsv", "", tmp_path, markers="thesis-scapula")
    p = run_cli("validate", subject / "abd.tsv", "--static", subject / "static.tsv", "--markers", "thesis-scapula",
                "--hold-out", "no_such_marker", "-o", tmp_path / "x", check=False)
    assert p.returncode != 0 and "no_such_marker" in p.stderr
