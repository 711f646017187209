#include "rameno/io/qualisys_tsv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "text_scan.hpp"

namespace rameno::io {

namespace {

using mocap::MarkerTrial;
using text::Line;

/// A header key's value as found in the file, for later checks that must name its place.
struct KeyRef {
  std::string_view value;  // trimmed first field after the key
  std::size_t line = 0;    // 0 = absent
  std::size_t column = 0;
  [[nodiscard]] bool present() const { return line > 0; }
};

/// QTM header keys are upper-case words (NO_OF_FRAMES, MARKER_NAMES…); "NAN" and "INF" are numbers.
bool is_header_key(std::string_view s) {
  if (s.empty() || s.front() < 'A' || s.front() > 'Z') return false;
  for (const char c : s)
    if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return s != "NAN" && s != "INF" && s != "INFINITY";
}

/// Which field of a data line holds what.
struct Layout {
  std::size_t fields = 0;              // fields a data line must have
  std::optional<std::size_t> frame;    // Frame column
  std::optional<std::size_t> time;     // Time column
  std::vector<std::size_t> coord;      // 3 per marker: X, Y, Z field indices
  bool from_column_header = false;

  [[nodiscard]] std::string describe(std::size_t markers) const {
    if (from_column_header) return fmt::format("the {} columns of the column header", fields);
    if (frame) return fmt::format("Frame, Time and 3 x {} marker coordinates", markers);
    return fmt::format("3 x {} marker coordinates", markers);
  }
};

class TsvParser {
 public:
  TsvParser(std::string_view text, const std::string& file, const MarkerReadOptions& opt, std::vector<Warning>* w)
      : text_(text), file_(file), opt_(opt), warnings_(w), lines_(text) {}

  Result<MarkerTrial> run();

 private:
  std::optional<ParseError> header_line(const Line& line);
  std::optional<ParseError> check_header(bool have_data_line, const Line& line);
  std::optional<ParseError> column_header(const Line& line);
  void bare_layout();
  std::optional<ParseError> data_line(const Line& line);
  std::optional<ParseError> finish();
  void warn(std::size_t line, std::string msg) {
    if (warnings_) warnings_->push_back(Warning{file_, line, std::move(msg)});
  }
  void add_metadata(std::string_view key, std::string_view value) {
    auto [it, inserted] = t_.metadata.try_emplace(std::string(key), std::string(value));
    if (!inserted) {
      it->second += '\n';
      it->second += value;
    }
  }

  std::string_view text_;
  const std::string& file_;
  const MarkerReadOptions& opt_;
  std::vector<Warning>* warnings_;
  text::LineReader lines_;
  std::vector<std::string_view> f_;

