"""rameno: motion-capture markers to joint rotations of an anatomically realistic H-Anim humanoid.

Inverse kinematics with a sternoclavicular-acromioclavicular-glenohumeral shoulder, from Python,
on numpy arrays. The functions take the options of the command-line tool by the same names
(``--max-gap`` is ``max_gap=``) and have the same defaults, and run the same library pipeline:
``rameno.solve(path)`` gives what ``rameno solve path`` writes, in memory.

Units: metres for positions, degrees for angles, millimetres for marker errors (as the files).

    >>> import rameno
    >>> trial = rameno.read_trial("data/trials/synthetic/ABD.tsv")
    >>> solution = rameno.solve(trial)
    >>> solution.angles.shape          # frames x solved DOFs, degrees
    >>> solution.summary["convergence"]

See docs/PYTHON.md for the guide and the reference.
"""

from __future__ import annotations

import json as _json
import os as _os

import numpy as _np

from . import _paths
from . import _rameno

__version__ = _rameno.__version__

__all__ = [
    "Error", "UsageError", "Trial", "Solution", "Calibration", "SolveOptions", "CalibrateOptions",
    "Simulation", "Validation", "Model", "MarkerSet", "read_model", "read_marker_set", "read_trial", "solve", "calibrate", "simulate", "validate", "data_dir", "__version__",
]


class Error(RuntimeError):
    """A file or the data could not be used (the command-line tool's exit code 1).

    Attributes: ``file`` (the path, or "" when the error is about no file), ``line`` (1-based, 0
    when unknown) and ``message`` (the cause without the place). ``str(error)`` gives
    ``file:line: message`` as the command-line tool prints it.
    """

    def __init__(self, text, file="", line=0, message=""):
        super().__init__(text)
        self.file = file
        self.line = line
        self.message = message or text


class UsageError(Error, ValueError):
    """An option or argument the caller gave is not allowed (the command-line tool's exit code 2)."""


_rameno._set_exception_types(Error, UsageError)
if _paths.DATA_DIR and _os.path.isdir(_paths.DATA_DIR):
    _rameno._set_data_dir(_paths.DATA_DIR)


def data_dir():
    """The folder of the bundled models, marker sets and sample trials ($RAMENO_DATA_DIR overrides it)."""
    return _rameno._data_dir()


# --- options ------------------------------------------------------------------------------------

# Options that may be given several times on the command line (a list gives each element once).
_REPEATED = {"functional", "probing"}
# Flags whose False is a flag of its own.
_NEGATED = {"clean": "--no-clean"}


def _arguments(options):
    """The command line's arguments for keyword options: ``max_gap=10`` is ``--max-gap 10``."""
    args = []
    for key, value in options.items():
        if value is None:
            continue
        flag = "--" + key.replace("_", "-")
        if isinstance(value, bool):
            if value:
                args.append(flag)
            elif key in _NEGATED:
                args.append(_NEGATED[key])
            continue
        if isinstance(value, (list, tuple)):
            if key in _REPEATED:
                for v in value:
                    args += [flag, str(v)]
            else:
                args += [flag, ",".join(str(v) for v in value)]
            continue
        if isinstance(value, float):
            value = repr(value)
        args += [flag, str(value)]
    return args


class _Options:
    _command = ""
    _check = None

    def __init__(self, **options):
        self.options = dict(options)
        type(self)._check(_arguments(self.options))

    def merged(self, **more):
        """A copy with ``more`` options added (they override the same names)."""
        out = dict(self.options)
        out.update(more)
        return type(self)(**out)

    def arguments(self):
        """The command line's arguments these options stand for, e.g. ['--solver', 'dls']."""
        return _arguments(self.options)

    def __eq__(self, other):
        return type(self) is type(other) and self.options == other.options

    def __repr__(self):
        inner = ", ".join(f"{k}={v!r}" for k, v in self.options.items())
        return f"rameno.{type(self).__name__}({inner})"


class SolveOptions(_Options):
    """Options of ``rameno solve``, checked when made, by the command line's names.

    ``SolveOptions(solver="dls", rhythm=0.2, frames="80:1200")`` is ``--solver dls --rhythm 0.2
    --frames 80:1200``; flags are True/False (``clean=False`` is ``--no-clean``), lists are joined
    with commas (``exclude_markers=["TS", "AI"]``). Unset options keep the command line's defaults
    (the recommended protocol; ``protocol="thesis"`` for the thesis's). Options objects pickle, so
    they can be sent to other processes (docs/PYTHON.md, "A cluster").
    """

    _command = "solve"

    @staticmethod
    def _check(args):
        _rameno._check_solve(["<trial>"] + args + ["-o", ""])


