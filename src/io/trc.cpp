#include "rameno/io/trc.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <unordered_map>

#include "text_scan.hpp"

namespace rameno::io {

namespace {

using mocap::MarkerTrial;
using text::Line;

/// Metres per unit for the unit names TRC writers use, or nullopt.
std::optional<double> units_per_metre(std::string_view u) {
  if (text::iequals(u, "mm") || text::iequals(u, "millimeters") || text::iequals(u, "millimetres")) return 1000.0;
  if (text::iequals(u, "cm") || text::iequals(u, "centimeters") || text::iequals(u, "centimetres")) return 100.0;
  if (text::iequals(u, "m") || text::iequals(u, "meters") || text::iequals(u, "metres")) return 1.0;
  return std::nullopt;
}

class TrcParser {
 public:
  TrcParser(std::string_view text, const std::string& file, const MarkerReadOptions& opt, std::vector<Warning>* w)
      : text_(text), file_(file), opt_(opt), warnings_(w), lines_(text) {}
  Result<MarkerTrial> run();

 private:
  /// Next line of the header; an error naming what was expected when the file ends first.
  std::optional<ParseError> header(Line& line, const char* expected) {
    if (lines_.next(line)) return std::nullopt;
    return ParseError{file_, std::max<std::size_t>(lines_.line_number(), 1), 1, {},
                      std::string("the header ends early (file truncated?): expected ") + expected};
  }
  std::optional<ParseError> keys_and_values(const Line& keys, const Line& values);
  std::optional<ParseError> names(const Line& line);
  std::optional<ParseError> data_line(const Line& line);
  void warn(std::size_t line, std::string msg) {
    if (warnings_) warnings_->push_back(Warning{file_, line, std::move(msg)});
  }