  MarkerTrial t_;
  bool any_key_ = false;
  KeyRef no_frames_, no_markers_, frequency_, data_included_;
  std::size_t names_line_ = 0;
  std::size_t types_line_ = 0, types_count_ = 0;
  std::uint64_t declared_frames_ = 0;
  bool frames_declared_ = false;
  bool rate_from_time_ = false;
  Layout layout_;
  std::size_t column_header_line_ = 0;
  std::vector<std::string> ignored_columns_;
  std::vector<std::size_t> partial_count_, partial_first_line_;
  std::size_t last_data_line_ = 0;
  Eigen::Matrix3d r_;
};

std::optional<ParseError> TsvParser::header_line(const Line& line) {
  any_key_ = true;
  const std::string_view key = text::trim(f_[0]);
  const std::string_view rest =
      text::trim(f_.size() > 1 ? line.text.substr(static_cast<std::size_t>(f_[1].data() - line.text.data()))
                               : std::string_view());
  auto ref = [&]() {
    KeyRef r;
    r.line = line.number;
    if (f_.size() > 1) {
      r.value = text::trim(f_[1]);
      r.column = text::column_of(line.text, f_[1]);
    } else {
      r.column = line.text.size() + 1;
    }
    return r;
  };
  if (key == "MARKER_NAMES") {
    if (names_line_)
      return text::error_at(file_, line, f_[0],
                            fmt::format("MARKER_NAMES given a second time (first on line {})", names_line_));
    names_line_ = line.number;
    text::drop_trailing_empty(f_);
    if (f_.size() < 2 || text::is_blank(f_[1]))
      return text::error_at(file_, line, line.text.substr(line.text.size()),
                            "MARKER_NAMES lists no marker: expected tab-separated marker names after the key");
    std::unordered_map<std::string_view, std::size_t> seen;
    for (std::size_t i = 1; i < f_.size(); ++i) {
      const std::string_view name = text::trim(f_[i]);
      if (name.empty())
        return text::error_at(file_, line, f_[i],
                              fmt::format("empty marker name in field {} of MARKER_NAMES (two tabs in a row?)", i + 1));
      auto [it, inserted] = seen.emplace(name, i);
      if (!inserted)
        return text::error_at(file_, line, f_[i],
                              fmt::format("marker name {} appears twice in MARKER_NAMES (fields {} and {})",
                                          text::quote(name), it->second + 1, i + 1));
      t_.marker_names.emplace_back(name);
    }
    return std::nullopt;
  }
  if (key == "TRAJECTORY_TYPES") {
    text::drop_trailing_empty(f_);
    types_line_ = line.number;
    types_count_ = f_.size() - 1;
  }
  if (key == "NO_OF_FRAMES") no_frames_ = ref();
  if (key == "NO_OF_MARKERS") no_markers_ = ref();
  if (key == "FREQUENCY") frequency_ = ref();
  if (key == "DATA_INCLUDED") data_included_ = ref();
  add_metadata(key, rest);
  return std::nullopt;
}

std::optional<ParseError> TsvParser::check_header(bool have_data_line, const Line& line) {
  if (!names_line_) {
    if (!have_data_line)
      return ParseError{file_, std::max<std::size_t>(lines_.line_number(), 1), 1, {},
                        "the header ends before MARKER_NAMES (file truncated?): expected a MARKER_NAMES line "
                        "listing the markers"};
    if (!any_key_)
      return text::error_at(file_, line, line.text.substr(0, 0),
                            "expected a QTM TSV header line KEY<TAB>value (NO_OF_FRAMES, ..., MARKER_NAMES), found " +
                                text::quote(line.text) + "; export the TSV with its header included");
    return text::error_at(file_, line, line.text.substr(0, 0),
                          "expected MARKER_NAMES before the data: this line is neither a KEY<TAB>value header line "
                          "nor preceded by MARKER_NAMES, found " + text::quote(line.text));
  }
  const std::size_t n = t_.marker_names.size();
  auto key_error = [&](const KeyRef& k, std::string msg) {
    return ParseError{file_, k.line, k.column, {}, std::move(msg)};
  };
  if (no_markers_.present()) {
    std::uint64_t declared = 0;
    if (!text::parse_u64(no_markers_.value, declared))
      return key_error(no_markers_, "NO_OF_MARKERS: expected a whole number of markers, found " +
                                        text::quote(no_markers_.value));
    if (declared != n)
      return key_error(no_markers_, fmt::format("NO_OF_MARKERS is {} but MARKER_NAMES (line {}) lists {} marker{}",
                                                declared, names_line_, n, n == 1 ? "" : "s"));
  }
  if (no_frames_.present()) {
    if (!text::parse_u64(no_frames_.value, declared_frames_))
      return key_error(no_frames_, "NO_OF_FRAMES: expected a whole number of frames, found " +
                                       text::quote(no_frames_.value));
    frames_declared_ = true;
  }
  if (data_included_.present() && data_included_.value != "3D")
    return key_error(data_included_, "DATA_INCLUDED is " + text::quote(data_included_.value) +
                                         ": expected 3D (rameno reads 3D marker exports, not 2D or 6DOF data)");
  if (opt_.rate_hz) {
    t_.rate_hz = *opt_.rate_hz;
  } else if (frequency_.present()) {
    double hz = 0.0;
    const text::Number st = text::parse_double(frequency_.value, hz);
    if (frequency_.value == "EXT") {
      rate_from_time_ = true;  // external timebase (edge triggered): the Time column tells
    } else if (st != text::Number::ok || !(hz > 0.0)) {
      return key_error(frequency_, "FREQUENCY: expected a positive number of frames per second, found " +
                                       text::quote(frequency_.value));
    } else {
      t_.rate_hz = hz;
    }
  } else {
    rate_from_time_ = true;
  }
  return std::nullopt;
}

std::optional<ParseError> TsvParser::column_header(const Line& line) {
  column_header_line_ = line.number;
  layout_ = Layout{};
  layout_.from_column_header = true;
  text::drop_trailing_empty(f_);
  const std::size_t n = t_.marker_names.size();
  layout_.coord.assign(3 * n, static_cast<std::size_t>(-1));
  std::unordered_map<std::string_view, std::size_t> index;
  for (std::size_t m = 0; m < n; ++m) index.emplace(t_.marker_names[m], m);
  auto twice = [&](std::size_t i) {
    return text::error_at(file_, line, f_[i], "column " + text::quote(text::trim(f_[i])) + " appears twice in the column header");
  };
  for (std::size_t i = 0; i < f_.size(); ++i) {
    const std::string_view c = text::trim(f_[i]);
    if (c == "Frame") {
      if (layout_.frame) return twice(i);
      layout_.frame = i;
      continue;
    }
    if (c == "Time") {
      if (layout_.time) return twice(i);
      layout_.time = i;
      continue;
    }
    if (c.size() >= 3 && c[c.size() - 2] == ' ' && (c.back() == 'X' || c.back() == 'Y' || c.back() == 'Z')) {
      const std::string_view name = text::trim(c.substr(0, c.size() - 2));
      const auto it = index.find(name);
      if (it == index.end())
        return text::error_at(file_, line, f_[i],
                              "column " + text::quote(c) + " names a marker that is not in MARKER_NAMES (line " +
                                  std::to_string(names_line_) + ")");
      std::size_t& slot = layout_.coord[3 * it->second + static_cast<std::size_t>(c.back() - 'X')];
      if (slot != static_cast<std::size_t>(-1)) return twice(i);
      slot = i;
      continue;
    }
    ignored_columns_.emplace_back(c.empty() ? fmt::format("(unnamed column {})", i + 1) : std::string(c));
  }
  for (std::size_t m = 0; m < n; ++m)
    for (std::size_t k = 0; k < 3; ++k)
      if (layout_.coord[3 * m + k] == static_cast<std::size_t>(-1))
        return text::error_at(file_, line, line.text.substr(0, 0),
                              fmt::format("the column header has no column \"{} {}\" for marker {}",
                                          t_.marker_names[m], static_cast<char>('X' + k), text::quote(t_.marker_names[m])));
  layout_.fields = f_.size();
  return std::nullopt;
}

void TsvParser::bare_layout() {
  const std::size_t n = t_.marker_names.size();
  layout_ = Layout{};
  layout_.coord.resize(3 * n);
  std::size_t offset = 0;
  const bool trailing_empty = f_.size() == 3 * n + 3 && text::is_blank(f_.back());
  std::int64_t frame = 0;
  double time = 0.0;
  if ((f_.size() == 3 * n + 2 || trailing_empty) && text::parse_i64(f_[0], frame) &&
      text::parse_double(f_[1], time) == text::Number::ok) {
    layout_.frame = 0;
    layout_.time = 1;
    offset = 2;
  }
  for (std::size_t i = 0; i < 3 * n; ++i) layout_.coord[i] = offset + i;
  layout_.fields = offset + 3 * n;
}

std::optional<ParseError> TsvParser::data_line(const Line& line) {
  const std::size_t n = t_.marker_names.size();
  const std::size_t row = t_.frame_numbers.size();
  if (frames_declared_ && row == declared_frames_)
    return text::error_at(file_, line, line.text.substr(0, 0),
                          fmt::format("more data lines than NO_OF_FRAMES (line {}) declares: {} frame{} expected, "
                                      "this is data line {}",
                                      no_frames_.line, declared_frames_, declared_frames_ == 1 ? "" : "s", row + 1));
  if (f_.size() < layout_.fields) {
    const std::string_view end = line.text.substr(line.text.size());
    if (!line.terminated)
      return text::error_at(file_, line, end,
                            fmt::format("the last line ends after {} of its {} fields: the file is truncated",
                                        f_.size(), layout_.fields));
    return text::error_at(file_, line, end,
                          fmt::format("expected {} fields ({}), found {}", layout_.fields, layout_.describe(n), f_.size()));
  }
  for (std::size_t i = layout_.fields; i < f_.size(); ++i)
    if (!text::is_blank(f_[i]))
      return text::error_at(file_, line, f_[i],
                            fmt::format("more fields than the {} expected ({}): field {} is {}", layout_.fields,
                                        layout_.describe(n), i + 1, text::quote(f_[i])));
  std::int64_t frame = static_cast<std::int64_t>(row) + 1;
  if (layout_.frame && !text::parse_i64(f_[*layout_.frame], frame))
    return text::error_at(file_, line, f_[*layout_.frame],
                          "Frame: expected a whole frame number, found " + text::quote(f_[*layout_.frame]));
  double time = 0.0;
  if (layout_.time) {
    const text::Number st = text::parse_double(f_[*layout_.time], time);
    if (st != text::Number::ok)
      return text::error_at(file_, line, f_[*layout_.time], "Time: " + text::number_problem(st, f_[*layout_.time]));
  }
  t_.frame_numbers.push_back(frame);
  t_.times.push_back(time);
  std::array<std::string_view, 3> xyz;
  for (std::size_t m = 0; m < n; ++m) {
    for (std::size_t k = 0; k < 3; ++k) xyz[k] = f_[layout_.coord[3 * m + k]];
    Eigen::Vector3d p;
    int bad = 0;
    text::Number why = text::Number::ok;
    switch (text::parse_point(xyz.data(), 1000.0, opt_.zero_is_gap, p, &bad, &why)) {
      case text::Point::value: t_.positions.push_back(r_ * p); break;
      case text::Point::partial_gap:
        if (partial_count_[m]++ == 0) partial_first_line_[m] = line.number;
        t_.positions.push_back(MarkerTrial::gap());
        break;
      case text::Point::gap: t_.positions.push_back(MarkerTrial::gap()); break;
      case text::Point::bad_field: {
        const auto k = static_cast<std::size_t>(bad);
        const std::string_view field = xyz[k];
        return text::error_at(file_, line, field,
                              fmt::format("marker {} {}: {}", text::quote(t_.marker_names[m]), static_cast<char>('X' + bad),
                                          text::number_problem(why, field)) +
                                  fmt::format(" (field {})", layout_.coord[3 * m + k] + 1));
      }
    }
  }
  last_data_line_ = line.number;
  return std::nullopt;
}

std::optional<ParseError> TsvParser::finish() {
  const std::size_t rows = t_.frame_numbers.size();
  const std::size_t n = t_.marker_names.size();
  if (frames_declared_ && rows < declared_frames_)
    warn(std::max(last_data_line_, names_line_),
         fmt::format("NO_OF_FRAMES (line {}) declares {} frames but the file has {} complete data line{}; "
                     "the trial keeps those {}",
                     no_frames_.line, declared_frames_, rows, rows == 1 ? "" : "s", rows));
  if (types_line_ && types_count_ != n)
    warn(types_line_, fmt::format("TRAJECTORY_TYPES lists {} types for {} markers", types_count_, n));
  if (!ignored_columns_.empty()) {
    std::string list;
    constexpr std::size_t kShown = 10;
    for (std::size_t i = 0; i < ignored_columns_.size() && i < kShown; ++i)
      list += (i == 0 ? "" : ", ") + text::quote(ignored_columns_[i]);
    if (ignored_columns_.size() > kShown) list += fmt::format(" and {} more", ignored_columns_.size() - kShown);
    warn(column_header_line_, "columns skipped (not Frame, Time or marker X/Y/Z): " + list);
  }
  for (std::size_t m = 0; m < n; ++m)
    if (partial_count_[m] > 0)
      warn(partial_first_line_[m],
           fmt::format("marker {}: {} frame{} with only some of X, Y, Z present were read as gaps (first here)",
                       text::quote(t_.marker_names[m]), partial_count_[m], partial_count_[m] == 1 ? "" : "s"));
  if (rate_from_time_) {
    const bool usable = layout_.time && rows >= 2 && t_.times.back() > t_.times.front();
    if (!usable) {
      const std::string why = frequency_.present() ? "FREQUENCY is EXT (external timebase)"
                                                   : "the header has no FREQUENCY";
      const std::size_t at = frequency_.present() ? frequency_.line : names_line_;
      return ParseError{file_, at, frequency_.present() ? frequency_.column : 1, {},
                        why + " and the sampling rate cannot be derived from a Time column (absent or fewer than two "
                              "increasing times): give the rate explicitly"};
    }
    t_.rate_hz = static_cast<double>(rows - 1) / (t_.times.back() - t_.times.front());
  }
  if (!layout_.time)
    for (std::size_t f = 0; f < rows; ++f) t_.times[f] = static_cast<double>(f) / t_.rate_hz;
  return std::nullopt;
}

Result<MarkerTrial> TsvParser::run() {
  if (auto e = text::check_text(text_, file_, "a Qualisys TSV export")) return *e;
  t_.format = "qualisys-tsv";
  t_.source_path = file_;
  t_.source_units = "mm";
  t_.lab_axes = opt_.axes.value_or(mocap::LabAxes::z_up());
  r_ = t_.lab_axes.lab_to_model();

  Line line;
  bool have_line = false;
  while (lines_.next(line)) {
    if (text::is_blank(line.text)) continue;
    text::split(line.text, '\t', f_);
    if (is_header_key(text::trim(f_[0]))) {
      if (auto e = header_line(line)) return *e;
      continue;
    }
    have_line = true;
    break;
  }
  if (auto e = check_header(have_line, line)) return *e;

  const std::size_t n = t_.marker_names.size();
  partial_count_.assign(n, 0);
  partial_first_line_.assign(n, 0);
  // Reserve what the file can hold, never what an untrusted header claims.
  std::size_t rows_cap = text::count_lines(text_);
  if (frames_declared_) rows_cap = static_cast<std::size_t>(std::min<std::uint64_t>(rows_cap, declared_frames_));
  t_.frame_numbers.reserve(rows_cap);
  t_.times.reserve(rows_cap);
  t_.positions.reserve(std::min(rows_cap * n, text_.size() / 3 + n));

  if (have_line) {
    bool layout_known = false;
    if (text::trim(f_[0]) == "Frame") {
      if (auto e = column_header(line)) return *e;
      layout_known = true;
      have_line = false;
    }
    while (have_line || lines_.next(line)) {
      if (!have_line) {
        if (text::is_blank(line.text)) continue;
        text::split(line.text, '\t', f_);
      }
      have_line = false;
      if (!layout_known) {
        bare_layout();
        layout_known = true;
      }
      if (auto e = data_line(line)) return *e;
    }
  }
  if (auto e = finish()) return *e;
  return std::move(t_);
}

// ---- writer -------------------------------------------------------------------------------------

std::string_view line_end(const TsvWriteOptions& o) { return o.crlf ? "\r\n" : "\n"; }

bool name_is_writable(const std::string& s) {
  return !s.empty() && s.find_first_of("\t\r\n") == std::string::npos;
}

std::string meta_or(const MarkerTrial& t, const char* key, const char* fallback) {
  const auto it = t.metadata.find(key);
  if (it == t.metadata.end() || text::is_blank(it->second) || it->second.find_first_of("\r\n") != std::string::npos)
    return fallback;
  return it->second;
}

/// Appends `v` with `decimals` digits, printing a value that rounds to zero as an unsigned zero.
void append_fixed(fmt::memory_buffer& out, double v, int decimals, double half_ulp) {
  if (std::abs(v) < half_ulp) v = 0.0;
  fmt::format_to(std::back_inserter(out), "{:.{}f}", v, decimals);
}

}  // namespace

Result<MarkerTrial> parse_qualisys_tsv(std::string_view text, const std::string& file, const MarkerReadOptions& options,
                                       std::vector<Warning>* warnings) {
  if (options.rate_hz && !(std::isfinite(*options.rate_hz) && *options.rate_hz > 0.0))
    throw std::invalid_argument("MarkerReadOptions::rate_hz must be finite and > 0");
  TsvParser p(text, file, options, warnings);
  return p.run();
}

Result<MarkerTrial> read_qualisys_tsv(const std::string& path, const MarkerReadOptions& options,
                                      std::vector<Warning>* warnings) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  return parse_qualisys_tsv(*bytes, path, options, warnings);
}

