// rameno's Python module, _rameno: the CLI's own option parsing (apps/rameno/*_options.cpp) and
// the library's pipelines (pipeline/solve.hpp, pipeline/calibrate.hpp) on numpy arrays. The
// package python/rameno/__init__.py wraps it in the documented API (docs/PYTHON.md); this file
// only converts: options as the CLI's arguments, trials and results as arrays and plain values.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "calibrate_options.hpp"
#include "simulate_options.hpp"
#include "validate_options.hpp"
#include "command.hpp"
#include "common.hpp"
#include "solve_options.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/marker_file.hpp"
#include "rameno/io/marker_set.hpp"
#include "rameno/model/pose.hpp"
#include "rameno/pipeline/calibrate.hpp"
#include "rameno/pipeline/simulate.hpp"
#include "rameno/pipeline/validate.hpp"
#include "rameno/pipeline/solve.hpp"
#include "rameno/io/truth.hpp"
#include "rameno/report/export.hpp"
#include "rameno/report/isb_angles.hpp"

namespace py = pybind11;

namespace rameno::python {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IntArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

// The Python exception types, set by the package (rameno.Error, rameno.UsageError).
py::object& error_type() {
  static py::object t;
  return t;
}
py::object& usage_error_type() {
  static py::object t;
  return t;
}

[[noreturn]] void raise_error(const ParseError& e) {
  py::object exc = (e.argument ? usage_error_type() : error_type())(e.to_string(), e.file, e.line, e.message);
  PyErr_SetObject(exc.get_type().ptr(), exc.ptr());
  throw py::error_already_set();
}
[[noreturn]] void raise_usage(const std::string& what) {
  py::object exc = usage_error_type()(what, std::string(), 0, what);
  PyErr_SetObject(exc.get_type().ptr(), exc.ptr());
  throw py::error_already_set();
}
[[noreturn]] void raise_failure(const std::string& what) {
  py::object exc = error_type()(what, std::string(), 0, what);
  PyErr_SetObject(exc.get_type().ptr(), exc.ptr());
  throw py::error_already_set();
}

// Parses `args` (the CLI's arguments after the subcommand) with the subcommand's own options.
template <class Args, class Add>
Args parse_args(const char* command, const std::vector<std::string>& args, Add add) {
  Args a;
  CLI::App app{command, command};
  add(app, a);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    raise_usage(std::string(command) + ": " + e.what());
  }
  return a;
}

// Runs `f`, turning the CLI layer's exceptions into the package's.
template <class F>
auto guarded(F&& f) {
  try {
    return f();
  } catch (const cli::UsageError& e) {
    raise_usage(e.what());
  } catch (const cli::Failure& e) {
    raise_failure(e.what());
  }
}

// Parses a command's arguments, makes its job, runs it with the GIL released; the job, its outcome
// and the warnings. Raises the package's exceptions for bad arguments and failed jobs.
template <class Args, class Add, class MakeJob, class Run>
auto run_command(const char* command, const std::vector<std::string>& args, Add add, MakeJob make_job, Run run);

py::list warning_list(const std::vector<Warning>& warnings) {
  py::list out;
  for (const auto& w : warnings) out.append(w.to_string());
  return out;
}

template <class Args, class Add, class MakeJob, class Run>
auto run_command(const char* command, const std::vector<std::string>& args, Add add, MakeJob make_job, Run run) {
  const Args a = parse_args<Args>(command, args, add);
  auto job = guarded([&] { return make_job(a); });
  std::vector<Warning> warnings;
  auto outcome = [&] {
    py::gil_scoped_release release;
    return run(job, warnings);
  }();
  if (!outcome.ok()) raise_error(outcome.error());
  return std::make_tuple(std::move(job), std::move(outcome).value(), std::move(warnings));
}

