#include "rameno/io/truth.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "rameno/math/angle.hpp"
#include "rameno/math/rotation.hpp"
#include "text_scan.hpp"

namespace rameno::io {
namespace {

using math::deg_to_rad;
using math::rad_to_deg;

constexpr std::string_view kFormatLine = "# rameno ground truth 1";
constexpr std::string_view kUnits = "positions mm in lab axes; angles deg; quaternions w x y z";
constexpr int kMm = 3, kDegDecimals = 4, kQuat = 8;

// The fixed columns, in order (the DOF columns follow).
const std::vector<std::string>& fixed_columns() {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> c{"frame", "time_s", "root_x_mm", "root_y_mm", "root_z_mm", "root_qw", "root_qx", "root_qy",
                               "root_qz", "ht_plane_deg", "ht_elevation_deg", "ht_axial_deg", "clavicle_retraction_deg",
                               "clavicle_elevation_deg", "clavicle_posterior_rotation_deg",
                               "scapula_internal_rotation_deg", "scapula_upward_rotation_deg",
                               "scapula_posterior_tilt_deg"};
    for (const char* j : {"sc", "ac", "gh"})
      for (const char* k : {"qw", "qx", "qy", "qz"}) c.push_back(std::string(j) + "_" + k);
    for (std::size_t p = 0; p < sim::kTruthPointCount; ++p)
      for (const char* a : {"x", "y", "z"})
        c.push_back(std::string(sim::truth_point_name(static_cast<sim::TruthPoint>(p))) + "_" + a + "_mm");
    return c;
  }();
  return cols;
}

// Fixed-point text without a "-0.000": the sign of a value that rounds to zero is noise.
void put_number(fmt::memory_buffer& out, double v, int decimals) {
  const std::size_t start = out.size();
  fmt::format_to(std::back_inserter(out), ",{:.{}f}", v, decimals);
  if (out.size() > start + 1 && out.data()[start + 1] == '-') {
    bool zero = true;
    for (std::size_t i = start + 2; i < out.size(); ++i)
      if (out.data()[i] != '0' && out.data()[i] != '.') zero = false;
    if (zero) {
      std::string s(out.data() + start + 2, out.data() + out.size());
      out.resize(start);
      out.push_back(',');
      out.append(s.data(), s.data() + s.size());
    }
  }
}

void put_quat(fmt::memory_buffer& out, const Eigen::Quaterniond& q) {
  // One sign per rotation (w ≥ 0) so the columns are continuous where they can be.
  const Eigen::Quaterniond c = math::canonical(q);
  for (double v : {c.w(), c.x(), c.y(), c.z()}) put_number(out, v, kQuat);
}

bool key_is_writable(std::string_view k) {
  if (k.empty()) return false;
  for (char c : k)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-')) return false;
  return true;
}

}  // namespace

std::string truth_path_for(const std::string& trial_path) {
  std::filesystem::path p(trial_path);
  p.replace_extension(".truth.csv");
  return p.string();
}

std::string subject_path_for(const std::string& trial_path) {
  std::filesystem::path p(trial_path);
  p.replace_extension(".subject.x3d");
  return p.string();
}