class CalibrateOptions(_Options):
    """Options of ``rameno calibrate`` (``frames="1:100"``, ``functional=["hip.tsv:r_hip"]``, ...)."""

    _command = "calibrate"

    @staticmethod
    def _check(args):
        _rameno._check_calibrate(["<static>"] + args + ["-o", "subject.x3d"])


# --- trials -------------------------------------------------------------------------------------

class Trial:
    """Marker trajectories: ``markers`` (frames x markers x 3, metres, NaN for a gap) and their names.

    Positions are in the lab's axes, as the file has them (the reader only converts to metres);
    ``axes`` says how the lab's axes map to the model's (+Y up, facing +Z): ``"x,z,-y"`` for a +Z-up
    lab (Qualisys, Vicon; the default), ``"x,y,z"`` for a +Y-up one (OpenSim TRC).

    ``Trial(markers, names, rate_hz, frames=None, times=None, axes="x,z,-y")`` makes one from
    arrays: ``frames`` are the frame numbers (default 1, 2, ...), ``times`` the seconds (default
    from the rate, first frame at 0).
    """

    def __init__(self, markers, names, rate_hz, frames=None, times=None, axes="x,z,-y"):
        markers = _np.array(markers, dtype=float)
        if markers.ndim == 2 and markers.shape[1] % 3 == 0 and markers.shape[1] // 3 == len(names):
            markers = markers.reshape(markers.shape[0], -1, 3)  # frames x (markers * 3), as a TRC's columns
        if markers.ndim != 3 or markers.shape[2] != 3:
            raise UsageError(f"Trial: markers must be an array of frames x markers x 3 (metres), not of shape "
                             f"{markers.shape}", message="markers has the wrong shape")
        names = [str(n) for n in names]
        if markers.shape[1] != len(names):
            raise UsageError(f"Trial: markers has {markers.shape[1]} markers (its second axis) but names has "
                             f"{len(names)}", message="markers and names disagree")
        if len(set(names)) != len(names):
            raise UsageError("Trial: marker names must be distinct", message="duplicate marker names")
        rate_hz = float(rate_hz)
        if not rate_hz > 0 or not _np.isfinite(rate_hz):
            raise UsageError(f"Trial: rate_hz must be a positive frequency in Hz, not {rate_hz}")
        n = markers.shape[0]
        frames = _np.arange(1, n + 1, dtype=_np.int64) if frames is None else _np.asarray(frames, dtype=_np.int64)
        if frames.shape != (n,):
            raise UsageError(f"Trial: frames must hold one frame number a frame ({n}), not of shape {frames.shape}")
        times = (_np.arange(n) / rate_hz) if times is None else _np.asarray(times, dtype=float)
        if times.shape != (n,):
            raise UsageError(f"Trial: times must hold one time a frame ({n}), not of shape {times.shape}")
        self.markers = markers
        self.names = names
        self.rate_hz = rate_hz
        self.frames = frames
        self.times = times
        self.axes = str(axes)
        self.path = ""
        self.format = "array"
        self.units = "m"
        self.metadata = {}
        self.warnings = []

    @classmethod
    def _from_dict(cls, d):
        t = cls(d["markers"], d["names"], d["rate_hz"], d["frames"], d["times"], d["axes"])
        t.path, t.format, t.units = d["path"], d["format"], d["units"]
        t.metadata = dict(d["metadata"])
        t.warnings = list(d.get("warnings", []))
        return t

    def _to_dict(self):
        return {"markers": self.markers, "names": self.names, "rate_hz": self.rate_hz, "frames": self.frames,
                "times": self.times, "axes": self.axes, "format": self.format, "path": self.path,
                "units": self.units, "metadata": {str(k): str(v) for k, v in self.metadata.items()}}

    @property
    def frame_count(self):
        return self.markers.shape[0]

    def marker(self, name):
        """One marker's trajectory, frames x 3 (metres, NaN for a gap)."""
        return self.markers[:, self.names.index(name), :]

    def __repr__(self):
        src = f" from {self.path}" if self.path else ""
        return (f"<rameno.Trial {self.frame_count} frames x {len(self.names)} markers at {self.rate_hz:g} Hz"
                f"{src}>")


