// rameno simulate MOTION -o TRIAL.tsv: a synthetic trial with known truth (docs/SIMULATOR.md).
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "rameno/ik/calibrate.hpp"
#include "common.hpp"
#include "rameno/anatomy/joint_model.hpp"
#include "rameno/anatomy/shoulder.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/result.hpp"
#include "rameno/io/motion_curves.hpp"
#include "rameno/io/qualisys_tsv.hpp"
#include "rameno/io/truth.hpp"
#include "rameno/math/angle.hpp"
#include "rameno/sim/simulate.hpp"
#include "rameno/sim/subject.hpp"

namespace rameno::cli {
namespace {

struct SimulateArgs {
  std::string motion, output, model = "default", rhythm = "combined";
  double height = 1.75, noise_mm = 1.0, sta = 1.0, rate = 200.0, sway_deg = 0.0;
  sim::ArtefactOptions artefact;  // the amplitudes --sta scales
  std::uint64_t seed = 1;
  std::size_t frames = 1400, gaps = 0;
  bool no_perturb = false, quiet = false, scapula_markers = false;
};

// The DOF model the truth's angle columns are written in: the one `rameno solve` builds by default
// (anatomy::default_joint_model_set, --stiffness none): the thesis's anatomical shoulder frames where
// the subject has the points they need, the defaults elsewhere. Frames and sequences are the same
// for every --stiffness model, so the columns read the same whichever the solve uses.
anatomy::DofModel solve_dof_model(const model::Skeleton& skel) {
  try {
    return ik::default_calibration_dofs(skel);
  } catch (const std::invalid_argument& e) {
    throw Failure(e.what());
  }
}

void run(const SimulateArgs& a) {
  namespace fs = std::filesystem;
  if (fs::path(a.output).extension() != ".tsv") throw UsageError("-o must name a Qualisys .tsv file, e.g. ABD.tsv");
  if (!(a.height > 0.5 && a.height < 2.5)) throw UsageError("--height must be a human stature in metres (0.5 to 2.5)");
  if (!(a.noise_mm >= 0.0) || !(a.sta >= 0.0) || !(a.sway_deg >= 0.0) || !(a.artefact.acromion_slide_m >= 0.0))
    throw UsageError("--noise-mm, --sta, --sta-acromion-mm and --sway-deg must not be negative");
  if (!(a.artefact.deltoid_twist_lag >= 0.0 && a.artefact.deltoid_twist_lag <= 1.0) ||
      !(a.artefact.epicondyle_twist_lag >= 0.0 && a.artefact.epicondyle_twist_lag <= 1.0))
    throw UsageError("--sta-deltoid-lag and --sta-epicondyle-lag are fractions between 0 and 1");
  if (a.frames < 2) throw UsageError("--frames must be at least 2");
  if (!(a.rate > 0.0)) throw UsageError("--rate must be a positive frequency in Hz");
  const auto rhythm = anatomy::parse_rhythm_model(a.rhythm);
  if (!rhythm) throw UsageError("--rhythm must be combined, de-groot-brand or ludewig, not \"" + a.rhythm + "\"");

  std::vector<std::string> inputs;
  sim::MotionSource source;
  if (a.motion.rfind("curves:", 0) == 0) {
    const std::string file = a.motion.substr(7);
    if (file.empty()) throw UsageError("curves: needs a file, e.g. curves:arm.csv");
    auto curves = io::read_motion_curves(file);
    if (!curves.ok()) throw Failure(curves.error().to_string());
    source = sim::MotionSource::from_curves(fs::path(file).filename().string(), std::move(curves).value());
    inputs.push_back(file);
  } else if (const auto m = sim::parse_motion(a.motion)) {
    source = sim::MotionSource::of(*m);
  } else {
    throw UsageError("unknown motion \"" + a.motion + "\": use ABD, FLX, EX, IN, SCAPTION, STATIC, CIRCUMDUCTION, ELBOWFLEX or curves:FILE");
  }

  const std::string model_path = resolve_model_path(a.model);
  inputs.push_back(model_path);
  const model::Skeleton base = load_model(model_path, a.quiet);
  sim::SubjectOptions so;
  so.height_m = a.height;
  so.seed = a.seed;
  so.perturb = !a.no_perturb;
  model::Skeleton subject;
  try {
    subject = sim::make_subject(base, so);
  } catch (const std::invalid_argument& e) {
    throw Failure(e.what());
  }
  const anatomy::DofModel dofs = solve_dof_model(subject);

  sim::SimulationOptions o;
  o.frames = a.frames;
  o.rate_hz = a.rate;
  o.seed = a.seed;
  o.noise_sd_m = a.noise_mm / 1000.0;
  o.artefact = a.artefact;
  o.artefact.scale = a.sta;
  o.gaps = a.gaps;
  o.sway_rad = math::deg_to_rad(a.sway_deg);
  o.rhythm = *rhythm;
  if (a.scapula_markers)
    for (const char* m : {"r_angulus_acromialis", "r_trigonum_spinae", "r_angulus_inferior"}) o.markers.emplace_back(m);
  sim::SimulatedTrial simulated;
  try {
    simulated = sim::simulate(subject, dofs, source, o);
  } catch (const std::invalid_argument& e) {
    throw Failure(std::string(e.what()) + " (model " + model_path + ")");
  }
  const std::string truth_path = io::truth_path_for(a.output), subject_path = io::subject_path_for(a.output);
  simulated.truth.metadata["height_m"] = fmt::format("{}", a.height);
  simulated.truth.metadata["subject"] = fs::path(subject_path).filename().string();
  simulated.truth.metadata["perturbed"] = a.no_perturb ? "no" : "yes";
  simulated.truth.metadata["model"] = a.model == "default" ? "default" : fs::path(model_path).filename().string();

  if (auto e = io::create_folder_of(a.output); !e) throw_error(e.error());
  if (auto e = io::write_hanim_x3d(subject_path, subject, {}, inputs); !e) throw_error(e.error());
  if (auto e = io::write_truth_csv(truth_path, simulated.truth, inputs); !e) throw_error(e.error());
  io::TsvWriteOptions topt;
  topt.layout = io::TsvLayout::qtm_2005;
  if (auto e = io::write_qualisys_tsv(a.output, simulated.markers, topt, inputs); !e) throw_error(e.error());
  if (!a.quiet)
    std::cout << fmt::format("simulated {}: {} frames at {} Hz, {} markers; subject {:.2f} m, seed {}; noise {} mm, "
                             "soft-tissue artefact x{}, {} gap(s), {} rhythm\nwrote {}, {}, {}\n",
                             source.name, a.frames, a.rate, o.markers.size(), a.height, a.seed, a.noise_mm, a.sta, a.gaps,
                             anatomy::rhythm_model_name(*rhythm), a.output, truth_path, subject_path);
}

const bool simulate_registered = register_command(Command{
    "simulate", "Synthesise a trial with known joint angles and scapula positions (thesis §9.1 motions)",
    [](CLI::App& sub) -> std::function<void()> {
      auto a = std::make_shared<SimulateArgs>();
      sub.add_option("MOTION", a->motion,
                     "ABD (abduction), FLX (flexion), EX / IN (external / internal rotation through extreme "
                     "positions), SCAPTION (scapular-plane elevation), STATIC (anatomical position with a small sway, for "
                     "rameno calibrate), CIRCUMDUCTION (arm circles, a functional GH trial), ELBOWFLEX (elbow flexion, a functional elbow trial), or curves:FILE (angle curves, docs/SIMULATOR.md)")
          ->required();
      sub.add_option("-o,--output", a->output, "Trial to write, TRIAL.tsv; TRIAL.truth.csv and TRIAL.subject.x3d go next to it")
          ->required();
      sub.add_option("--height", a->height, "Subject stature, metres")->capture_default_str();
      sub.add_option("--seed", a->seed, "Seed of the subject's proportions, the noise, the gaps and the sway")->capture_default_str();
      sub.add_option("--noise-mm", a->noise_mm, "Gaussian marker noise per coordinate (SD), millimetres")->capture_default_str();
      sub.add_option("--sta", a->sta, "Soft-tissue artefact: factor on every amplitude below (0 = off)")->capture_default_str();
      sub.add_option_function<double>(
             "--sta-acromion-mm", [a](double mm) { a->artefact.acromion_slide_m = mm / 1000.0; },
             "Slide of the acromion marker over the scapula at full elevation, mm (default 15; 0 = off)");
      sub.add_option("--sta-deltoid-lag", a->artefact.deltoid_twist_lag,
                     "Fraction of the humeral axial rotation the deltoid marker misses (0 = off)")
          ->capture_default_str();
      sub.add_option("--sta-epicondyle-lag", a->artefact.epicondyle_twist_lag,
                     "Fraction of the humeral axial rotation the epicondyle markers miss (0 = off)")
          ->capture_default_str();
      sub.add_option("--frames", a->frames, "Number of frames")->capture_default_str();
      sub.add_option("--rate", a->rate, "Frame rate, Hz")->capture_default_str();
      sub.add_option("--gaps", a->gaps, "Number of gaps (5-40 frames each) in the arm and thorax markers")->capture_default_str();
      sub.add_option("--sway-deg", a->sway_deg, "Amplitude of a slow trunk sway, degrees (0 = still)")->capture_default_str();
      sub.add_option("--rhythm", a->rhythm, "Scapulohumeral rhythm: combined (Ludewig 2009 + de Groot & Brand 2001 plane slopes), de-groot-brand, ludewig")
          ->capture_default_str();
      sub.add_option("--model", a->model, "Base H-Anim humanoid, or \"default\"")->capture_default_str();
      sub.add_flag("--no-perturb", a->no_perturb, "Only scale the base humanoid; keep its proportions and joint centres");
      sub.add_flag("--scapula-markers", a->scapula_markers,
                   "Also measure the scapula at AA, TS and AI (r_angulus_acromialis, r_trigonum_spinae, "
                   "r_angulus_inferior; bone-fixed, as a scapula cluster), for the marker set thesis-scapula");
      sub.add_flag("--quiet", a->quiet, "Print nothing but errors");
      return [a] { run(*a); };
    }});

}  // namespace
}  // namespace rameno::cli