// A trial as the package's plain values: markers frames x markers x 3 in the lab's axes (metres).
py::dict trial_dict(const mocap::MarkerTrial& t) {
  const std::size_t nf = t.frame_count(), nm = t.marker_count();
  Array markers({nf, nm, std::size_t{3}});
  auto m = markers.mutable_unchecked<3>();
  for (std::size_t f = 0; f < nf; ++f)
    for (std::size_t k = 0; k < nm; ++k) {
      const Eigen::Vector3d lab = t.is_gap(f, k) ? mocap::MarkerTrial::gap() : t.lab_axes.to_lab(t.at(f, k));
      for (py::ssize_t c = 0; c < 3; ++c) m(f, k, c) = lab[c];
    }
  IntArray frames(static_cast<py::ssize_t>(nf));
  std::copy(t.frame_numbers.begin(), t.frame_numbers.end(), frames.mutable_data());
  Array times(static_cast<py::ssize_t>(nf));
  std::copy(t.times.begin(), t.times.end(), times.mutable_data());
  py::dict d;
  d["markers"] = markers;
  d["names"] = t.marker_names;
  d["frames"] = frames;
  d["times"] = times;
  d["rate_hz"] = t.rate_hz;
  d["axes"] = t.lab_axes.to_string();
  d["format"] = t.format;
  d["path"] = t.source_path;
  d["units"] = t.source_units;
  d["metadata"] = t.metadata;
  return d;
}

// The package's plain values back into a trial; every shape and value checked.
mocap::MarkerTrial trial_from(const py::dict& d) {
  mocap::MarkerTrial t;
  const auto axes_text = d["axes"].cast<std::string>();
  std::string why;
  const auto axes = mocap::LabAxes::parse(axes_text, &why);
  if (!axes) raise_usage("Trial: axes \"" + axes_text + "\": " + why);
  t.lab_axes = *axes;
  t.marker_names = d["names"].cast<std::vector<std::string>>();
  const Array markers = d["markers"].cast<Array>();
  if (markers.ndim() != 3 || markers.shape(2) != 3)
    raise_usage("Trial: markers must be an array of frames x markers x 3 (metres), not of shape " +
                py::str(py::tuple(py::cast(std::vector<py::ssize_t>(markers.shape(), markers.shape() + markers.ndim())))).cast<std::string>());
  const auto nf = static_cast<std::size_t>(markers.shape(0)), nm = static_cast<std::size_t>(markers.shape(1));
  if (nm != t.marker_names.size())
    raise_usage("Trial: markers has " + std::to_string(nm) + " markers (its second axis) but names has " +
                std::to_string(t.marker_names.size()));
  t.rate_hz = d["rate_hz"].cast<double>();
  if (!(t.rate_hz > 0.0) || !std::isfinite(t.rate_hz)) raise_usage("Trial: rate_hz must be a positive frequency in Hz");
  const IntArray frames = d["frames"].cast<IntArray>();
  const Array times = d["times"].cast<Array>();
  if (frames.ndim() != 1 || static_cast<std::size_t>(frames.shape(0)) != nf)
    raise_usage("Trial: frames must hold one frame number a frame (" + std::to_string(nf) + ")");
  if (times.ndim() != 1 || static_cast<std::size_t>(times.shape(0)) != nf)
    raise_usage("Trial: times must hold one time a frame (" + std::to_string(nf) + ")");
  t.frame_numbers.assign(frames.data(), frames.data() + nf);
  t.times.assign(times.data(), times.data() + nf);
  t.format = d["format"].cast<std::string>();
  t.source_path = d["path"].cast<std::string>();
  t.source_units = d["units"].cast<std::string>();
  t.metadata = d["metadata"].cast<std::map<std::string, std::string>>();
  t.positions.resize(nf * nm);
  auto m = markers.unchecked<3>();
  for (std::size_t f = 0; f < nf; ++f)
    for (std::size_t k = 0; k < nm; ++k) {
      const Eigen::Vector3d lab(m(f, k, 0), m(f, k, 1), m(f, k, 2));
      // A gap is NaN in all three coordinates; a sample with any non-finite coordinate is one.
      t.positions[f * nm + k] = lab.allFinite() ? t.lab_axes.to_model(lab) : mocap::MarkerTrial::gap();
    }
  return t;
}

