// rameno markerset init TRIAL [--like SET] [--model MODEL] -o SET.json: a marker set proposed for a
// lab's trial (mocap/set_proposal.hpp; docs/MARKERSETS.md, "Your lab's set in five minutes").
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

#include "command.hpp"
#include "common.hpp"
#include "rameno/io/marker_set.hpp"
#include "rameno/mocap/set_proposal.hpp"

namespace rameno::cli {
namespace {

struct InitArgs {
  std::string trial, model = "default", output, name;
  std::vector<std::string> like;
  bool no_near = false, quiet = false;
};

mocap::MarkerSet load_set(const std::string& path) {
  std::vector<Warning> w;
  auto set = io::load_marker_set(path, &w);
  if (!set.ok()) throw Failure(set.error().to_string());
  return std::move(set).value();
}

// The reference sets: those named by --like first, in their order, then every bundled set.
std::vector<mocap::MarkerSet> reference_sets(const std::vector<std::string>& like) {
  namespace fs = std::filesystem;
  std::vector<mocap::MarkerSet> refs;
  std::vector<std::string> paths;
  for (const auto& l : like) paths.push_back(resolve_markerset_path(l));
  std::vector<std::string> bundled;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(data_dir()) / "markersets", ec))
    if (e.path().extension() == ".json") bundled.push_back(e.path().string());
  // By name ("thesis" before "thesis-scapula"), so a set comes before its variants.
  std::sort(bundled.begin(), bundled.end(), [](const std::string& a, const std::string& b) {
    return fs::path(a).stem().string() < fs::path(b).stem().string();
  });
  for (const auto& b : bundled)
    if (std::find_if(paths.begin(), paths.end(), [&](const std::string& p) { return fs::equivalent(p, b, ec); }) == paths.end())
      paths.push_back(b);
  for (const auto& p : paths) refs.push_back(load_set(p));
  return refs;
}

void run_init(const InitArgs& a) {
  const model::Skeleton skel = load_model(resolve_model_path(a.model), a.quiet);
  const mocap::MarkerTrial trial = load_trial(a.trial, marker_file_options(false, false, ""), a.quiet);
  mocap::ProposalOptions o;
  o.near = !a.no_near;
  o.name = !a.name.empty() ? a.name : a.output == "-" ? std::string("proposed") : std::filesystem::path(a.output).stem().string();
  o.description = "Proposed by rameno markerset init from " + std::filesystem::path(a.trial).filename().string() +
                  "; check the matches, the root markers and the unmatched markers (docs/MARKERSETS.md).";
  const mocap::SetProposal p = mocap::propose_marker_set(trial.marker_names, skel, reference_sets(a.like), o);
  if (p.set.markers.empty())
    throw Failure(a.trial + ": no marker of the trial matches a Site of the model or a marker of a bundled set; write "
                            "the set by hand (docs/MARKERSETS.md; rameno info MODEL --sites lists the Sites)\n" +
                  mocap::format_proposal(p));
  mocap::MarkerSet set = p.set;
  set.unmatched = p.unmatched;
  const std::string text = io::format_marker_set(set);
  if (a.output == "-") {
    std::cout << text;
    if (!a.quiet) std::cerr << mocap::format_proposal(p);
    return;
  }
  if (auto w = io::write_file_atomic(a.output, text, {a.trial}); !w.ok()) throw Failure(w.error().to_string());
  if (a.quiet) return;
  std::cout << mocap::format_proposal(p) << "wrote " << a.output << " (" << set.markers.size() << " markers, "
            << set.unmatched.size() << " listed as \"unmatched\"); next: rameno solve " << a.trial << " --model " << a.model
            << " --markers " << a.output << " -o OUTDIR\n";
}

const bool markerset_registered = register_command(Command{
    "markerset", "Marker sets: propose one for a lab's trial (init)",
    [](CLI::App& sub) -> std::function<void()> {
      sub.require_subcommand(1);
      CLI::App* init = sub.add_subcommand(
          "init", "Propose a marker set for a trial: its markers matched to the model's Sites through the bundled sets' "
                  "names and aliases, case and separators folded, a subject prefix stripped, near names for typos; "
                  "root markers suggested; what could not be matched listed");
      auto a = std::make_shared<InitArgs>();
      init->add_option("TRIAL", a->trial, "Marker trial: .tsv, .trc or .c3d")->required();
      init->add_option("--like", a->like,
                       "Reference set consulted first: a bundled set (isb, thesis, plug-in-gait, irsst, …) or a file; "
                       "may be repeated. Every bundled set is consulted after it");
      init->add_option("--model", a->model, "H-Anim model whose Sites the markers drive, or \"default\"")->capture_default_str();
      init->add_option("--name", a->name, "The set's name (default: the output file's name)");
      init->add_flag("--no-near", a->no_near, "Match only names, aliases and folded names, never a near name");
      init->add_flag("--quiet", a->quiet, "Print nothing but errors");
      init->add_option("-o,--output", a->output, "The marker set to write, SET.json (\"-\": standard output)")->required();
      return [a, init] {
        if (init->parsed()) run_init(*a);
      };
    }});

}  // namespace
}  // namespace rameno::cli
