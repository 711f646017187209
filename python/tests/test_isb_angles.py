"""angles-isb.csv against an ISB computation of its own from the solved Sites (sites.csv): Wu et al.
2005's segment frames built in numpy from the landmarks, decomposed Y-X-Y and Y-X-Z."""
import numpy as np

from conftest import DATA, run_cli


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def frames(x, y, z):
    return np.stack([x, y, z], axis=-1)  # columns: the segment's axes


def thorax(ij, px, c7, t8):
    lower, upper = (px + t8) / 2, (ij + c7) / 2
    y = unit(upper - lower)
    z = unit(np.cross(ij - lower, c7 - lower))
    z = unit(z - np.sum(z * y, -1, keepdims=True) * y)
    return frames(np.cross(y, z), y, z)


def clavicle(sc, ac, ty):
    z = unit(ac - sc)
    x = unit(np.cross(ty, z))
    return frames(x, np.cross(z, x), z)


def scapula(aa, ts, ai):
    z = unit(aa - ts)
    x = unit(np.cross(ai - aa, ts - aa))
    x = unit(x - np.sum(x * z, -1, keepdims=True) * z)
    return frames(x, np.cross(z, x), z)


def humerus(gh, el, em):
    y = unit(gh - (el + em) / 2)
    x = unit(np.cross(el - gh, em - gh))
    x = unit(x - np.sum(x * y, -1, keepdims=True) * y)
    return frames(x, y, np.cross(x, y))


def rel(a, b):
    return np.einsum("fji,fjk->fik", a, b)  # a^T b


def yxy(r):
    # R = Ry(plane) Rx(-elevation) Ry(axial)
    return np.degrees(np.stack([np.arctan2(-r[:, 0, 1], -r[:, 2, 1]), np.arccos(np.clip(r[:, 1, 1], -1, 1)),
                                np.arctan2(-r[:, 1, 0], r[:, 1, 2])], axis=1))


def yxz(r):
    # R = Ry(a) Rx(b) Rz(c)
    return np.degrees(np.stack([np.arctan2(r[:, 0, 2], r[:, 2, 2]), np.arcsin(np.clip(-r[:, 1, 2], -1, 1)),
                                np.arctan2(r[:, 1, 0], r[:, 1, 1])], axis=1))


def wrap(d):
    return (d + 180.0) % 360.0 - 180.0


def test_angles_isb_match_an_independent_isb_computation(tmp_path):
    for motion in ("ABD", "FLX"):
        out = tmp_path / motion
        run_cli("solve", DATA / "trials" / "synthetic" / f"{motion}.tsv", "--format", "csv,sites", "--decimals", "10",
                "-o", out)
        names = open(out / "sites.csv").readline().strip().split(",")
        sites = np.loadtxt(out / "sites.csv", delimiter=",", skiprows=1)
        axes = np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]], dtype=float)  # the trial's lab (x,z,-y) to the model's

        def site(n):
            k = names.index(f"{n}.x")
            return sites[:, k:k + 3] @ axes.T

        t = thorax(*(site(n) for n in ("incisura_jugularis", "processus_xiphoideus", "c7_spinous", "t8_spinous")))
        c = clavicle(site("r_sternoclavicular_site"), site("r_acromioclavicular_site"), t[:, :, 1])
        s = scapula(site("r_angulus_acromialis"), site("r_trigonum_spinae"), site("r_angulus_inferior"))
        h = humerus(site("r_glenohumeral_site"), site("r_humerus_lateral_epicondyle"), site("r_humerus_medial_epicondyle"))
        ht, gh = yxy(rel(t, h)), yxy(rel(s, h))
        st, sc, ac = yxz(rel(t, s)), yxz(rel(t, c)), yxz(rel(c, s))
        mine = {
            "ht.plane_of_elevation": ht[:, 0], "ht.elevation": ht[:, 1], "ht.axial_rotation": ht[:, 2],
            "gh.plane_of_elevation": gh[:, 0], "gh.elevation": gh[:, 1], "gh.axial_rotation": gh[:, 2],
            "st.internal_rotation": st[:, 0], "st.upward_rotation": -st[:, 1], "st.posterior_tilt": st[:, 2],
            "sc.retraction": -sc[:, 0], "sc.elevation": -sc[:, 1], "sc.posterior_rotation": sc[:, 2],
            "ac.y": ac[:, 0], "ac.x": ac[:, 1], "ac.z": ac[:, 2],
        }
        header = open(out / "angles-isb.csv").readline().strip().split(",")
        table = np.loadtxt(out / "angles-isb.csv", delimiter=",", skiprows=1)
        assert header[2:] == list(mine)
        assert table.shape[0] == sites.shape[0] == 1400
        # Where the humerus hangs along the thorax (or the scapula), plane and axial rotation of a
        # Y-X-Y decomposition are not defined apart: those cells are compared above 5 deg of elevation.
        defined = {"ht": ht[:, 1] > 5.0, "gh": gh[:, 1] > 5.0}
        assert defined["ht"].sum() > 700
        for k, name in enumerate(header[2:]):
            keep = defined.get(name[:2], np.ones(len(table), bool)) if name.split(".")[1] != "elevation" else \
                np.ones(len(table), bool)
            # sites.csv holds 1 um: a few ten-thousandths of a degree.
            err = np.abs(wrap(table[keep, k + 2] - mine[name][keep]))
            assert err.max() < 0.01, (motion, name, err.max())
        # The humerus is raised above 120 deg in abduction and flexion: the file shows it.
        assert table[:, 3].max() > 120


def test_python_gives_the_file_s_isb_angles(tmp_path):
    import rameno
    run_cli("solve", DATA / "trials" / "synthetic" / "FLX.tsv", "--decimals", "12", "-o", tmp_path)
    header = open(tmp_path / "angles-isb.csv").readline().strip().split(",")
    table = np.loadtxt(tmp_path / "angles-isb.csv", delimiter=",", skiprows=1)
    s = rameno.solve(DATA / "trials" / "synthetic" / "FLX.tsv")
    assert s.isb_columns == header[2:]
    assert np.nanmax(np.abs(s.isb_angles - table[:, 2:])) <= 1e-12