py::dict read_trial(const std::string& path, bool strip_prefix, bool keep_zero, const std::string& axes) {
  const io::MarkerFileOptions options = guarded([&] { return cli::marker_file_options(strip_prefix, keep_zero, axes); });
  std::vector<Warning> warnings;
  Result<mocap::MarkerTrial> trial = [&] {
    py::gil_scoped_release release;
    return io::read_marker_file(path, options, &warnings);
  }();
  if (!trial.ok()) raise_error(trial.error());
  py::dict d = trial_dict(*trial);
  d["warnings"] = warning_list(warnings);
  return d;
}

// A model's joints and Sites as plain values (model space at rest, metres).
py::dict read_model(const std::string& name_or_path) {
  const std::string path = guarded([&] { return cli::resolve_model_path(name_or_path); });
  std::vector<Warning> warnings;
  Result<model::Skeleton> skel = [&] {
    py::gil_scoped_release release;
    return io::read_hanim(path, {}, &warnings);
  }();
  if (!skel.ok()) raise_error(skel.error());
  auto vec = [](const Eigen::Vector3d& v) { return std::vector<double>{v.x(), v.y(), v.z()}; };
  py::list joints, sites;
  for (const auto& j : skel->joints()) {
    py::dict d;
    d["name"] = j.name;
    d["parent"] = j.parent ? py::object(py::str(skel->joint(*j.parent).name)) : py::object(py::none());
    d["center"] = vec(j.center);
    joints.append(d);
  }
  for (const auto& s : skel->sites()) {
    py::dict d;
    d["name"] = s.name;
    d["joint"] = skel->joint(s.joint).name;
    d["segment"] = s.segment ? py::object(py::str(skel->segment(*s.segment).name)) : py::object(py::none());
    d["position"] = vec(s.position);
    sites.append(d);
  }
  py::dict d;
  d["path"] = path;
  d["name"] = skel->info().name;
  d["joints"] = joints;
  d["sites"] = sites;
  d["warnings"] = warning_list(warnings);
  return d;
}

// A marker set's entries as plain values.
py::dict read_marker_set(const std::string& name_or_path) {
  const std::string path = guarded([&] { return cli::resolve_markerset_path(name_or_path); });
  std::vector<Warning> warnings;
  auto set = io::load_marker_set(path, &warnings);
  if (!set.ok()) raise_error(set.error());
  py::list entries;
  for (const auto& m : set->markers) {
    py::dict d;
    d["name"] = m.name;
    d["site"] = m.site;
    d["weight"] = m.weight;
    d["role"] = std::string(mocap::to_string(m.role));
    d["short_name"] = m.short_name ? py::object(py::str(*m.short_name)) : py::object(py::none());
    d["aliases"] = m.aliases;
    d["segment"] = m.segment ? py::object(py::str(*m.segment)) : py::object(py::none());
    entries.append(d);
  }
  py::dict d;
  d["path"] = path;
  d["name"] = set->name;
  d["description"] = set->description;
  d["markers"] = entries;
  d["warnings"] = warning_list(warnings);
  return d;
}

