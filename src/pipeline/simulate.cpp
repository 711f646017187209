#include "rameno/pipeline/simulate.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>

#include "rameno/anatomy/rhythm.hpp"
#include "rameno/ik/calibrate.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/motion_curves.hpp"
#include "rameno/io/qualisys_tsv.hpp"
#include "rameno/io/result.hpp"
#include "rameno/io/truth.hpp"

namespace rameno::pipeline {

Result<SimulationOutcome> run_simulation(const SimulationJob& job, std::vector<Warning>& warnings) {
  namespace fs = std::filesystem;
  std::vector<std::string> inputs;
  sim::MotionSource source;
  if (job.motion.rfind("curves:", 0) == 0) {
    const std::string file = job.motion.substr(7);
    if (file.empty()) return argument_error("curves: needs a file, e.g. curves:arm.csv");
    auto curves = io::read_motion_curves(file);
    if (!curves.ok()) return curves.error();
    source = sim::MotionSource::from_curves(fs::path(file).filename().string(), std::move(curves).value());
    inputs.push_back(file);
  } else if (const auto m = sim::parse_motion(job.motion)) {
    source = sim::MotionSource::of(*m);
  } else {
    return argument_error("unknown motion \"" + job.motion +
                          "\": use ABD, FLX, EX, IN, SCAPTION, STATIC, CIRCUMDUCTION, ELBOWFLEX or curves:FILE");
  }

  inputs.push_back(job.model_path);
  auto base = io::read_hanim(job.model_path, {}, &warnings);
  if (!base.ok()) return base.error();
  SimulationOutcome o;
  o.motion_name = source.name;
  try {
    o.subject = sim::make_subject(*base, job.subject);
    // The truth's angles in the DOF model `rameno solve` builds by default on the subject
    // (anatomy::default_joint_model_set, --stiffness none), so that its columns are angles.csv's.
    const anatomy::DofModel dofs = ik::default_calibration_dofs(o.subject);
    o.simulated = sim::simulate(o.subject, dofs, source, job.options);
  } catch (const std::invalid_argument& e) {
    return ParseError{job.model_path, 0, 0, {}, e.what()};
  }
  const std::string truth_path = job.output.empty() ? std::string() : io::truth_path_for(job.output);
  const std::string subject_path = job.output.empty() ? std::string() : io::subject_path_for(job.output);
  auto& meta = o.simulated.truth.metadata;
  meta["height_m"] = fmt::format("{}", job.subject.height_m);
  if (!subject_path.empty()) meta["subject"] = fs::path(subject_path).filename().string();
  meta["perturbed"] = job.subject.perturb ? "yes" : "no";
  meta["model"] = job.model_label == "default" ? "default" : fs::path(job.model_path).filename().string();
  if (job.output.empty()) return o;

  if (auto e = io::create_folder_of(job.output); !e) return e.error();
  if (auto e = io::write_hanim_x3d(subject_path, o.subject, {}, inputs); !e) return e.error();
  if (auto e = io::write_truth_csv(truth_path, o.simulated.truth, inputs); !e) return e.error();
  io::TsvWriteOptions topt;
  topt.layout = io::TsvLayout::qtm_2005;
  if (auto e = io::write_qualisys_tsv(job.output, o.simulated.markers, topt, inputs); !e) return e.error();
  o.written = {job.output, truth_path, subject_path};
  return o;
}

std::string format_outcome(const SimulationJob& job, const SimulationOutcome& o) {
  const auto& opt = job.options;
  std::string s = fmt::format(
      "simulated {}: {} frames at {} Hz, {} markers; subject {:.2f} m, seed {}; noise {} mm, soft-tissue artefact x{}, "
      "{} gap(s), {} rhythm\n",
      o.motion_name, opt.frames, opt.rate_hz, o.simulated.markers.marker_count(), job.subject.height_m, opt.seed,
      job.noise_mm, job.sta, opt.gaps, anatomy::rhythm_model_name(opt.rhythm));
  if (!o.written.empty()) s += fmt::format("wrote {}, {}, {}\n", o.written[0], o.written[1], o.written[2]);
  return s;
}

}  // namespace rameno::pipeline