  std::string_view text_;
  const std::string& file_;
  const MarkerReadOptions& opt_;
  std::vector<Warning>* warnings_;
  text::LineReader lines_;
  char d_ = '\t';
  std::vector<std::string_view> f_;
  MarkerTrial t_;
  double per_metre_ = 1000.0;
  std::uint64_t declared_frames_ = 0, declared_markers_ = 0;
  std::size_t values_line_ = 0, frames_column_ = 0, markers_column_ = 0;
  std::size_t fields_ = 0;  // 2 + 3 N
  std::vector<std::size_t> partial_count_, partial_first_line_;
  std::size_t last_data_line_ = 0;
  Eigen::Matrix3d r_;
};

std::optional<ParseError> TrcParser::keys_and_values(const Line& kl, const Line& vl) {
  std::vector<std::string_view> keys, values;
  text::split(kl.text, d_, keys);
  text::drop_trailing_empty(keys);
  text::split(vl.text, d_, values);
  std::string_view rate, frames, markers, units;
  std::size_t rate_col = 0, units_col = 0;
  values_line_ = vl.number;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string_view k = text::trim(keys[i]);
    if (k.empty())
      return text::error_at(file_, kl, keys[i], fmt::format("empty key in field {} of the TRC header keys", i + 1));
    if (i >= values.size() || text::is_blank(values[i]))
      return text::error_at(file_, vl, i < values.size() ? values[i] : vl.text.substr(vl.text.size()),
                            fmt::format("no value for key {} (field {} of line {})", text::quote(k), i + 1, kl.number));
    const std::string_view v = text::trim(values[i]);
    t_.metadata[std::string(k)] = std::string(v);
    const std::size_t col = text::column_of(vl.text, values[i]);
    if (text::iequals(k, "DataRate")) rate = v, rate_col = col;
    if (text::iequals(k, "NumFrames")) frames = v, frames_column_ = col;
    if (text::iequals(k, "NumMarkers")) markers = v, markers_column_ = col;
    if (text::iequals(k, "Units")) units = v, units_col = col;
  }
  auto missing = [&](const char* key) {
    return ParseError{file_, kl.number, 1, {},
                      std::string("the TRC header has no ") + key +
                          " key: expected DataRate, NumFrames, NumMarkers and Units on this line"};
  };
  if (rate.empty()) return missing("DataRate");
  if (frames.empty()) return missing("NumFrames");
  if (markers.empty()) return missing("NumMarkers");
  if (units.empty()) return missing("Units");
  double hz = 0.0;
  if (text::parse_double(rate, hz) != text::Number::ok || !(hz > 0.0))
    return ParseError{file_, vl.number, rate_col, {},
                      "DataRate: expected a positive number of frames per second, found " + text::quote(rate)};
  t_.rate_hz = opt_.rate_hz.value_or(hz);
  if (!text::parse_u64(frames, declared_frames_))
    return ParseError{file_, vl.number, frames_column_, {},
                      "NumFrames: expected a whole number of frames, found " + text::quote(frames)};
  if (!text::parse_u64(markers, declared_markers_))
    return ParseError{file_, vl.number, markers_column_, {},
                      "NumMarkers: expected a whole number of markers, found " + text::quote(markers)};
  const auto per = units_per_metre(units);
  if (!per)
    return ParseError{file_, vl.number, units_col, {},
                      "Units: expected a length unit mm, cm or m, found " + text::quote(units)};
  per_metre_ = *per;
  t_.source_units = std::string(units);
  return std::nullopt;
}

std::optional<ParseError> TrcParser::names(const Line& line) {
  text::split(line.text, d_, f_);
  if (f_.size() < 2 || !(text::iequals(text::trim(f_[0]), "Frame#") || text::iequals(text::trim(f_[0]), "Frame")) ||
      !text::iequals(text::trim(f_[1]), "Time"))
    return text::error_at(file_, line, line.text.substr(0, 0),
                          "expected the marker-name line \"Frame#<tab>Time<tab>name...\", found " + text::quote(line.text));
  text::drop_trailing_empty(f_);
  std::unordered_map<std::string_view, std::size_t> seen;
  for (std::size_t i = 2; i < f_.size(); ++i) {
    const std::string_view name = text::trim(f_[i]);
    const bool name_column = (i - 2) % 3 == 0;
    if (name_column && name.empty())
      return text::error_at(file_, line, f_[i],
                            fmt::format("expected marker name {} in field {} (a name every third column), found an "
                                        "empty field", (i - 2) / 3 + 1, i + 1));
    if (!name_column && !name.empty())
      return text::error_at(file_, line, f_[i],
                            fmt::format("expected an empty field after a marker name (a name every third column), "
                                        "found {} in field {}", text::quote(name), i + 1));
    if (!name_column) continue;
    auto [it, inserted] = seen.emplace(name, i);
    if (!inserted)
      return text::error_at(file_, line, f_[i],
                            fmt::format("marker name {} appears twice (fields {} and {})", text::quote(name),
                                        it->second + 1, i + 1));
    t_.marker_names.emplace_back(name);
  }
  const std::size_t n = t_.marker_names.size();
  if (declared_markers_ != n)
    return ParseError{file_, values_line_, markers_column_, {},
                      fmt::format("NumMarkers is {} but line {} names {} marker{}", declared_markers_, line.number, n,
                                  n == 1 ? "" : "s")};
  fields_ = 2 + 3 * n;
  return std::nullopt;
}

std::optional<ParseError> TrcParser::data_line(const Line& line) {
  const std::size_t n = t_.marker_names.size();
  const std::size_t row = t_.frame_numbers.size();
  if (row == declared_frames_)
    return text::error_at(file_, line, line.text.substr(0, 0),
                          fmt::format("more data lines than NumFrames (line {}) declares: {} frame{} expected, this is "
                                      "data line {}",
                                      values_line_, declared_frames_, declared_frames_ == 1 ? "" : "s", row + 1));
  if (f_.size() < fields_) {
    const std::string_view end = line.text.substr(line.text.size());
    if (!line.terminated)
      return text::error_at(file_, line, end,
                            fmt::format("the last line ends after {} of its {} fields: the file is truncated", f_.size(),
                                        fields_));
    return text::error_at(file_, line, end,
                          fmt::format("expected {} fields (Frame#, Time and 3 x {} marker coordinates), found {}",
                                      fields_, n, f_.size()));
  }
  for (std::size_t i = fields_; i < f_.size(); ++i)
    if (!text::is_blank(f_[i]))
      return text::error_at(file_, line, f_[i],
                            fmt::format("more fields than the {} expected (Frame#, Time and 3 x {} marker coordinates): "
                                        "field {} is {}", fields_, n, i + 1, text::quote(f_[i])));
  std::int64_t frame = 0;
  if (!text::parse_i64(f_[0], frame))
    return text::error_at(file_, line, f_[0], "Frame#: expected a whole frame number, found " + text::quote(f_[0]));
  double time = 0.0;
  const text::Number st = text::parse_double(f_[1], time);
  if (st != text::Number::ok) return text::error_at(file_, line, f_[1], "Time: " + text::number_problem(st, f_[1]));
  t_.frame_numbers.push_back(frame);
  t_.times.push_back(time);
  for (std::size_t m = 0; m < n; ++m) {
    Eigen::Vector3d p;
    int bad = 0;
    text::Number why = text::Number::ok;
    switch (text::parse_point(&f_[2 + 3 * m], per_metre_, opt_.zero_is_gap, p, &bad, &why)) {
      case text::Point::value: t_.positions.push_back(r_ * p); break;
      case text::Point::partial_gap:
        if (partial_count_[m]++ == 0) partial_first_line_[m] = line.number;
        t_.positions.push_back(MarkerTrial::gap());
        break;
      case text::Point::gap: t_.positions.push_back(MarkerTrial::gap()); break;
      case text::Point::bad_field: {
        const std::size_t i = 2 + 3 * m + static_cast<std::size_t>(bad);
        return text::error_at(file_, line, f_[i],
                              fmt::format("marker {} {}: {} (field {})", text::quote(t_.marker_names[m]), static_cast<char>('X' + bad),
                                          text::number_problem(why, f_[i]), i + 1));
      }
    }
  }
  last_data_line_ = line.number;
  return std::nullopt;
}

Result<MarkerTrial> TrcParser::run() {
  if (auto e = text::check_text(text_, file_, "an OpenSim TRC file")) return *e;
  t_.format = "opensim-trc";
  t_.source_path = file_;
  t_.lab_axes = opt_.axes.value_or(mocap::LabAxes::y_up());
  r_ = t_.lab_axes.lab_to_model();

  Line l1, l2, l3, l4, l5;
  if (auto e = header(l1, "PathFileType")) return *e;
  d_ = l1.text.find('\t') != std::string_view::npos ? '\t' : ',';
  text::split(l1.text, d_, f_);
  if (!text::iequals(text::trim(f_[0]), "PathFileType"))
    return text::error_at(file_, l1, l1.text.substr(0, 0),
                          "expected a TRC file starting with \"PathFileType\", found " + text::quote(l1.text));
  text::drop_trailing_empty(f_);
  t_.metadata["PathFileType"] =
      f_.size() > 1 ? std::string(text::trim(l1.text.substr(static_cast<std::size_t>(f_[1].data() - l1.text.data()))))
                    : std::string();
  // A comma-delimited file pads every line with commas; keep the metadata value readable.
  if (d_ == ',') {
    std::string& v = t_.metadata["PathFileType"];
    while (!v.empty() && v.back() == ',') v.pop_back();
  }
  if (auto e = header(l2, "the header keys line (DataRate, CameraRate, NumFrames, NumMarkers, Units, ...)")) return *e;
  if (auto e = header(l3, "the header values line")) return *e;
  if (auto e = keys_and_values(l2, l3)) return *e;
  if (auto e = header(l4, "the marker-name line \"Frame#<tab>Time<tab>name...\"")) return *e;
  if (auto e = names(l4)) return *e;
  if (auto e = header(l5, "the coordinate-label line \"<tab><tab>X1<tab>Y1<tab>Z1...\"")) return *e;

  const std::size_t n = t_.marker_names.size();
  partial_count_.assign(n, 0);
  partial_first_line_.assign(n, 0);
  const std::size_t rows_cap = static_cast<std::size_t>(
      std::min<std::uint64_t>(text::count_lines(text_), declared_frames_));
  t_.frame_numbers.reserve(rows_cap);
  t_.times.reserve(rows_cap);
  t_.positions.reserve(std::min(rows_cap * n, text_.size() / 3 + n));

  // Line 5 labels the coordinates (X1 Y1 Z1…); a writer that leaves it out starts the data here.
  text::split(l5.text, d_, f_);
  std::int64_t first_frame = 0;
  if (text::parse_i64(f_[0], first_frame))
    if (auto e = data_line(l5)) return *e;

  Line line;
  while (lines_.next(line)) {
    text::split(line.text, d_, f_);
    // Blank lines, and lines of delimiters only (line 6 of a comma-padded file), separate nothing.
    bool blank = true;
    for (const auto& field : f_)
      if (!text::is_blank(field)) {
        blank = false;
        break;
      }
    if (blank) continue;
    if (auto e = data_line(line)) return *e;
  }
  const std::size_t rows = t_.frame_numbers.size();
  if (rows < declared_frames_)
    warn(std::max(last_data_line_, values_line_),
         fmt::format("NumFrames (line {}) declares {} frames but the file has {} complete data line{}; the trial "
                     "keeps those {}",
                     values_line_, declared_frames_, rows, rows == 1 ? "" : "s", rows));
  for (std::size_t m = 0; m < n; ++m)
    if (partial_count_[m] > 0)
      warn(partial_first_line_[m],
           fmt::format("marker {}: {} frame{} with only some of X, Y, Z present were read as gaps (first here)",
                       text::quote(t_.marker_names[m]), partial_count_[m], partial_count_[m] == 1 ? "" : "s"));
  return std::move(t_);
}

int default_decimals(TrcUnits u) {
  switch (u) {
    case TrcUnits::mm: return 4;
    case TrcUnits::cm: return 5;
    case TrcUnits::m: return 7;
  }
  return 7;
}

double per_metre(TrcUnits u) {
  switch (u) {
    case TrcUnits::mm: return 1000.0;
    case TrcUnits::cm: return 100.0;
    case TrcUnits::m: return 1.0;
  }
  return 1.0;
}

const char* unit_name(TrcUnits u) {
  switch (u) {
    case TrcUnits::mm: return "mm";
    case TrcUnits::cm: return "cm";
    case TrcUnits::m: return "m";
  }
  return "m";
}

}  // namespace