py::dict solve(const py::object& trial, const std::vector<std::string>& args) {
  const cli::SolveArgs a = parse_args<cli::SolveArgs>("solve", args, cli::add_solve_options);
  pipeline::SolveJob job = guarded([&] { return cli::solve_job(a); });
  if (!trial.is_none()) job.trial = trial_from(trial.cast<py::dict>());
  std::vector<Warning> warnings;
  Result<pipeline::SolveOutcome> outcome = [&] {
    py::gil_scoped_release release;
    return pipeline::run_solve(job, warnings);
  }();
  if (!outcome.ok()) raise_error(outcome.error());
  const pipeline::SolveOutcome& o = *outcome;
  const report::SolveRecord rec = o.record();
  const auto& sol = o.solution;
  const std::size_t nf = sol.frames.size();

  const auto dofs = report::solved_dofs(rec);
  std::vector<std::string> columns;
  for (auto dof : dofs) columns.push_back(rec.dofs.label(rec.skeleton, dof));
  Array angles({nf, dofs.size()});
  auto ang = angles.mutable_unchecked<2>();
  IntArray frames(static_cast<py::ssize_t>(nf));
  Array times(static_cast<py::ssize_t>(nf));
  for (std::size_t f = 0; f < nf; ++f) {
    const auto q = sol.q_of(f);
    for (std::size_t j = 0; j < dofs.size(); ++j) ang(f, j) = q[static_cast<std::size_t>(dofs[j].value)] * kDegPerRad;
    frames.mutable_data()[f] = sol.frames[f].frame;
    times.mutable_data()[f] = sol.frames[f].time;
  }

  // residuals.csv's marker columns: millimetres, NaN where the marker was not measured.
  std::vector<std::string> marker_names;
  for (const auto& b : o.problem.plan.markers) marker_names.push_back(o.problem.trial.marker_names[b.marker]);
  Array residuals({nf, sol.marker_count});
  auto res = residuals.mutable_unchecked<2>();
  for (std::size_t f = 0; f < nf; ++f)
    for (std::size_t b = 0; b < sol.marker_count; ++b) {
      const double e = sol.marker_error_m[f * sol.marker_count + b];
      res(f, b) = std::isfinite(e) ? e * 1000.0 : std::numeric_limits<double>::quiet_NaN();
    }
  py::array_t<bool> converged(static_cast<py::ssize_t>(nf));
  for (std::size_t f = 0; f < nf; ++f) converged.mutable_data()[f] = sol.frames[f].converged;

  // sites.csv's values: every Site in every solved frame, metres, the trial's lab axes.
  const model::Skeleton& skel = o.problem.skeleton;
  std::vector<std::string> site_names;
  for (const auto& s : skel.sites()) site_names.push_back(s.name);
  Array sites({nf, site_names.size(), std::size_t{3}});
  {
    auto st = sites.mutable_unchecked<3>();
    const model::Motion motion = report::motion_from_solve(rec);
    model::Pose pose(skel);
    model::KinematicsWorkspace ws(skel);
    py::gil_scoped_release release;
    for (std::size_t f = 0; f < motion.frame_count(); ++f) {
      motion.pose(f, pose);
      model::forward_kinematics(skel, pose, ws);
      for (std::size_t s = 0; s < site_names.size(); ++s) {
        const Eigen::Vector3d lab = o.problem.trial.lab_axes.to_lab(ws.site_position[s]);
        for (py::ssize_t c = 0; c < 3; ++c) st(f, s, c) = lab[c];
      }
    }
  }

  py::dict d;
  d["angles"] = angles;
  d["columns"] = columns;
  d["frames"] = frames;
  d["times"] = times;
  d["residuals"] = residuals;
  d["residual_names"] = marker_names;
  d["converged"] = converged;
  d["quality"] = o.report.quality.flags;
  // angles-isb.csv's values, degrees; none for a model without the ISB shoulder landmarks.
  if (const auto isb = report::isb_angle_table(rec)) {
    Array table({nf, isb->columns.size()});
    auto tb = table.mutable_unchecked<2>();
    for (std::size_t f = 0; f < nf; ++f)
      for (std::size_t c = 0; c < isb->columns.size(); ++c) tb(f, c) = isb->values[f * isb->columns.size() + c] * kDegPerRad;
    d["isb_angles"] = table;
    d["isb_columns"] = isb->columns;
  } else {
    d["isb_angles"] = py::none();
    d["isb_columns"] = std::vector<std::string>{};
  }
  d["sites"] = sites;
  d["site_names"] = site_names;
  d["summary_json"] = pipeline::summary_json(o);
  d["report"] = pipeline::format_outcome(o, false);
  d["warnings"] = warning_list(warnings);
  std::vector<std::string> written = o.written;
  for (const auto& f : o.exports.files) written.push_back(f.path);
  d["written"] = written;
  return d;
}

py::dict calibrate(const std::vector<std::string>& args) {
  const auto [job, outcome, warnings] = run_command<cli::CalibrateArgs>(
      "calibrate", args, cli::add_calibrate_options, cli::calibration_job,
      [](const pipeline::CalibrationJob& j, std::vector<Warning>& w) { return pipeline::run_calibration(j, w); });
  py::dict d;
  d["subject_path"] = outcome.subject_path;
  d["report_json_path"] = outcome.reports.json;
  d["report_text_path"] = outcome.reports.text;
  d["report"] = pipeline::format_outcome(outcome);
  py::list calibration_warnings;
  for (const auto& w : outcome.calibration.warnings) calibration_warnings.append(w);
  d["calibration_warnings"] = calibration_warnings;
  d["warnings"] = warning_list(warnings);
  return d;
}