def read_trial(path, strip_prefix=False, keep_zero=False, axes=None):
    """Reads a marker trial: Qualisys .tsv, OpenSim .trc or .c3d (by content, then extension).

    ``strip_prefix`` drops C3D "Subject:" prefixes of the labels; ``keep_zero`` keeps markers at
    exactly 0 0 0 (otherwise a gap, as most systems write them); ``axes`` overrides the format's lab
    axes ("x,z,-y"). Raises rameno.Error with the file and line for a file that cannot be read.
    """
    d = _rameno._read_trial(_os.fspath(path), bool(strip_prefix), bool(keep_zero), axes or "")
    return Trial._from_dict(d)


# --- models and marker sets --------------------------------------------------------------------

class Model:
    """An H-Anim humanoid as rameno reads it: ``joints`` (dicts: name, parent, center) and ``sites``
    (dicts: name, joint, segment, position), positions in model space at rest (metres, +Y up, facing
    +Z); ``path``, ``name``, ``warnings``. ``site(name)`` and ``joint(name)`` find one by name."""

    def __init__(self, d):
        self.path = d["path"]
        self.name = d["name"]
        self.joints = [dict(j, center=_np.array(j["center"])) for j in d["joints"]]
        self.sites = [dict(s, position=_np.array(s["position"])) for s in d["sites"]]
        self.warnings = list(d["warnings"])

    def joint(self, name):
        return next(j for j in self.joints if j["name"] == name)

    def site(self, name):
        return next(s for s in self.sites if s["name"] == name)

    def __repr__(self):
        return f"<rameno.Model {self.name or self.path}: {len(self.joints)} joints, {len(self.sites)} sites>"


def read_model(model="default"):
    """Reads an H-Anim model (X3D, VRML97, ClassicVRML), or "default", the bundled humanoid."""
    return Model(_rameno._read_model(_os.fspath(model)))


class MarkerSet:
    """A marker set (docs/MARKERSETS.md): ``markers`` (dicts: name, site, weight, role, short_name,
    aliases, segment), ``name``, ``description``, ``path``, ``warnings``."""

    def __init__(self, d):
        self.path = d["path"]
        self.name = d["name"]
        self.description = d["description"]
        self.markers = [dict(m) for m in d["markers"]]
        self.warnings = list(d["warnings"])

    def __repr__(self):
        return f"<rameno.MarkerSet {self.name}: {len(self.markers)} markers>"


def read_marker_set(markers="thesis"):
    """Reads a marker set: a JSON file or a bundled name (thesis, isb, thesis-scapula, ktk-wheelchair)."""
    return MarkerSet(_rameno._read_marker_set(_os.fspath(markers)))


# --- solving ------------------------------------------------------------------------------------

class Solution:
    """What a solve gives, as ``rameno solve`` writes it (angles.csv, residuals.csv, sites.csv, summary.json).

    - ``angles``: frames x solved DOFs, degrees; ``columns`` their names (angles.csv's columns);
    - ``frames``, ``times``: the solved frames' numbers and seconds;
    - ``residuals``: frames x markers, each marker's distance from its model Site, millimetres, NaN
      where the marker was not measured; ``residual_names`` the markers (held-out ones included);
    - ``converged``: per frame, whether the solver converged; ``quality``: per frame, angles.csv's
      quality flag ("ok", or not_converged, filled, jump, wrapped joined by "+");
    - ``isb_angles``: frames x 15, the ISB shoulder angles of angles-isb.csv (degrees: humerothoracic
      and glenohumeral Y-X-Y, scapulothoracic, SC and AC Y-X-Z), ``isb_columns`` their names; None
      for a model without the ISB landmarks;
    - ``sites``: frames x Sites x 3, every model Site (landmarks, joint centres), metres, in the
      trial's lab axes; ``site_names``;
    - ``summary``: the dict summary.json holds (statistics, settings, convergence, truth, realism);
    - ``warnings``: what the command line would print as warnings; ``report``: its console text;
    - ``written``: the files written (when ``output`` was given).
    """

    def __init__(self, d):
        self.angles = d["angles"]
        self.columns = list(d["columns"])
        self.frames = d["frames"]
        self.times = d["times"]
        self.residuals = d["residuals"]
        self.residual_names = list(d["residual_names"])
        self.converged = d["converged"]
        self.quality = list(d["quality"])
        self.isb_angles = d["isb_angles"]
        self.isb_columns = list(d["isb_columns"])
        self.sites = d["sites"]
        self.site_names = list(d["site_names"])
        self.summary = _json.loads(d["summary_json"])
        self.warnings = list(d["warnings"])
        self.report = d["report"]
        self.written = list(d["written"])

    def angle(self, column):
        """One DOF's angle per frame, degrees, by its angles.csv name (e.g. "r_shoulder.y")."""
        return self.angles[:, self.columns.index(column)]

    def site(self, name):
        """One Site's position per frame, frames x 3, metres, lab axes."""
        return self.sites[:, self.site_names.index(name), :]

    def marker_rms_mm(self):
        """Per frame, the RMS of the tracked markers' errors, millimetres (residuals.csv's rms_mm)."""
        tracked = [i for i, n in enumerate(self.residual_names)
                   if n not in set(self.summary.get("settings", {}).get("exclude_markers", []))]
        r = self.residuals[:, tracked]
        with _np.errstate(invalid="ignore"):
            return _np.sqrt(_np.nanmean(r * r, axis=1))

    def __repr__(self):
        c = self.summary.get("convergence", {})
        return (f"<rameno.Solution {self.angles.shape[0]} frames x {self.angles.shape[1]} DOFs, "
                f"{c.get('converged', '?')} converged>")