Result<MarkerTrial> parse_trc(std::string_view text, const std::string& file, const MarkerReadOptions& options,
                              std::vector<Warning>* warnings) {
  if (options.rate_hz && !(std::isfinite(*options.rate_hz) && *options.rate_hz > 0.0))
    throw std::invalid_argument("MarkerReadOptions::rate_hz must be finite and > 0");
  TrcParser p(text, file, options, warnings);
  return p.run();
}

Result<MarkerTrial> read_trc(const std::string& path, const MarkerReadOptions& options, std::vector<Warning>* warnings) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  return parse_trc(*bytes, path, options, warnings);
}

std::optional<std::string> trc_unwritable_reason(const MarkerTrial& t, const TrcWriteOptions& o) {
  const std::size_t frames = t.frame_count(), n = t.marker_count();
  const int decimals = o.decimals.value_or(default_decimals(o.units));
  if (decimals < 0 || decimals > 12) return fmt::format("decimals must be 0-12, got {}", decimals);
  if (!(std::isfinite(t.rate_hz) && t.rate_hz > 0.0))
    return fmt::format("the trial's rate must be a positive number of Hz, got {}", t.rate_hz);
  if (t.positions.size() != frames * n)
    return fmt::format("the trial holds {} positions for {} frames x {} markers", t.positions.size(), frames, n);
  if (t.times.size() != frames) return fmt::format("the trial holds {} times for {} frames", t.times.size(), frames);
  if (o.file_name.find_first_of("\t\r\n") != std::string::npos)
    return "the file name " + text::quote(o.file_name) + " holds a tab or line break";
  std::unordered_map<std::string_view, std::size_t> seen;
  for (std::size_t m = 0; m < n; ++m) {
    const std::string& name = t.marker_names[m];
    if (name.empty() || name.find_first_of("\t\r\n") != std::string::npos)
      return fmt::format("marker {} has name {}, which TRC cannot hold (empty, or a tab or line break)", m + 1,
                         text::quote(name));
    if (text::trim(name) != name)
      return fmt::format("marker name {} begins or ends with a space, which TRC readers drop", text::quote(name));
    if (!seen.emplace(name, m).second) return fmt::format("marker name {} appears twice", text::quote(name));
  }
  for (std::size_t f = 0; f < frames; ++f)
    if (!std::isfinite(t.times[f])) return fmt::format("the time of frame {} is not finite", f + 1);
  // A coordinate read in metres can overflow in millimetres (found by trc_fuzz: 1e306 m).
  const double scale = per_metre(o.units);
  const Eigen::Matrix3d to_lab = o.axes.value_or(t.lab_axes).lab_to_model().transpose();
  for (std::size_t i = 0; i < t.positions.size(); ++i)
    if (t.positions[i].allFinite() && !(to_lab * t.positions[i] * scale).allFinite())
      return fmt::format("marker {} of frame {} is too far from the origin to write in {}", i % n + 1, i / n + 1,
                         unit_name(o.units));
  return std::nullopt;
}