py::dict validate(const std::vector<std::string>& args) {
  const auto [job, outcome, warnings] = run_command<cli::ValidateArgs>(
      "validate", args, cli::add_validate_options, cli::validation_job,
      [](const pipeline::ValidationJob& j, std::vector<Warning>& w) { return pipeline::run_validation(j, w); });
  py::dict d;
  d["validation_json"] = report::format_validation_json(outcome.report, outcome.settings);
  d["summary_json"] = pipeline::summary_json(outcome.solve);
  d["subject_path"] = outcome.calibration.subject_path;
  d["report"] = pipeline::format_outcome(outcome);
  std::vector<std::string> written{outcome.calibration.subject_path};
  for (const auto& w : outcome.solve.written) written.push_back(w);
  for (const auto& f : outcome.solve.exports.files) written.push_back(f.path);
  for (const auto& w : outcome.written) written.push_back(w);
  d["written"] = written;
  d["warnings"] = warning_list(warnings);
  return d;
}

py::dict simulate(const std::vector<std::string>& args) {
  const auto [job, outcome, warnings] = run_command<cli::SimulateArgs>(
      "simulate", args, [](CLI::App& app, cli::SimulateArgs& x) { cli::add_simulate_options(app, x, false); },
      cli::simulation_job,
      [](const pipeline::SimulationJob& j, std::vector<Warning>& w) { return pipeline::run_simulation(j, w); });
  py::dict d;
  d["trial"] = trial_dict(outcome.simulated.markers);
  d["truth_csv"] = io::format_truth_csv(outcome.simulated.truth);
  d["report"] = pipeline::format_outcome(job, outcome);
  d["written"] = outcome.written;
  d["warnings"] = warning_list(warnings);
  return d;
}

}  // namespace
}  // namespace rameno::python

PYBIND11_MODULE(_rameno, m) {
  using namespace rameno::python;
  m.doc() = "rameno's compiled core; use the rameno package (docs/PYTHON.md).";
  m.attr("__version__") = RAMENO_VERSION;
  m.def("_set_exception_types", [](py::object error, py::object usage) {
    error_type() = std::move(error);
    usage_error_type() = std::move(usage);
  });
  m.def("_set_data_dir", [](std::string dir) { rameno::cli::set_data_dir(std::move(dir)); });
  m.def("_data_dir", [] { return rameno::cli::data_dir(); });
  m.def("_read_trial", &read_trial, py::arg("path"), py::arg("strip_prefix"), py::arg("keep_zero"), py::arg("axes"));
  m.def("_solve", &solve, py::arg("trial"), py::arg("args"));
  m.def("_read_model", &read_model, py::arg("name_or_path"));
  m.def("_read_marker_set", &read_marker_set, py::arg("name_or_path"));
  m.def("_calibrate", &calibrate, py::arg("args"));
  m.def("_simulate", &simulate, py::arg("args"));
  m.def("_validate", &validate, py::arg("args"));
  // Options checked as the command line checks them, without running anything.
  m.def("_check_solve", [](const std::vector<std::string>& args) {
    const auto a = parse_args<rameno::cli::SolveArgs>("solve", args, rameno::cli::add_solve_options);
    (void)guarded([&] { return rameno::cli::solve_job(a); });
  });
  m.def("_check_calibrate", [](const std::vector<std::string>& args) {
    const auto a = parse_args<rameno::cli::CalibrateArgs>("calibrate", args, rameno::cli::add_calibrate_options);
    (void)guarded([&] { return rameno::cli::calibration_job(a); });
  });
  // Interpreter exit: drop the exception types before Python tears down.
  m.add_object("_cleanup", py::capsule([] {
    error_type() = py::object();
    usage_error_type() = py::object();
  }));
}
