#include "marker_output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "command.hpp"
#include "common.hpp"
#include "rameno/io/c3d.hpp"
#include "rameno/io/qualisys_tsv.hpp"
#include "rameno/io/trc.hpp"

namespace rameno::cli {

namespace fs = std::filesystem;

void add_marker_write_options(CLI::App& sub, MarkerWriteArgs& a, const std::string& group) {
  sub.add_option("--units", a.units,
                 "Length unit written: TRC mm, cm or m; C3D mm or m; TSV is always mm (default: the input's own "
                 "unit when the target can state it, else mm)")
      ->group(group);
  sub.add_option("--decimals", a.decimals, "TSV/TRC: digits after the decimal point (default TSV 3, TRC 0.1 µm)")
      ->group(group);
  sub.add_option("--out-axes", a.out_axes,
                 "Lab axes to write in, as model x,y,z (default: IN's own, the coordinates as measured; x,y,z writes "
                 "model space, +Y up, OpenSim's convention)")
      ->group(group);
  sub.add_option("--tsv-layout", a.tsv_layout,
                 "TSV output: frame-time (Frame and Time columns, keeps frame numbers) or 2005 (the thesis's QTM layout)")
      ->capture_default_str()
      ->group(group);
}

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

const char* marker_format_name(io::MarkerFileFormat f) {
  switch (f) {
    case io::MarkerFileFormat::qualisys_tsv: return "Qualisys TSV";
    case io::MarkerFileFormat::opensim_trc: return "OpenSim TRC";
    case io::MarkerFileFormat::c3d: return "C3D";
  }
  return "?";
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(b, ec) && fs::equivalent(a, b, ec)) return true;
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

MarkerWritePlan plan_marker_write(const std::string& out, const MarkerWriteArgs& a) {
  const auto to = marker_format_of_extension(out);
  if (!to)
    throw UsageError(fmt::format("{}: unknown extension \"{}\"; marker data converts to .tsv (Qualisys), .trc (OpenSim) "
                                 "or .c3d",
                                 out, lower_extension(out)));
  MarkerWritePlan p;
  p.to = *to;
  if (!a.out_axes.empty()) p.out_axes = parse_axes_option("--out-axes", a.out_axes);
  if (a.decimals && *to != io::MarkerFileFormat::c3d) {
    const int most = *to == io::MarkerFileFormat::opensim_trc ? 12 : 9;
    if (*a.decimals < 0 || *a.decimals > most)
      throw UsageError(fmt::format("--decimals {}: {} takes 0 to {} digits after the decimal point (writing {})", *a.decimals,
                                   *to == io::MarkerFileFormat::opensim_trc ? "TRC" : "TSV", most, out));
  }
  if (a.decimals && *to == io::MarkerFileFormat::c3d)
    throw UsageError("--decimals does not apply to C3D (coordinates are stored as 32-bit floats)");
  if (a.tsv_layout != "frame-time" && a.tsv_layout != "2005")
    throw UsageError("--tsv-layout must be frame-time or 2005, not \"" + a.tsv_layout + "\"");
  return p;
}

namespace {

// The unit written: --units, else the input's own when the target can state it, else mm.
std::string target_units(const MarkerWriteArgs& a, const mocap::MarkerTrial& t, io::MarkerFileFormat to) {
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
      throw UsageError(fmt::format("--units {}: {} states {}", a.units, marker_format_name(to),
                                   to == io::MarkerFileFormat::qualisys_tsv ? "millimetres only"
                                   : to == io::MarkerFileFormat::c3d       ? "mm or m"
                                                                           : "mm, cm or m"));
    return u;
  }
  const std::string own = normal(t.source_units);
  return allowed(own) ? own : std::string("mm");
}

}  // namespace

std::string write_marker_file(const std::string& in, const std::string& out, mocap::MarkerTrial& trial,
                              const MarkerWriteArgs& a, const MarkerWritePlan& plan) {
  if (plan.out_axes) trial.lab_axes = *plan.out_axes;  // the writers map model space back with trial.lab_axes
  const std::string units = target_units(a, trial, plan.to);
  const std::vector<std::string> inputs{in};
  Result<void> err;
  std::string detail;
  switch (plan.to) {
    case io::MarkerFileFormat::qualisys_tsv: {
      io::TsvWriteOptions o;
      o.layout = a.tsv_layout == "2005" ? io::TsvLayout::qtm_2005 : io::TsvLayout::qtm_frame_time;
      o.gaps = o.layout == io::TsvLayout::qtm_2005 ? io::TsvGapStyle::zeros : io::TsvGapStyle::empty;
      if (a.decimals) o.decimals = *a.decimals;
      if (o.layout == io::TsvLayout::qtm_2005) {
        for (std::size_t f = 0; f < trial.frame_count(); ++f)
          if (trial.frame_numbers[f] != static_cast<std::int64_t>(f) + 1)
            throw Failure(fmt::format("{}: frame {} of the trial is numbered {}; the 2005 TSV layout has no Frame column "
                                      "and would renumber the frames 1, 2, 3… (use --tsv-layout frame-time)",
                                      in, f + 1, trial.frame_numbers[f]));
      }
      if (auto why = io::tsv_unwritable_reason(trial, o)) throw Failure(in + ": cannot be written as TSV: " + *why);
      err = io::write_qualisys_tsv(out, trial, o, inputs);
      detail = fmt::format("mm, {} decimals, {} layout", o.decimals, a.tsv_layout);
      break;
    }
    case io::MarkerFileFormat::opensim_trc: {
      io::TrcWriteOptions o;
      o.units = units == "m" ? io::TrcUnits::m : units == "cm" ? io::TrcUnits::cm : io::TrcUnits::mm;
      if (a.decimals) o.decimals = *a.decimals;
      if (auto why = io::trc_unwritable_reason(trial, o)) throw Failure(in + ": cannot be written as TRC: " + *why);
      err = io::write_trc(out, trial, o, inputs);
      const int dec = o.decimals.value_or(units == "m" ? 7 : units == "cm" ? 5 : 4);
      detail = fmt::format("{}, {} decimals", units, dec);
      break;
    }
    case io::MarkerFileFormat::c3d: {
      io::C3dWriteOptions o;
      o.units = units;
      err = io::write_c3d(out, trial, o, inputs);
      detail = fmt::format("{}, 32-bit float", units);
      break;
    }
  }
  if (!err) {
    const std::string why = err.error().to_string();
    throw Failure(why.find(out) != std::string::npos
                      ? why
                      : fmt::format("{}: cannot write {} as {}: {}", out, in, marker_format_name(plan.to), why));
  }
  return detail;
}

}  // namespace rameno::cli