std::string format_truth_csv(const sim::GroundTruth& t) {
  if (auto why = t.inconsistency()) throw std::invalid_argument("cannot write the truth: " + *why);
  if (!(t.rate_hz > 0.0)) throw std::invalid_argument("cannot write the truth: its rate is not positive");
  fmt::memory_buffer out;
  auto put = [&](std::string_view s) { out.append(s.data(), s.data() + s.size()); };
  put(kFormatLine);
  put("\n# units=");
  put(kUnits);
  put("\n# lab_axes=");
  put(t.lab_axes.to_string());
  fmt::format_to(std::back_inserter(out), "\n# rate_hz={}\n", t.rate_hz);
  for (const auto& [k, v] : t.metadata) {
    if (k == "units" || k == "lab_axes" || k == "rate_hz") continue;  // written above
    if (!key_is_writable(k)) throw std::invalid_argument("cannot write the truth: metadata key \"" + k + "\" is not [A-Za-z0-9_.-]+");
    if (v.find_first_of("\r\n") != std::string::npos)
      throw std::invalid_argument("cannot write the truth: metadata value of \"" + k + "\" holds a line break");
    fmt::format_to(std::back_inserter(out), "# {}={}\n", k, v);
  }
  const auto& cols = fixed_columns();
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (i) put(",");
    put(cols[i]);
  }
  for (const auto& l : t.dof_labels) {
    if (l.empty() || l.find_first_of(",\"\r\n") != std::string::npos)
      throw std::invalid_argument("cannot write the truth: DOF label \"" + l + "\" cannot be a CSV column name");
    put(",");
    put(l);
  }
  put("\n");
  const Eigen::Matrix3d to_lab = t.lab_axes.lab_to_model().transpose();
  for (std::size_t f = 0; f < t.frames.size(); ++f) {
    const sim::TruthFrame& tf = t.frames[f];
    fmt::format_to(std::back_inserter(out), "{}", t.frame_numbers[f]);
    put_number(out, t.times[f], 6);
    const Eigen::Vector3d root = to_lab * tf.root_translation * 1000.0;
    for (int k = 0; k < 3; ++k) put_number(out, root[k], kMm);
    put_quat(out, math::quat_from_matrix(to_lab * tf.root_rotation.toRotationMatrix()));
    put_number(out, rad_to_deg(tf.humerothoracic.plane_of_elevation), kDegDecimals);
    put_number(out, rad_to_deg(tf.humerothoracic.elevation), kDegDecimals);
    put_number(out, rad_to_deg(tf.humerothoracic.axial_rotation), kDegDecimals);
    const auto& g = tf.girdle;
    for (double v : {g.clavicle.retraction, g.clavicle.elevation, g.clavicle.posterior_rotation, g.scapula.internal_rotation,
                     g.scapula.upward_rotation, g.scapula.posterior_tilt})
      put_number(out, rad_to_deg(v), kDegDecimals);
    for (const auto& q : tf.joint_rotations) put_quat(out, q);
    for (const auto& p : tf.points) {
      const Eigen::Vector3d lab = to_lab * p * 1000.0;
      for (int k = 0; k < 3; ++k) put_number(out, lab[k], kMm);
    }
    for (std::size_t d = 0; d < t.dof_labels.size(); ++d) put_number(out, rad_to_deg(t.dof_angle(f, d)), kDegDecimals);
    put("\n");
  }
  return fmt::to_string(out);
}

Result<void> write_truth_csv(const std::string& path, const sim::GroundTruth& truth,
                                           const std::vector<std::string>& inputs) {
  std::string text;
  try {
    text = format_truth_csv(truth);
  } catch (const std::invalid_argument& e) {
    return ParseError{{}, 0, 0, {}, std::string(e.what()) + " (" + path + ")"};
  }
  return write_file_atomic(path, text, inputs);
}