std::optional<std::string> tsv_unwritable_reason(const MarkerTrial& t, const TsvWriteOptions& o) {
  const std::size_t frames = t.frame_count(), n = t.marker_count();
  if (o.decimals < 0 || o.decimals > 9) return fmt::format("decimals must be 0-9, got {}", o.decimals);
  if (!(std::isfinite(t.rate_hz) && t.rate_hz > 0.0))
    return fmt::format("the trial's rate must be a positive number of Hz, got {}", t.rate_hz);
  if (n == 0) return std::string("the trial has no markers; a TSV export lists at least one in MARKER_NAMES");
  if (t.positions.size() != frames * n)
    return fmt::format("the trial holds {} positions for {} frames x {} markers", t.positions.size(), frames, n);
  if (t.times.size() != frames) return fmt::format("the trial holds {} times for {} frames", t.times.size(), frames);
  if (!t.filled.empty() && t.filled.size() != t.positions.size())
    return fmt::format("the trial's filled flags ({}) do not match its positions ({})", t.filled.size(), t.positions.size());
  std::unordered_map<std::string_view, std::size_t> seen;
  for (std::size_t m = 0; m < n; ++m) {
    if (!name_is_writable(t.marker_names[m]))
      return fmt::format("marker {} has name {}, which TSV cannot hold (empty, or a tab or line break)", m + 1,
                         text::quote(t.marker_names[m]));
    if (text::trim(t.marker_names[m]) != t.marker_names[m])
      return fmt::format("marker name {} begins or ends with a space, which TSV readers drop", text::quote(t.marker_names[m]));
    if (!seen.emplace(t.marker_names[m], m).second)
      return fmt::format("marker name {} appears twice", text::quote(t.marker_names[m]));
  }
  return std::nullopt;
}

