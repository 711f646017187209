// rameno info FILE [--json] [--tree] [--sites]: what a model or a trial file holds (report/info.hpp).
#include <iostream>
#include <memory>

#include "command.hpp"
#include "common.hpp"
#include "rameno/mocap/outliers.hpp"
#include "rameno/report/info.hpp"

namespace rameno::cli {
namespace {

const bool info_registered = register_command(Command{
    "info", "Describe a model (H-Anim X3D/VRML) or a marker trial (Qualisys TSV, TRC, C3D)",
    [](CLI::App& sub) -> std::function<void()> {
      auto file = std::make_shared<std::string>();
      auto json = std::make_shared<bool>(false);
      auto show_tree = std::make_shared<bool>(false);
      auto axes = std::make_shared<std::string>();
      auto keep_zero = std::make_shared<bool>(false);
      sub.add_option("FILE", *file, "Model (.x3d, .wrl, .x3dv, or \"default\": the bundled humanoid) or trial (.tsv, .trc, .c3d)")->required();
      sub.add_flag("--json", *json, "Print one JSON object (kind, joints and sites, or frames, markers, rate_hz)");
      sub.add_flag("--tree", *show_tree, "Models: print the joint tree with centres and sites");
      auto show_sites = std::make_shared<bool>(false);
      sub.add_flag("--sites", *show_sites,
                   "Models: list the Sites (what a marker set's \"site\" names) with their segment, joint and position "
                   "in the segment's frame, metres");
      sub.add_option("--axes", *axes, "Trials: lab axes as model x,y,z, e.g. x,z,-y (default: the format's)");
      sub.add_flag("--keep-zero", *keep_zero, "Trials: a marker at exactly 0 0 0 is a real point, not a gap");
      return [=] {
        if (*file == "default") *file = resolve_model_path(*file);  // the bundled humanoid
        if (*show_sites && !is_model_file(*file))
          throw UsageError("--sites lists a model's Sites; " + *file + " is a trial (its markers are listed without it)");
        if (is_model_file(*file)) {
          const model::Skeleton s = load_model(*file);
          std::cout << (*json ? report::format_model_info_json(s, *file, *show_tree, *show_sites)
                              : report::format_model_info(s, *file, *show_tree, *show_sites));
          return;
        }
        const mocap::MarkerTrial t = load_trial(*file, marker_file_options(false, *keep_zero, *axes));
        // The suspects: rameno clean's checks without a marker set (coordinates and motion), on a copy.
        mocap::MarkerTrial checked = t;
        const auto suspects = mocap::detect_outliers(checked, mocap::OutlierOptions{});
        const mocap::OutlierReport* s = suspects.ok() ? &*suspects : nullptr;
        std::cout << (*json ? report::format_trial_info_json(t, *file, s) : report::format_trial_info(t, *file, s));
      };
    }});

}  // namespace
}  // namespace rameno::cli