def _options_of(options, kind, more, model=None, markers=None):
    """The keyword options of a call: an options object's, then the keywords, then model and markers."""
    opts = dict(options.options) if isinstance(options, kind) else dict(options or {})
    opts.update(more)
    if model is not None:
        opts["model"] = _os.fspath(model)
    if markers is not None:
        opts["markers"] = _os.fspath(markers)
    return opts


def _trial_argument(trial):
    if isinstance(trial, Trial):
        return trial, (trial.path or "trial")
    if isinstance(trial, (str, bytes, _os.PathLike)):
        return None, _os.fspath(trial)
    raise UsageError(f"solve: the trial is a rameno.Trial or a path, not {type(trial).__name__}")


def solve(trial, model=None, markers=None, output=None, options=None, **more):
    """Solves joint angles from a trial (a rameno.Trial or a path), as ``rameno solve`` does.

    ``model`` (an H-Anim file or "default") and ``markers`` (a marker set file or a bundled name:
    thesis, isb, thesis-scapula, ktk-wheelchair) default as on the command line. ``options`` (a
    SolveOptions) and keyword options take the command line's names: ``solve(trial, solver="dls",
    rhythm=0.2)``. With ``output`` (a folder) the files are written too, exactly as the command
    line writes them; without it nothing is written. The GIL is released while solving, so threads
    can solve trials in parallel. Raises rameno.Error (a file or the data) or rameno.UsageError (an
    option), with the file and line where there is one.
    """
    opts = _options_of(options, SolveOptions, more, model, markers)
    in_memory, name = _trial_argument(trial)
    args = [name] + _arguments(opts) + ["-o", _os.fspath(output) if output is not None else ""]
    d = _rameno._solve(in_memory._to_dict() if in_memory is not None else None, args)
    return Solution(d)


class Calibration:
    """What a calibration gives: the subject model written (``subject_path``), its report (``summary``,
    the dict SUBJECT.calibration.json holds, and ``report``, the text), and the warnings."""

    def __init__(self, d):
        self.subject_path = d["subject_path"]
        self.report_json_path = d["report_json_path"]
        self.report_text_path = d["report_text_path"]
        with open(self.report_json_path, encoding="utf-8") as f:
            self.summary = _json.load(f)
        self.report = d["report"]
        self.warnings = list(d["warnings"]) + list(d["calibration_warnings"])

    def __repr__(self):
        return f"<rameno.Calibration {self.subject_path}>"


def calibrate(static_trial, output, model=None, markers=None, options=None, **more):
    """Scales the model to a subject from a static trial, as ``rameno calibrate`` does.

    ``output`` is the subject model to write, SUBJECT.x3d (its report goes next to it); pass it to
    solve() as ``model=``. Options by the command line's names: ``frames="1:100"``, ``no_scale=True``,
    ``functional=["shoulder.tsv:r_shoulder"]``, ``clean=True``.
    """
    opts = _options_of(options, CalibrateOptions, more, model, markers)
    args = [_os.fspath(static_trial)] + _arguments(opts) + ["-o", _os.fspath(output)]
    return Calibration(_rameno._calibrate(args))


# --- simulating ---------------------------------------------------------------------------------

