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
#include "marker_output.hpp"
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
  std::string axes;
  MarkerWriteArgs write;
  bool strip_prefix = false, keep_zero = false;
  CleaningArgs clean;
  bool quiet = false;
  CLI::App* sub = nullptr;
};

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

void convert_markers(const ConvertArgs& a) {
  refuse_options(a, {"--to", "--model"}, "marker files");
  const io::MarkerFileOptions fopt = marker_file_options(a.strip_prefix, a.keep_zero, a.axes);
  const MarkerWritePlan plan = plan_marker_write(a.out, a.write);
  mocap::MarkerTrial trial = load_trial(a.in, fopt, a.quiet);
  const mocap::CleaningReport clean = clean_with_rigid_groups(trial, a.clean, a.quiet);
  const std::string detail = write_marker_file(a.in, a.out, trial, a.write, plan);
  std::size_t gap_samples = 0;
  for (std::size_t m = 0; m < trial.marker_count(); ++m) gap_samples += mocap::gap_stats(trial, m).gap_frames;
  if (!a.quiet) std::cout << mocap::format_cleaning_summary(clean);
  std::cout << fmt::format("wrote {} ({}, {}; {} markers, {} frames from {} at {} Hz, {} gap samples; lab axes {})\n", a.out,
                           marker_format_name(plan.to), detail, trial.marker_count(), trial.frame_count(),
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
      add_marker_write_options(sub, a->write, markers);
      sub.add_option("--axes", a->axes,
                     "Lab axes of IN as model x,y,z, e.g. x,z,-y (default: the format's: TSV and C3D +Z up, TRC +Y up); "
                     "matters only with --out-axes")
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
