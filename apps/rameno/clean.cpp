// rameno clean IN OUT [--model M --markers SET]: the trial without its suspect samples
// (docs/CLEANING.md). Absurd coordinates, ghost jumps, markers breaking their segment's rigidity
// become gaps, swapped labels are swapped back (mocap/outliers.hpp); --fill and --lowpass then
// clean as rameno convert does. Writes OUT (its extension chooses the format, as for convert) and
// OUT's stem + ".outliers.csv" (report/outliers.hpp), each atomically and never over IN, and
// prints every run of suspect frames with its reason.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include "command.hpp"
#include "common.hpp"
#include "marker_cleaning.hpp"
#include "marker_output.hpp"
#include "rameno/io/marker_set.hpp"
#include "rameno/io/result.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/mocap/binding.hpp"
#include "rameno/report/outliers.hpp"

namespace rameno::cli {
namespace {

struct CleanArgs {
  std::string in, out, report, model, markers, axes;
  std::vector<std::string> groups;  // --rigid-group
  MarkerWriteArgs write;
  CleaningArgs clean;
  mocap::OutlierOptions outliers;
  std::string swaps = "swap-back";
  bool no_motion = false, no_rigidity = false, strip_prefix = false, keep_zero = false, quiet = false;
};

mocap::SwapAction parse_swaps(const std::string& s) {
  if (s == "swap-back") return mocap::SwapAction::swap_back;
  if (s == "gap") return mocap::SwapAction::gap;
  if (s == "keep") return mocap::SwapAction::keep;
  throw UsageError("--swaps must be swap-back, gap or keep, not \"" + s + "\"");
}

// The segments to check: the marker set's (bound to the model, three or more markers on one
// joint) and the --rigid-group lists.
std::vector<mocap::RigidGroup> segment_groups(const CleanArgs& a, const mocap::MarkerTrial& trial) {
  std::vector<mocap::RigidGroup> groups;
  if (!a.markers.empty()) {
    std::vector<Warning> w;
    const model::Skeleton skel = load_model(resolve_model_path(a.model.empty() ? "default" : a.model), a.quiet);
    auto set = io::load_marker_set(resolve_markerset_path(a.markers), &w);
    if (!set.ok()) throw_error(set.error());
    const mocap::MarkerBinding binding = mocap::resolve_marker_set(*set, skel, trial, &w);
    if (!a.quiet) print_warnings(w);
    groups = mocap::rigid_groups_of(binding, skel, 3);
  } else if (!a.model.empty()) {
    throw UsageError("--model needs --markers: the marker set says which Site, so which segment, each marker is on");
  }
  for (const auto& text : a.groups) {
    mocap::RigidGroup g;
    g.markers = split_list(text);
    for (const auto& name : g.markers)
      if (!trial.find_marker(name)) throw UsageError("--rigid-group: \"" + name + "\" is not a marker of " + trial.source_path);
    if (g.markers.size() < 3)
      throw UsageError("--rigid-group " + text + ": a segment's rigidity is checked with three markers or more");
    groups.push_back(std::move(g));
  }
  return groups;
}

// OUT's folder, OUT's stem + ".outliers.csv", unless --report names it.
std::string report_path(const CleanArgs& a) {
  if (!a.report.empty()) return a.report;
  const std::filesystem::path out(a.out);
  return (out.parent_path() / (out.stem().string() + ".outliers.csv")).string();
}

void run(const CleanArgs& a) {
  if (same_file(a.in, a.out)) throw Failure(a.out + " is the input file " + a.in + ": rameno clean never writes over its input");
  const std::string report = report_path(a);
  if (same_file(a.in, report) || same_file(a.out, report))
    throw UsageError("--report " + report + " must be another file than IN and OUT");
  const MarkerWritePlan plan = plan_marker_write(a.out, a.write);
  mocap::CleaningOptions options = cleaning_options(a.clean);
  options.outliers = a.outliers;
  options.outliers->swaps = parse_swaps(a.swaps);
  options.outliers->check_motion = !a.no_motion;
  options.outliers->check_rigidity = !a.no_rigidity;

  mocap::MarkerTrial trial = load_trial(a.in, marker_file_options(a.strip_prefix, a.keep_zero, a.axes), a.quiet);
  std::vector<Warning> warnings;
  auto cleaned = mocap::clean_markers(trial, options, segment_groups(a, trial), &warnings);
  if (!a.quiet) print_warnings(warnings);
  if (!cleaned.ok()) throw_error(cleaned.error());
  const mocap::OutlierReport& found = *cleaned->outliers;

  const std::string detail = write_marker_file(a.in, a.out, trial, a.write, plan);
  if (auto e = io::write_file_atomic(report, report::outlier_csv(found, trial), {a.in, a.out}); !e) throw_error(e.error());
  if (!a.quiet) std::cout << mocap::format_outlier_runs(found, trial);
  std::cout << mocap::format_cleaning_summary(*cleaned);
  if (found.groups_checked == 0 && !a.no_rigidity)
    std::cout << "no segment with three or more markers: rigidity and swapped labels not checked (give --markers SET, "
                 "or --rigid-group A,B,C)\n";
  std::cout << fmt::format("wrote {} ({}, {}; {} markers, {} frames)\nwrote {} ({} runs of suspect frames)\n", a.out,
                           marker_format_name(plan.to), detail, trial.marker_count(), trial.frame_count(), report,
                           found.runs.size());
}

void add_check_options(CLI::App& sub, CleanArgs& a) {
  const char* g = "Checks (docs/CLEANING.md)";
  mocap::OutlierOptions& o = a.outliers;
  sub.add_option("--max-coordinate", o.max_abs_coordinate_m, "Largest |coordinate| believed, metres")
      ->capture_default_str()->group(g);
  sub.add_option("--max-speed", o.max_speed_m_s, "No marker on a human moves faster, m/s (a step faster is a jump)")
      ->capture_default_str()->group(g);
  sub.add_option("--max-acceleration", o.max_acceleration_m_s2,
                 "Floor of the jump threshold as an acceleration, m/s² (times dt²: 25 mm a frame at 100 Hz); the "
                 "threshold is this or the marker's own noise, whichever is larger")
      ->capture_default_str()->group(g);
  sub.add_option("--noise-factor", o.noise_factor,
                 "A step departing from the steps around it by more than median + this x 1.4826 MAD (over the "
                 "marker's trial) is a jump")
      ->capture_default_str()->group(g);
  sub.add_option("--max-ghost", o.max_ghost_s,
                 "Longest ghost removed, seconds (at least 5 frames): a stretch between jumps that lies off the "
                 "trajectory around it")
      ->capture_default_str()->group(g);
  sub.add_option("--rigidity-tolerance", o.rigidity_tolerance_m,
                 "Smallest change, metres, of a distance between two markers of one segment that breaks rigidity "
                 "(or 6 x the pair's 1.4826 MAD, if larger)")
      ->capture_default_str()->group(g);
  sub.add_option("--swaps", a.swaps, "Swapped labels: swap-back, gap (both made gaps) or keep (reported only)")
      ->capture_default_str()->group(g);
  sub.add_flag("--no-motion", a.no_motion, "Do not check speed and jumps")->group(g);
  sub.add_flag("--no-rigidity", a.no_rigidity, "Do not check segments' rigidity and swapped labels")->group(g);
}

const bool clean_registered = register_command(Command{
    "clean",
    "Find suspect marker samples (absurd coordinates, ghost jumps, markers breaking their segment's rigidity, "
    "swapped labels), write the trial without them and a report of each",
    [](CLI::App& sub) -> std::function<void()> {
      auto a = std::make_shared<CleanArgs>();
      sub.add_option("IN", a->in, "Marker trial: .tsv (Qualisys), .trc (OpenSim) or .c3d")->required();
      sub.add_option("OUT", a->out, "Cleaned trial; its extension chooses the format (.tsv, .trc, .c3d)")->required();
      sub.add_option("--markers", a->markers,
                     "Marker set (or a bundled one: thesis, isb, thesis-scapula, ktk-wheelchair): markers on one "
                     "segment of the model are checked for rigidity and swapped labels")
          ->group("Segments");
      sub.add_option("--model", a->model, "H-Anim model the set binds to (default: the bundled humanoid)")
          ->group("Segments");
      sub.add_option("--rigid-group", a->groups,
                     "Markers on one rigid segment, comma-separated (three or more); repeat for several segments")
          ->allow_extra_args(false)
          ->group("Segments");
      add_check_options(sub, *a);
      add_cleaning_options(sub, a->clean, false);
      add_marker_write_options(sub, a->write, "Output");
      sub.add_option("--report", a->report, "Report file (CSV; default: OUT's stem + .outliers.csv, next to OUT)")
          ->group("Output");
      sub.add_option("--axes", a->axes, "Lab axes of IN as model x,y,z (default: the format's)");
      sub.add_flag("--strip-prefix", a->strip_prefix, "C3D: drop \"Subject:\" prefixes of marker labels");
      sub.add_flag("--keep-zero", a->keep_zero, "A marker at exactly 0 0 0 is a real point, not a gap");
      sub.add_flag("--quiet", a->quiet, "Print the summary only, no warnings and no list of runs");
      return [a] { run(*a); };
    }});

}  // namespace
}  // namespace rameno::cli