std::string format_trc(const MarkerTrial& t, const TrcWriteOptions& o) {
  if (auto why = trc_unwritable_reason(t, o)) throw std::invalid_argument("cannot write the trial as TRC: " + *why);
  const std::size_t frames = t.frame_count(), n = t.marker_count();
  const int decimals = o.decimals.value_or(default_decimals(o.units));
  const double scale = per_metre(o.units);
  const double half = 0.5 * std::pow(10.0, -decimals);
  const std::string_view eol = o.crlf ? "\r\n" : "\n";
  const Eigen::Matrix3d to_lab = o.axes.value_or(t.lab_axes).lab_to_model().transpose();
  fmt::memory_buffer out;
  auto put = [&](std::string_view s) { out.append(s.data(), s.data() + s.size()); };
  auto it = std::back_inserter(out);
  fmt::format_to(it, "PathFileType\t4\t(X/Y/Z)\t{}", o.file_name);
  put(eol);
  put("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames");
  put(eol);
  fmt::format_to(it, "{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}", t.rate_hz, t.rate_hz, frames, n, unit_name(o.units), t.rate_hz,
                 frames > 0 ? t.frame_numbers.front() : 1, frames);
  put(eol);
  put("Frame#\tTime");
  for (std::size_t m = 0; m < n; ++m) {
    put("\t");
    put(t.marker_names[m]);
    put("\t\t");
  }
  put(eol);
  put("\t");
  for (std::size_t m = 0; m < n; ++m) fmt::format_to(it, "\tX{0}\tY{0}\tZ{0}", m + 1);
  put(eol);
  put(eol);
  for (std::size_t f = 0; f < frames; ++f) {
    fmt::format_to(it, "{}\t{}", t.frame_numbers[f], t.times[f]);
    for (std::size_t m = 0; m < n; ++m) {
      const Eigen::Vector3d& p = t.at(f, m);
      if (!p.allFinite()) {
        put("\t\t\t");
        continue;
      }
      const Eigen::Vector3d lab = to_lab * p * scale;
      for (int k = 0; k < 3; ++k) {
        const double v = std::abs(lab[k]) < half ? 0.0 : lab[k];
        fmt::format_to(it, "\t{:.{}f}", v, decimals);
      }
    }
    put(eol);
  }
  return fmt::to_string(out);
}

Result<void> write_trc(const std::string& path, const MarkerTrial& trial, const TrcWriteOptions& options,
                                     const std::vector<std::string>& inputs) {
  TrcWriteOptions o = options;
  if (o.file_name.empty()) o.file_name = std::filesystem::path(path).filename().string();
  if (auto why = trc_unwritable_reason(trial, o)) return ParseError{{}, 0, 0, {}, "cannot write " + path + ": " + *why};
  return write_file_atomic(path, format_trc(trial, o), inputs);
}

}  // namespace rameno::io
