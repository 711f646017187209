#include "rameno/io/motion_curves.hpp"

#include <fmt/format.h>

#include <array>
#include <utility>
#include <vector>

#include "rameno/math/angle.hpp"
#include "text_scan.hpp"

namespace rameno::io {
namespace {

using PostureField = double sim::ArmPosture::*;

// Column names and the posture field each fills (degrees in the file).
const std::array<std::pair<std::string_view, PostureField>, 10> kColumns{{
    {"plane_of_elevation_deg", &sim::ArmPosture::plane_of_elevation},
    {"elevation_deg", &sim::ArmPosture::elevation},
    {"twist_deg", &sim::ArmPosture::twist},
    {"elbow_flexion_deg", &sim::ArmPosture::elbow_flexion},
    {"pronation_deg", &sim::ArmPosture::pronation},
    {"wrist_flexion_deg", &sim::ArmPosture::wrist_flexion},
    {"wrist_deviation_deg", &sim::ArmPosture::wrist_deviation},
    {"trunk_flexion_deg", &sim::ArmPosture::trunk_flexion},
    {"trunk_lateral_bending_deg", &sim::ArmPosture::trunk_lateral_bending},
    {"trunk_axial_rotation_deg", &sim::ArmPosture::trunk_axial_rotation},
}};

bool is_comment(std::string_view line) {
  const std::string_view t = text::trim(line);
  return t.empty() || t.front() == '#';
}

}  // namespace

Result<sim::MotionCurves> parse_motion_curves(std::string_view data, const std::string& file) {
  if (auto e = text::check_text(data, file, "a motion-curve CSV file")) return *e;
  text::LineReader lines(data);
  text::Line line;
  while (lines.next(line) && is_comment(line.text)) {
  }
  if (line.number == 0 || is_comment(line.text))
    return ParseError{file, lines.line_number(), 1, {}, "expected a column header line such as time_s,elevation_deg"};

  std::vector<std::string_view> fields;
  text::split(line.text, ',', fields);
  text::drop_trailing_empty(fields);
  // Per column: -1 = time, else the index into kColumns.
  std::vector<int> role(fields.size(), -2);
  bool have_time = false;
  std::size_t time_col = 0;
  std::array<bool, kColumns.size()> seen{};
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string_view name = text::trim(fields[i]);
    if (name == "time_s") {
      if (have_time) return text::error_at(file, line, fields[i], "column time_s appears twice");
      have_time = true;
      time_col = i;
      role[i] = -1;
      continue;
    }
    for (std::size_t k = 0; k < kColumns.size(); ++k)
      if (name == kColumns[k].first) {
        if (seen[k]) return text::error_at(file, line, fields[i], fmt::format("column {} appears twice", name));
        seen[k] = true;
        role[i] = static_cast<int>(k);
      }
    if (role[i] == -2) {
      std::string known = "time_s";
      for (const auto& c : kColumns) known += ", " + std::string(c.first);
      return text::error_at(file, line, fields[i], fmt::format("unknown column {}; the columns are {}", text::quote(name), known));
    }
  }
  if (!have_time) return ParseError{file, line.number, 1, {}, "the header has no time_s column"};

  sim::MotionCurves c;
  const std::size_t width = fields.size();
  c.time_s.reserve(text::count_lines(data));
  while (lines.next(line)) {
    if (is_comment(line.text)) continue;
    text::split(line.text, ',', fields);
    text::drop_trailing_empty(fields);
    if (fields.size() != width)
      return ParseError{file, line.number, 1, {},
                        fmt::format("expected {} fields as the header names, found {}", width, fields.size())};
    sim::ArmPosture p;
    double t = 0.0;
    for (std::size_t i = 0; i < width; ++i) {
      double v = 0.0;
      const text::Number st = text::parse_double(fields[i], v);
      if (st != text::Number::ok) return text::error_at(file, line, fields[i], text::number_problem(st, fields[i]));
      if (role[i] == -1) {
        t = v;
      } else {
        const auto& col = kColumns[static_cast<std::size_t>(role[i])];
        if (col.second == &sim::ArmPosture::elevation && v < 0.0)
          return text::error_at(file, line, fields[i], "the elevation must not be negative (use the plane of elevation)");
        p.*(col.second) = math::deg_to_rad(v);
      }
    }
    if (!c.time_s.empty() && !(t > c.time_s.back()))
      return text::error_at(file, line, fields[time_col], fmt::format("times must increase: {} follows {}", t, c.time_s.back()));
    c.time_s.push_back(t);
    c.postures.push_back(p);
  }
  if (c.time_s.empty()) return ParseError{file, lines.line_number(), 1, {}, "the file has no data row"};
  return c;
}

Result<sim::MotionCurves> read_motion_curves(const std::string& path) {
  auto bytes = read_file_bytes(path);
  if (!bytes.ok()) return bytes.error();
  return parse_motion_curves(*bytes, path);
}

}  // namespace rameno::io