Result<sim::GroundTruth> parse_truth_csv(std::string_view data, const std::string& file) {
  if (auto e = text::check_text(data, file, "a rameno truth file")) return *e;
  text::LineReader lines(data);
  text::Line line;
  auto error = [&](std::size_t column, std::string msg) { return ParseError{file, line.number, column, {}, std::move(msg)}; };
  if (!lines.next(line) || text::trim(line.text) != kFormatLine)
    return error(1, "expected the first line \"" + std::string(kFormatLine) + "\" of a rameno truth file");

  sim::GroundTruth t;
  bool have_axes = false, have_rate = false;
  // Header: "# key=value" lines until the column line.
  for (;;) {
    if (!lines.next(line)) return error(1, "the file ends before its column header line");
    if (line.text.empty() || line.text[0] != '#') break;
    std::string_view body = text::trim(line.text.substr(1));
    const auto eq = body.find('=');
    if (eq == std::string_view::npos || eq == 0)
      return text::error_at(file, line, body, "expected \"# key=value\" in the truth header, found " + text::quote(body));
    const std::string key(text::trim(body.substr(0, eq)));
    const std::string value(text::trim(body.substr(eq + 1)));
    // What format_truth_csv can write back: a file read is a file that can be rewritten.
    if (!key_is_writable(key))
      return text::error_at(file, line, body, "a truth header key is [A-Za-z0-9_.-]+, found " + text::quote(key));
    if (value.find('\r') != std::string::npos)
      return text::error_at(file, line, body, "the value of \"" + key + "\" holds a carriage return");
    if (key == "lab_axes") {
      std::string why;
      auto ax = mocap::LabAxes::parse(value, &why);
      if (!ax) return text::error_at(file, line, body, "lab_axes: " + why);
      t.lab_axes = *ax;
      have_axes = true;
    } else if (key == "rate_hz") {
      double r = 0.0;
      if (text::parse_double(value, r) != text::Number::ok || !(r > 0.0))
        return text::error_at(file, line, body, "rate_hz must be a positive number, found " + text::quote(value));
      t.rate_hz = r;
      have_rate = true;
    } else if (key != "units") {
      t.metadata[key] = value;
    }
  }
  if (!have_axes || !have_rate) return error(1, "the truth header lacks \"# lab_axes=…\" or \"# rate_hz=…\"");

  // Column header.
  std::vector<std::string_view> fields;
  text::split(line.text, ',', fields);
  const auto& cols = fixed_columns();
  if (fields.size() < cols.size()) return error(1, fmt::format("expected at least the {} fixed truth columns, found {} fields", cols.size(), fields.size()));
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (text::trim(fields[i]) != cols[i])
      return text::error_at(file, line, fields[i], fmt::format("expected column {} to be \"{}\", found {}", i + 1, cols[i], text::quote(fields[i])));
  for (std::size_t i = cols.size(); i < fields.size(); ++i) {
    const std::string label(text::trim(fields[i]));
    // The writer's rule (format_truth_csv): no quote or carriage return in a column name; a quote
    // inside one was read and could not be written back (found by truth_fuzz).
    if (label.empty() || label.find_first_of("\"\r") != std::string::npos)
      return text::error_at(file, line, fields[i], "expected a DOF label such as r_shoulder.x, found " + text::quote(label));
    if (std::find(t.dof_labels.begin(), t.dof_labels.end(), label) != t.dof_labels.end())
      return text::error_at(file, line, fields[i], "DOF column " + text::quote(label) + " appears twice");
    t.dof_labels.push_back(label);
  }
  const std::size_t width = fields.size(), ndof = t.dof_labels.size();
  const std::size_t max_rows = text::count_lines(data);  // bounded by the file, never by a header
  t.frames.reserve(max_rows);

  const Eigen::Matrix3d to_model = t.lab_axes.lab_to_model();
  std::vector<double> v(width);
  while (lines.next(line)) {
    if (text::is_blank(line.text)) continue;
    text::split(line.text, ',', fields);
    if (fields.size() != width)
      return error(1, fmt::format("expected {} fields as the column header has, found {}{}", width, fields.size(),
                                  line.terminated ? "" : " (the file seems truncated)"));
    std::int64_t frame = 0;
    if (!text::parse_i64(fields[0], frame)) return text::error_at(file, line, fields[0], "expected a frame number, found " + text::quote(fields[0]));
    if (!t.frame_numbers.empty() && frame <= t.frame_numbers.back())
      return text::error_at(file, line, fields[0], fmt::format("frame numbers must increase: {} follows {}", frame, t.frame_numbers.back()));
    for (std::size_t i = 1; i < width; ++i) {
      const text::Number st = text::parse_double(fields[i], v[i]);
      if (st != text::Number::ok) return text::error_at(file, line, fields[i], "column " + std::string(i < cols.size() ? cols[i] : t.dof_labels[i - cols.size()]) + ": " + text::number_problem(st, fields[i]));
    }
    std::size_t c = 2;
    auto vec = [&]() {
      Eigen::Vector3d p(v[c], v[c + 1], v[c + 2]);
      c += 3;
      return p;
    };
    std::optional<ParseError> bad;
    auto quat = [&]() {
      const Eigen::Vector4d wxyz(v[c], v[c + 1], v[c + 2], v[c + 3]);
      // Not `> 1e-3` but `!(<= 1e-3)`: a norm that overflows to infinity (components ~1e200) is not
      // unit either, and normalising it threw (found by truth_fuzz).
      const bool unit = std::abs(wxyz.norm() - 1.0) <= 1e-3;
      if (!unit && !bad)
        bad = text::error_at(file, line, fields[c], fmt::format("columns {}..{} are not a unit quaternion (norm {:.6f})", cols[c], cols[c + 3], wxyz.norm()));
      c += 4;
      return unit ? math::quat_from_wxyz(wxyz) : Eigen::Quaterniond::Identity();
    };
    sim::TruthFrame tf;
    tf.root_translation = to_model * vec() / 1000.0;
    tf.root_rotation = math::quat_from_matrix(to_model * math::matrix_from_quat(quat()));
    tf.humerothoracic = {deg_to_rad(v[c]), deg_to_rad(v[c + 1]), deg_to_rad(v[c + 2])};
    c += 3;
    tf.humerothoracic_rotation = math::quat_from_matrix(anatomy::humerothoracic_rotation(tf.humerothoracic));
    tf.girdle.clavicle = {deg_to_rad(v[c]), deg_to_rad(v[c + 1]), deg_to_rad(v[c + 2])};
    tf.girdle.scapula = {deg_to_rad(v[c + 3]), deg_to_rad(v[c + 4]), deg_to_rad(v[c + 5])};
    c += 6;
    for (auto& q : tf.joint_rotations) q = quat();
    for (auto& p : tf.points) p = to_model * vec() / 1000.0;
    if (bad) return *bad;
    t.frame_numbers.push_back(frame);
    t.times.push_back(v[1]);
    for (std::size_t d = 0; d < ndof; ++d) t.dof_angles.push_back(deg_to_rad(v[c + d]));
    t.frames.push_back(tf);
  }
  if (t.frames.empty()) return ParseError{file, lines.line_number(), 1, {}, "the truth file has no data line"};
  return t;
}

Result<sim::GroundTruth> read_truth_csv(const std::string& path) {
  auto bytes = read_file_bytes(path);
  if (!bytes.ok()) return bytes.error();
  return parse_truth_csv(*bytes, path);
}

}  // namespace rameno::io
