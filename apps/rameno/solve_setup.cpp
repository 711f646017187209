#include "solve_setup.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "common.hpp"
#include "rameno/anatomy/shoulder.hpp"
#include "rameno/io/joint_description.hpp"

namespace rameno::cli {

ik::MultiEffector parse_mode(const std::string& s) {
  if (s == "averaging") return ik::MultiEffector::averaging;
  if (s == "sequential") return ik::MultiEffector::sequential;
  if (s == "state") return ik::MultiEffector::state_averaging;
  if (s == "least-squares") return ik::MultiEffector::least_squares;
  throw UsageError("--effectors must be averaging, sequential, state or least-squares, not \"" + s + "\"");
}

JointModelChoice build_joints(const model::Skeleton& skel, const std::string& stiffness, const std::string& limits, bool quiet) {
  anatomy::JointModelOptions jopt;
  if (limits == "on") jopt.limits = true;
  else if (limits == "off") jopt.limits = false;
  else if (limits != "auto") throw UsageError("--limits must be auto, on or off, not \"" + limits + "\"");
  JointModelChoice c;
  anatomy::JointModelSet set;
  if (stiffness == "none") {
    // The default: the anatomical shoulder frames where the model has the points they need (a
    // model without a shoulder complex or without the scapular Sites keeps the default frames).
    const anatomy::JointModelSet all = anatomy::thesis_shoulder(anatomy::ShoulderModel::none);
    set = all;
    set.mirror = false;
    set.joints.clear();
    for (const auto& j : all.expanded()) {
      try {
        if (!skel.find_joint(j.joint)) continue;
        (void)anatomy::evaluate_frame(j.frame, skel, j.joint);
        set.joints.push_back(j);
      } catch (const std::invalid_argument& e) {
        if (!quiet) std::cerr << "warning: " << e.what() << "; " << j.joint << " keeps its default frame\n";
      }
    }
    c.source = "builtin:none";
  } else {
    std::string path = stiffness;
    if (stiffness == "model1" || stiffness == "model2")
      path = (std::filesystem::path(data_dir()) / "joints" / ("shoulder-" + stiffness + ".xml")).string();
    else if (std::error_code ec; !std::filesystem::exists(path, ec) && stiffness.find('/') == std::string::npos &&
                                  stiffness.find('.') == std::string::npos)
      throw UsageError("--stiffness: \"" + stiffness + "\" is none, model1, model2 or a joint description file "
                       "(docs/SHOULDER.md); no such file");
    std::vector<io::Warning> w;
    auto res = io::read_joint_description(path, &w);
    if (!res.ok()) throw Failure(res.error().to_string());
    if (!quiet) print_warnings(w);
    set = std::move(res).value();
    c.source = path;
  }
  try {
    c.built = anatomy::build_joint_model(skel, set, jopt);
  } catch (const std::invalid_argument& e) {
    throw Failure(e.what());
  }
  if (!quiet)
    for (const auto& w : c.built.warnings) std::cerr << "warning: " << w << "\n";
  return c;
}

BoundMarkers bind_markers(const io::MarkerBinding& bound, const std::vector<std::string>& excluded_names) {
  for (const auto& name : excluded_names)
    if (!bound.find(name)) throw UsageError("--exclude-markers: \"" + name + "\" is not a marker of this trial and set");
  BoundMarkers out;
  // Tracked markers first, then the excluded ones (reported, never used by the solver).
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& bm : bound.markers) {
      const bool ex = std::any_of(excluded_names.begin(), excluded_names.end(), [&](const std::string& n) {
        const auto i = bound.find(n);
        return i && &bound.markers[*i] == &bm;
      });
      if (ex != (pass == 1) || bm.weight <= 0.0) continue;
      ik::MarkerBinding b;
      b.marker = bm.trial_index;
      b.site = bm.site;
      b.weight = bm.weight;
      b.label = bm.short_name.value_or(bm.name);
      b.root = !ex && bm.role == mocap::MarkerRole::root;
      if (ex) out.excluded_idx.push_back(out.bindings.size());
      out.bindings.push_back(b);
    }
  }
  out.tracked = out.bindings.size() - out.excluded_idx.size();
  return out;
}

void order_effectors(std::vector<ik::ChainSpec>& specs, const std::vector<std::string>& keys) {
  for (const auto& k : keys) {
    const bool known = std::any_of(specs.begin(), specs.end(), [&](const ik::ChainSpec& c) {
      return std::find(c.effectors.begin(), c.effectors.end(), k) != c.effectors.end();
    });
    if (!known) throw UsageError("--order: \"" + k + "\" is not an end effector of any chain");
  }
  for (auto& c : specs) {
    std::stable_sort(c.effectors.begin(), c.effectors.end(), [&](const std::string& x, const std::string& y) {
      return std::find(keys.begin(), keys.end(), x) < std::find(keys.begin(), keys.end(), y);
    });
  }
}

}  // namespace rameno::cli
