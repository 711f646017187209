// rameno convert IN OUT: one converter for the files a lab hands over (docs/LABFILES.md).
//  - Marker data between Qualisys .tsv, OpenSim .trc and .c3d: names, rate, frame numbers, gaps
//    and the coordinates in the lab's own axes are kept; units are those the target states.
//    Optionally cleaned on the way (--fill, --max-gap, --lowpass).
//  - Joint descriptions between the thesis's legacy <joint_coords> syntax (§8.4) and rameno's
//    XML (docs/SHOULDER.md).
// What IN is comes from its extension (.tsv/.trc/.c3d, .xml), else from its content.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "common.hpp"
#include "marker_cleaning.hpp"
#include "rameno/anatomy/joint_model.hpp"
#include "rameno/anatomy/shoulder.hpp"
#include "rameno/io/c3d.hpp"
#include "rameno/io/joint_description.hpp"
#include "rameno/io/qualisys_tsv.hpp"
#include "rameno/io/result.hpp"
#include "rameno/io/trc.hpp"

namespace rameno::cli {
namespace {

namespace fs = std::filesystem;

struct ConvertArgs {
  std::string in, out;
  // joint descriptions
  std::string to, model;
  // marker data
  std::string axes, out_axes, units, tsv_layout = "frame-time";
  int decimals = -1;
  bool strip_prefix = false, keep_zero = false;
  CleaningArgs clean;
  bool quiet = false;
  CLI::App* sub = nullptr;
};

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::optional<io::MarkerFileFormat> marker_format_of_extension(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".tsv") return io::MarkerFileFormat::qualisys_tsv;
  if (ext == ".trc") return io::MarkerFileFormat::opensim_trc;
  if (ext == ".c3d") return io::MarkerFileFormat::c3d;
  return std::nullopt;
}

const char* format_name(io::MarkerFileFormat f) {
  switch (f) {
    case io::MarkerFileFormat::qualisys_tsv: return "Qualisys TSV";
    case io::MarkerFileFormat::opensim_trc: return "OpenSim TRC";
    case io::MarkerFileFormat::c3d: return "C3D";
  }
  return "?";
}

enum class InputKind { markers, joints };

// Marker files by extension; joint descriptions by extension (.xml) or content; a C3D without its
// extension by its parameter-block signature.
InputKind input_kind(const std::string& in) {
  if (in.rfind("builtin:", 0) == 0) return InputKind::joints;
  if (marker_format_of_extension(in)) return InputKind::markers;
  if (lower_extension(in) == ".xml") return InputKind::joints;
  std::error_code ec;
  if (!fs::exists(in, ec)) throw Failure(in + ": cannot open: no such file");
  const auto bytes = io::read_file_bytes(in, std::uint64_t{64} << 20);
  if (!bytes.ok()) throw Failure(bytes.error().to_string());
  if (io::detect_joint_file_syntax(*bytes)) return InputKind::joints;
  if (bytes->size() >= 512 && static_cast<unsigned char>((*bytes)[1]) == 0x50) return InputKind::markers;
  throw UsageError(fmt::format("cannot tell what {} is (extension \"{}\"): rameno convert reads marker files "
                               "(.tsv Qualisys, .trc OpenSim, .c3d) and joint descriptions (.xml, or the thesis's "
                               "<joint_coords> syntax)",
                               in, lower_extension(in)));
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(b, ec) && fs::equivalent(a, b, ec)) return true;
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

// Options of one kind of conversion given to the other: bad usage.
void refuse_options(const ConvertArgs& a, const std::vector<const char*>& names, const char* kind) {
  for (const char* n : names)
    if (a.sub && a.sub->count(n) > 0) throw UsageError(std::string(n) + " does not apply to " + kind);
}

// ---- joint descriptions ---------------------------------------------------------------------

void convert_joints(const ConvertArgs& a) {
  refuse_options(a, {"--axes", "--out-axes", "--units", "--decimals", "--tsv-layout", "--strip-prefix", "--keep-zero",
                     "--fill", "--max-gap", "--lowpass", "--rigid-group"},
                 "joint descriptions");
  if (marker_format_of_extension(a.out))
    throw UsageError(a.in + " is a joint description; it cannot be written as the marker file " + a.out);
  anatomy::JointModelSet set;
  std::vector<std::string> inputs;
  if (a.in.rfind("builtin:", 0) == 0) {
    const auto m = anatomy::parse_shoulder_model(std::string_view(a.in).substr(8));
    if (!m) throw UsageError("unknown built-in model \"" + a.in + "\" (builtin:none, builtin:model1 or builtin:model2)");
    set = anatomy::thesis_shoulder(*m);
  } else {
    std::vector<Warning> w;
    auto res = io::read_joint_description(a.in, &w);
    if (!res.ok()) throw Failure(res.error().to_string());
    if (!a.quiet) print_warnings(w);
    set = std::move(res).value();
    inputs.push_back(a.in);
  }
  io::JointFileSyntax syntax = io::JointFileSyntax::legacy;
  if (a.to == "xml") syntax = io::JointFileSyntax::xml;
  else if (a.to.empty()) syntax = lower_extension(a.out) == ".xml" ? io::JointFileSyntax::xml : io::JointFileSyntax::legacy;
  else if (a.to != "legacy") throw UsageError("--to must be xml or legacy, not \"" + a.to + "\"");
  if (!a.model.empty()) {
    const std::string model_path = resolve_model_path(a.model);
    const model::Skeleton skel = load_model(model_path, a.quiet);
    try {
      const anatomy::BuiltJointModel built = anatomy::build_joint_model(skel, set);
      if (!a.quiet)
        for (const auto& w : built.warnings) std::cerr << "warning: " << w << "\n";
    } catch (const std::invalid_argument& e) {
      throw Failure(e.what());
    }
    inputs.push_back(model_path);
  }
  if (auto e = io::write_joint_description(a.out, set, syntax, inputs); !e) throw_error(e.error());
  std::cout << fmt::format("wrote {} ({}, {} joint{}{})\n", a.out, syntax == io::JointFileSyntax::xml ? "rameno XML" : "legacy syntax",
                           set.joints.size(), set.joints.size() == 1 ? "" : "s", set.mirror ? ", mirrored to the other side" : "");
}

// ---- marker data ----------------------------------------------------------------------------

// The unit written: --units, else the input's own when the target can state it, else mm.
std::string target_units(const ConvertArgs& a, const mocap::MarkerTrial& t, io::MarkerFileFormat to) {
  auto normal = [](std::string u) {
    std::transform(u.begin(), u.end(), u.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (u == "millimeters" || u == "millimetres") return std::string("mm");
    if (u == "centimeters" || u == "centimetres") return std::string("cm");
    if (u == "meters" || u == "metres") return std::string("m");
    return u;
  };
  auto allowed = [&](const std::string& u) {
    switch (to) {
      case io::MarkerFileFormat::qualisys_tsv: return u == "mm";
      case io::MarkerFileFormat::opensim_trc: return u == "mm" || u == "cm" || u == "m";
      case io::MarkerFileFormat::c3d: return u == "mm" || u == "m";
    }
    return false;
  };
  if (!a.units.empty()) {
    const std::string u = normal(a.units);
    if (!allowed(u))
      throw UsageError(fmt::format("--units {}: {} states {}", a.units, format_name(to),
                                   to == io::MarkerFileFormat::qualisys_tsv ? "millimetres only"
                                   : to == io::MarkerFileFormat::c3d       ? "mm or m"
                                                                           : "mm, cm or m"));
    return u;
  }
  const std::string own = normal(t.source_units);
  return allowed(own) ? own : std::string("mm");
}

void convert_markers(const ConvertArgs& a) {
  refuse_options(a, {"--to", "--model"}, "marker files");
  const auto to = marker_format_of_extension(a.out);
  if (!to)
    throw UsageError(fmt::format("{}: unknown extension \"{}\"; marker data converts to .tsv (Qualisys), .trc (OpenSim) "
                                 "or .c3d",
                                 a.out, lower_extension(a.out)));
  const io::MarkerFileOptions fopt = marker_file_options(a.strip_prefix, a.keep_zero, a.axes);
  std::optional<mocap::LabAxes> out_axes;
  if (!a.out_axes.empty()) out_axes = parse_axes_option("--out-axes", a.out_axes);
  if (a.decimals != -1 && (a.decimals < 0 || a.decimals > (*to == io::MarkerFileFormat::opensim_trc ? 12 : 9)))
    throw UsageError(*to == io::MarkerFileFormat::opensim_trc ? "--decimals must be 0 to 12 for TRC"
                                                              : "--decimals must be 0 to 9 for TSV");
  if (a.decimals != -1 && *to == io::MarkerFileFormat::c3d)
    throw UsageError("--decimals does not apply to C3D (coordinates are stored as 32-bit floats)");
  if (a.tsv_layout != "frame-time" && a.tsv_layout != "2005")
    throw UsageError("--tsv-layout must be frame-time or 2005, not \"" + a.tsv_layout + "\"");

  mocap::MarkerTrial trial = load_trial(a.in, fopt, a.quiet);
  const mocap::CleaningReport clean = clean_with_rigid_groups(trial, a.clean, a.quiet);
  if (out_axes) trial.lab_axes = *out_axes;  // the writers map model space back with trial.lab_axes
  const std::string units = target_units(a, trial, *to);
  const std::vector<std::string> inputs{a.in};

  Result<void> err;
  std::string detail;
  switch (*to) {
    case io::MarkerFileFormat::qualisys_tsv: {
      io::TsvWriteOptions o;
      o.layout = a.tsv_layout == "2005" ? io::TsvLayout::qtm_2005 : io::TsvLayout::qtm_frame_time;
      o.gaps = o.layout == io::TsvLayout::qtm_2005 ? io::TsvGapStyle::zeros : io::TsvGapStyle::empty;
      if (a.decimals != -1) o.decimals = a.decimals;
      if (o.layout == io::TsvLayout::qtm_2005) {
        for (std::size_t f = 0; f < trial.frame_count(); ++f)
          if (trial.frame_numbers[f] != static_cast<std::int64_t>(f) + 1)
            throw Failure(fmt::format("{}: frame {} of the trial is numbered {}; the 2005 TSV layout has no Frame column "
                                      "and would renumber the frames 1, 2, 3… (use --tsv-layout frame-time)",
                                      a.in, f + 1, trial.frame_numbers[f]));
      }
      if (auto why = io::tsv_unwritable_reason(trial, o)) throw Failure(a.in + ": cannot be written as TSV: " + *why);
      err = io::write_qualisys_tsv(a.out, trial, o, inputs);
      detail = fmt::format("mm, {} decimals, {} layout", o.decimals, a.tsv_layout);
      break;
    }
    case io::MarkerFileFormat::opensim_trc: {
      io::TrcWriteOptions o;
      o.units = units == "m" ? io::TrcUnits::m : units == "cm" ? io::TrcUnits::cm : io::TrcUnits::mm;
      if (a.decimals != -1) o.decimals = a.decimals;
      if (auto why = io::trc_unwritable_reason(trial, o)) throw Failure(a.in + ": cannot be written as TRC: " + *why);
      err = io::write_trc(a.out, trial, o, inputs);
      const int dec = o.decimals.value_or(units == "m" ? 7 : units == "cm" ? 5 : 4);
      detail = fmt::format("{}, {} decimals", units, dec);
      break;
    }
    case io::MarkerFileFormat::c3d: {
      io::C3dWriteOptions o;
      o.units = units;
      err = io::write_c3d(a.out, trial, o, inputs);
      detail = fmt::format("{}, 32-bit float", units);
      break;
    }
  }
  if (!err) {
    const std::string why = err.error().to_string();
    throw Failure(why.find(a.out) != std::string::npos
                      ? why
                      : fmt::format("{}: cannot write {} as {}: {}", a.out, a.in, format_name(*to), why));
  }
  std::size_t gap_samples = 0;
  for (std::size_t m = 0; m < trial.marker_count(); ++m) gap_samples += mocap::gap_stats(trial, m).gap_frames;
  if (!a.quiet) std::cout << mocap::format_cleaning_summary(clean);
  std::cout << fmt::format("wrote {} ({}, {}; {} markers, {} frames from {} at {} Hz, {} gap samples; lab axes {})\n", a.out,
                           format_name(*to), detail, trial.marker_count(), trial.frame_count(),
                           trial.frame_numbers.empty() ? 0 : trial.frame_numbers.front(), trial.rate_hz, gap_samples,
                           trial.lab_axes.to_string());
}

void run(const ConvertArgs& a) {
  if (a.in.rfind("builtin:", 0) != 0 && same_file(a.in, a.out))
    throw Failure(a.out + " is the input file " + a.in + ": rameno convert never writes over its input");
  if (input_kind(a.in) == InputKind::joints) convert_joints(a);
  else convert_markers(a);
}

const bool convert_registered = register_command(Command{
    "convert",
    "Convert marker data between Qualisys .tsv, OpenSim .trc and .c3d (optionally filled and filtered), or a joint "
    "description between the thesis's <joint_coords> syntax and rameno's XML (§8.4)",
    [](CLI::App& sub) -> std::function<void()> {
      auto a = std::make_shared<ConvertArgs>();
      a->sub = &sub;
      sub.add_option("IN", a->in,
                     "Marker file (.tsv, .trc, .c3d), joint description (either syntax), or builtin:none|model1|model2 "
                     "for the thesis's shoulder models")
          ->required();
      sub.add_option("OUT", a->out, "Output file; its extension chooses the format (.tsv, .trc, .c3d; .xml or other for joints)")
          ->required();
      auto* markers = "Marker files";
      sub.add_option("--units", a->units,
                     "Length unit written: TRC mm, cm or m; C3D mm or m; TSV is always mm (default: the input's own "
                     "unit when the target can state it, else mm)")
          ->group(markers);
      sub.add_option("--decimals", a->decimals, "TSV/TRC: digits after the decimal point (default TSV 3, TRC 0.1 µm)")
          ->group(markers);
      sub.add_option("--axes", a->axes,
                     "Lab axes of IN as model x,y,z, e.g. x,z,-y (default: the format's: TSV and C3D +Z up, TRC +Y up); "
                     "matters only with --out-axes")
          ->group(markers);
      sub.add_option("--out-axes", a->out_axes,
                     "Lab axes to write in, as model x,y,z (default: IN's own, the coordinates as measured; x,y,z writes "
                     "model space, +Y up, OpenSim's convention)")
          ->group(markers);
      sub.add_option("--tsv-layout", a->tsv_layout,
                     "TSV output: frame-time (Frame and Time columns, keeps frame numbers) or 2005 (the thesis's QTM layout)")
          ->capture_default_str()
          ->group(markers);
      sub.add_flag("--strip-prefix", a->strip_prefix, "C3D: drop \"Subject:\" prefixes of marker labels")->group(markers);
      sub.add_flag("--keep-zero", a->keep_zero, "A marker at exactly 0 0 0 is a real point, not a gap")->group(markers);
      add_cleaning_options(sub, a->clean, true);
      for (const char* n : {"--fill", "--max-gap", "--lowpass", "--rigid-group"}) sub.get_option(n)->group(markers);
      auto* joints = "Joint descriptions";
      sub.add_option("--to", a->to, "Output syntax: xml or legacy (default: xml for a .xml file name, else legacy)")
          ->group(joints);
      sub.add_option("--model", a->model,
                     "Check the description against this H-Anim model (or \"default\") before writing: every joint, "
                     "point and controlling DOF must exist and every frame must evaluate")
          ->group(joints);
      sub.add_flag("--quiet", a->quiet, "Do not print warnings");
      return [a] { run(*a); };
    }});

}  // namespace
}  // namespace rameno::cli