class Simulation:
    """A simulated trial with its truth, as ``rameno simulate`` makes it (docs/SIMULATOR.md).

    - ``trial``: the markers (a rameno.Trial, lab axes "x,z,-y", metres);
    - ``truth``: the truth file's columns by name (TRIAL.truth.csv: ``frame``, ``time_s``, the ISB
      humerothoracic and scapular angles ``ht_elevation_deg``, ``scapula_upward_rotation_deg``, ...,
      true landmark positions ``TS_x_mm``, ..., and every moving DOF by its angles.csv name, degrees),
      each a numpy array over the frames;
    - ``truth_csv``: that file's text; ``written``: the files written when ``output`` was given.
    """

    def __init__(self, d):
        self.trial = Trial._from_dict(d["trial"])
        self.truth_csv = d["truth_csv"]
        lines = [ln for ln in self.truth_csv.splitlines() if ln and not ln.startswith("#")]
        header = lines[0].split(",")
        values = _np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]]).reshape(-1, len(header))
        self.truth = {name: values[:, i] for i, name in enumerate(header)}
        self.truth["frame"] = self.truth["frame"].astype(_np.int64)
        self.report = d["report"]
        self.written = list(d["written"])
        self.warnings = list(d["warnings"])

    def __repr__(self):
        return f"<rameno.Simulation {self.trial.frame_count} frames, {len(self.truth)} truth columns>"


def simulate(motion, output=None, options=None, **more):
    """Simulates a trial with known truth, as ``rameno simulate MOTION`` does.

    ``motion``: ABD, FLX, EX, IN, SCAPTION, STATIC, CIRCUMDUCTION, ELBOWFLEX or "curves:FILE".
    Options by the command line's names: ``frames=1400``, ``seed=7``, ``noise_mm=1.0``, ``sta=0``,
    ``gaps=10``, ``height=1.8``, ``scapula_markers=True``. With ``output`` (TRIAL.tsv) the trial,
    TRIAL.truth.csv and TRIAL.subject.x3d are written, exactly as the command line writes them.
    """
    opts = _options_of(options, _Options, more)
    args = [str(motion)] + _arguments(opts)
    if output is not None:
        args += ["-o", _os.fspath(output)]
    return Simulation(_rameno._simulate(args))


# --- validating ---------------------------------------------------------------------------------

class Validation:
    """What ``rameno validate`` finds (docs/VALIDATION.md).

    - ``summary``: the dict validation.json holds: ``held_out[NAME]`` with ``rms_mm``, ``median_mm``,
      ``max_mm``, ``frames`` and the ``site``; with the scapula's AA, TS, AI held out,
      ``scapula_deg[internal_rotation|upward_rotation|posterior_tilt]`` (``rms``, ``mean``, ``max``:
      solved minus measured, ISB); ``elevation_bins``, the same per 30 deg of humerothoracic elevation;
    - ``solve``: the solve's summary.json dict; ``subject_path``: the calibrated model;
    - ``report``: the text of validation.txt; ``written``: every file written; ``warnings``.
    """

    def __init__(self, d):
        self.summary = _json.loads(d["validation_json"])
        self.solve = _json.loads(d["summary_json"])
        self.subject_path = d["subject_path"]
        self.report = d["report"]
        self.written = list(d["written"])
        self.warnings = list(d["warnings"])

    def held_out_rms_mm(self):
        """Held-out marker name -> its RMS distance from its Site, millimetres."""
        return {name: v["rms_mm"] for name, v in self.summary["held_out"].items()}

    def __repr__(self):
        return f"<rameno.Validation {', '.join(f'{k} {v:.1f} mm' for k, v in self.held_out_rms_mm().items())}>"


def validate(motion, static, hold_out, output, model=None, markers=None, static_frames=None, options=None, **more):
    """Validates a solve on a real subject by held-out markers, as ``rameno validate`` does.

    Calibrates ``model`` on the ``static`` trial with every marker (``static_frames``, e.g.
    "1:100"), solves ``motion`` without the ``hold_out`` markers (a list of names) and reports each
    held-out marker's distance from its Site and, with the scapula's AA, TS and AI held out, the
    scapular ISB angles measured and solved. Writes into the folder ``output`` (the subject model,
    the solve's files, validation.json/.txt/.svg). Solve options by the command line's names.
    """
    opts = _options_of(options, SolveOptions, more, model, markers)
    opts["static"] = _os.fspath(static)
    opts["hold_out"] = list(hold_out) if not isinstance(hold_out, str) else hold_out
    if static_frames is not None:
        opts["static_frames"] = static_frames
    args = [_os.fspath(motion)] + _arguments(opts) + ["-o", _os.fspath(output)]
    return Validation(_rameno._validate(args))
