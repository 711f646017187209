#include "simulate_options.hpp"

#include <filesystem>

#include "command.hpp"
#include "common.hpp"
#include "rameno/anatomy/rhythm.hpp"
#include "rameno/math/angle.hpp"

namespace rameno::cli {

void add_simulate_options(CLI::App& sub, SimulateArgs& a, bool output_required) {
  sub.add_option("MOTION", a.motion,
                 "ABD (abduction), FLX (flexion), EX / IN (external / internal rotation through extreme "
                 "positions), SCAPTION (scapular-plane elevation), STATIC (anatomical position with a small sway, for "
                 "rameno calibrate), CIRCUMDUCTION (arm circles, a functional GH trial), ELBOWFLEX (elbow flexion, a functional elbow trial), or curves:FILE (angle curves, docs/SIMULATOR.md)")
      ->required();
  auto* output = sub.add_option("-o,--output", a.output, "Trial to write, TRIAL.tsv; TRIAL.truth.csv and TRIAL.subject.x3d go next to it");
  if (output_required) output->required();
  sub.add_option("--height", a.height, "Subject stature, metres")->capture_default_str();
  sub.add_option("--seed", a.seed, "Seed of the subject's proportions, the noise, the gaps and the sway")->capture_default_str();
  sub.add_option("--noise-mm", a.noise_mm, "Gaussian marker noise per coordinate (SD), millimetres")->capture_default_str();
  sub.add_option("--sta", a.sta, "Soft-tissue artefact: factor on every amplitude below (0 = off)")->capture_default_str();
  sub.add_option_function<double>(
         "--sta-acromion-mm", [&a](double mm) { a.artefact.acromion_slide_m = mm / 1000.0; },
         "Slide of the acromion marker over the scapula at full elevation, mm (default 15; 0 = off)");
  sub.add_option("--sta-deltoid-lag", a.artefact.deltoid_twist_lag,
                 "Fraction of the humeral axial rotation the deltoid marker misses (0 = off)")
      ->capture_default_str();
  sub.add_option("--sta-epicondyle-lag", a.artefact.epicondyle_twist_lag,
                 "Fraction of the humeral axial rotation the epicondyle markers miss (0 = off)")
      ->capture_default_str();
  sub.add_option("--frames", a.frames, "Number of frames")->capture_default_str();
  sub.add_option("--rate", a.rate, "Frame rate, Hz")->capture_default_str();
  sub.add_option("--gaps", a.gaps, "Number of gaps (5-40 frames each) in the arm and thorax markers")->capture_default_str();
  sub.add_option("--sway-deg", a.sway_deg, "Amplitude of a slow trunk sway, degrees (0 = still)")->capture_default_str();
  sub.add_option("--rhythm", a.rhythm, "Scapulohumeral rhythm: combined (Ludewig 2009 + de Groot & Brand 2001 plane slopes), de-groot-brand, ludewig, ludewig-planes (Ludewig 2009's three planes)")
      ->capture_default_str();
  sub.add_option("--model", a.model, "Base H-Anim humanoid, or \"default\"")->capture_default_str();
  sub.add_flag("--no-perturb", a.no_perturb, "Only scale the base humanoid; keep its proportions and joint centres");
  sub.add_flag("--scapula-markers", a.scapula_markers,
               "Also measure the scapula at AA, TS and AI (r_angulus_acromialis, r_trigonum_spinae, "
               "r_angulus_inferior; bone-fixed, as a scapula cluster), for the marker set thesis-scapula");
  sub.add_flag("--quiet", a.quiet, "Print nothing but errors");
}

pipeline::SimulationJob simulation_job(const SimulateArgs& a) {
  namespace fs = std::filesystem;
  if (!a.output.empty() && fs::path(a.output).extension() != ".tsv")
    throw UsageError("-o must name a Qualisys .tsv file, e.g. ABD.tsv");
  if (!(a.height > 0.5 && a.height < 2.5)) throw UsageError("--height must be a human stature in metres (0.5 to 2.5)");
  if (!(a.noise_mm >= 0.0) || !(a.sta >= 0.0) || !(a.sway_deg >= 0.0) || !(a.artefact.acromion_slide_m >= 0.0))
    throw UsageError("--noise-mm, --sta, --sta-acromion-mm and --sway-deg must not be negative");
  if (!(a.artefact.deltoid_twist_lag >= 0.0 && a.artefact.deltoid_twist_lag <= 1.0) ||
      !(a.artefact.epicondyle_twist_lag >= 0.0 && a.artefact.epicondyle_twist_lag <= 1.0))
    throw UsageError("--sta-deltoid-lag and --sta-epicondyle-lag are fractions between 0 and 1");
  if (a.frames < 2) throw UsageError("--frames must be at least 2");
  if (!(a.rate > 0.0)) throw UsageError("--rate must be a positive frequency in Hz");
  const auto rhythm = anatomy::parse_rhythm_model(a.rhythm);
  if (!rhythm) throw UsageError("--rhythm must be combined, de-groot-brand, ludewig or ludewig-planes, not \"" + a.rhythm + "\"");

  pipeline::SimulationJob job;
  job.motion = a.motion;
  job.model_path = resolve_model_path(a.model);
  job.model_label = a.model;
  job.subject.height_m = a.height;
  job.subject.seed = a.seed;
  job.subject.perturb = !a.no_perturb;
  sim::SimulationOptions& o = job.options;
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
  job.noise_mm = a.noise_mm;
  job.sta = a.sta;
  job.output = a.output;
  return job;
}

}  // namespace rameno::cli