std::string format_qualisys_tsv(const MarkerTrial& t, const TsvWriteOptions& o) {
  if (auto why = tsv_unwritable_reason(t, o)) throw std::invalid_argument("cannot write the trial as TSV: " + *why);
  const std::size_t frames = t.frame_count(), n = t.marker_count();
  const std::string_view eol = line_end(o);
  const Eigen::Matrix3d to_lab = o.axes.value_or(t.lab_axes).lab_to_model().transpose();
  fmt::memory_buffer out;
  auto put = [&](std::string_view s) { out.append(s.data(), s.data() + s.size()); };
  auto key = [&](std::string_view k, std::string_view v) {
    put(k);
    put("\t");
    put(v);
    put(eol);
  };
  key("NO_OF_FRAMES", std::to_string(frames));
  key("NO_OF_CAMERAS", meta_or(t, "NO_OF_CAMERAS", "0"));
  key("NO_OF_MARKERS", std::to_string(n));
  key("FREQUENCY", fmt::format("{}", t.rate_hz));
  key("NO_OF_ANALOG", "0");
  key("ANALOG_FREQUENCY", "0");
  key("DESCRIPTION", meta_or(t, "DESCRIPTION", "--"));
  key("TIME_STAMP", meta_or(t, "TIME_STAMP", "--"));
  key("DATA_INCLUDED", "3D");
  put("MARKER_NAMES");
  for (const auto& name : t.marker_names) {
    put("\t");
    put(name);
  }
  put(eol);
  const bool frame_time = o.layout == TsvLayout::qtm_frame_time;
  if (frame_time) {
    put("TRAJECTORY_TYPES");
    for (std::size_t m = 0; m < n; ++m) {
      std::size_t filled = 0, present = 0;
      for (std::size_t f = 0; f < frames; ++f) {
        if (t.is_gap(f, m)) continue;
        ++present;
        if (!t.filled.empty() && t.filled[f * n + m]) ++filled;
      }
      put(filled == 0 ? "\tMeasured" : filled == present ? "\tGap-filled" : "\tMixed");
    }
    put(eol);
    put("Frame\tTime");
    for (const auto& name : t.marker_names)
      for (const char* axis : {" X", " Y", " Z"}) {
        put("\t");
        put(name);
        put(axis);
      }
    put(eol);
  }
  const double half = 0.5 * std::pow(10.0, -o.decimals);
  for (std::size_t f = 0; f < frames; ++f) {
    if (frame_time) fmt::format_to(std::back_inserter(out), "{}\t{}", t.frame_numbers[f], t.times[f]);
    for (std::size_t m = 0; m < n; ++m) {
      const bool first = !frame_time && m == 0;
      const Eigen::Vector3d& p = t.at(f, m);
      if (!p.allFinite() && o.gaps == TsvGapStyle::empty) {
        put(first ? "\t\t" : "\t\t\t");
        continue;
      }
      const Eigen::Vector3d lab_mm = p.allFinite() ? Eigen::Vector3d(to_lab * p * 1000.0) : Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) {
        if (!(first && k == 0)) put("\t");
        append_fixed(out, lab_mm[k], o.decimals, half);
      }
    }
    put(eol);
  }
  return fmt::to_string(out);
}

Result<void> write_qualisys_tsv(const std::string& path, const MarkerTrial& trial,
                                              const TsvWriteOptions& options, const std::vector<std::string>& inputs) {
  if (auto why = tsv_unwritable_reason(trial, options)) return ParseError{{}, 0, 0, {}, "cannot write " + path + ": " + *why};
  return write_file_atomic(path, format_qualisys_tsv(trial, options), inputs);
}

}  // namespace rameno::io
