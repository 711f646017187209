#include "rameno/io/c3d.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <utility>

namespace rameno::io {
namespace {

constexpr std::uint64_t kBlock = 512;
// The parameter section's length is counted in one byte of 512-byte blocks (C3D User Guide,
// "Parameter header"), so no record can lie further than this from the section's start.
constexpr std::uint64_t kMaxParameterBytes = 255 * kBlock;
constexpr std::uint8_t kFormatKey = 0x50;        // header byte 2: "3D points with analog samples"
constexpr std::uint16_t kEventLabelKey = 12345;  // header word 150: 4-character event labels present
constexpr std::size_t kMaxHeaderEvents = 18;

// Header word n (1-based, 16-bit words) starts at byte 2(n-1).
constexpr std::uint64_t word_offset(int n) { return 2 * static_cast<std::uint64_t>(n - 1); }

/// A fatal problem at a byte offset; thrown inside the parser only and turned into a ParseError
/// before parse_c3d returns, so no exception leaves the reader.
struct Failure {
  std::uint64_t offset;
  std::string message;
};

/// Bounds-checked reads in the file's processor format.
class Reader {
 public:
  explicit Reader(std::string_view data) : d_(data) {}

  void set_processor(C3dProcessor p) { proc_ = p; }
  [[nodiscard]] C3dProcessor processor() const { return proc_; }
  [[nodiscard]] std::uint64_t size() const { return d_.size(); }
  [[nodiscard]] bool has(std::uint64_t off, std::uint64_t n) const { return off <= d_.size() && n <= d_.size() - off; }

  void need(std::uint64_t off, std::uint64_t n, const char* what) const {
    if (!has(off, n))
      throw Failure{std::min<std::uint64_t>(off, d_.size()),
                    fmt::format("{} needs {} byte(s) at byte {}, but the file is {} bytes long (truncated?)", what, n,
                                off, d_.size())};
  }

  [[nodiscard]] std::uint8_t u8(std::uint64_t off) const { return static_cast<std::uint8_t>(d_[off]); }
  [[nodiscard]] std::int8_t i8(std::uint64_t off) const { return static_cast<std::int8_t>(u8(off)); }

  /// Unchecked: callers check the range first with need()/has().
  [[nodiscard]] std::uint16_t u16(std::uint64_t off) const {
    const std::uint16_t a = u8(off), b = u8(off + 1);
    return proc_ == C3dProcessor::mips ? static_cast<std::uint16_t>(a << 8 | b) : static_cast<std::uint16_t>(b << 8 | a);
  }
  [[nodiscard]] std::int16_t i16(std::uint64_t off) const { return static_cast<std::int16_t>(u16(off)); }

  /// A 32-bit real: IEEE-754 little-endian (Intel), big-endian (MIPS) or VAX F_floating (DEC).
  [[nodiscard]] double real(std::uint64_t off) const {
    const std::uint32_t b0 = u8(off), b1 = u8(off + 1), b2 = u8(off + 2), b3 = u8(off + 3);
    switch (proc_) {
      case C3dProcessor::intel: return std::bit_cast<float>(b3 << 24 | b2 << 16 | b1 << 8 | b0);
      case C3dProcessor::mips: return std::bit_cast<float>(b0 << 24 | b1 << 16 | b2 << 8 | b3);
      case C3dProcessor::dec: break;
    }
    // VAX F_floating: two little-endian 16-bit words, the first holding sign (bit 15), an 8-bit
    // exponent with bias 128 (bits 14-7) and the top 7 fraction bits; the second the low 16
    // fraction bits. Value = (-1)^s * 0.1f (binary, hidden leading 1 after the point) * 2^(e-128).
    // Exponent 0 is zero (sign 0) or the reserved operand (sign 1, no value: NaN here).
    const std::uint32_t w1 = b1 << 8 | b0, w2 = b3 << 8 | b2;
    const int sign = static_cast<int>(w1 >> 15);
    const int exponent = static_cast<int>((w1 >> 7) & 0xFF);
    if (exponent == 0) return sign ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    const std::uint32_t mantissa = 0x800000u | (w1 & 0x7F) << 16 | w2;  // 24 bits with the hidden one
    const double v = std::ldexp(static_cast<double>(mantissa), exponent - 128 - 24);
    return sign ? -v : v;
  }

  [[nodiscard]] std::string_view chars(std::uint64_t off, std::uint64_t n) const {
    return d_.substr(static_cast<std::size_t>(off), static_cast<std::size_t>(n));
  }

 private:
  std::string_view d_;
  C3dProcessor proc_ = C3dProcessor::intel;
};

std::string upper(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return r;
}

std::string trim(std::string_view s) {
  auto blank = [](char c) { return c == ' ' || c == '\0' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return std::string(s);
}

struct Parameter {
  int group_id = 0;  // positive: the group whose id is -group_id
  std::string name;  // upper case
  int type = 0;      // -1 char, 1 byte, 2 int16, 4 real
  std::vector<std::uint64_t> dims;
  std::uint64_t count = 0;  // elements (product of dims; 1 for a scalar)
  std::uint64_t data_offset = 0;
  std::uint64_t record_offset = 0;
};

class ParameterSection {
 public:
  std::map<int, std::string> groups;  // id (positive) -> name
  std::vector<Parameter> params;

  [[nodiscard]] const Parameter* find(std::string_view group, std::string_view name) const {
    const std::string g = upper(group), n = upper(name);
    for (const auto& p : params) {
      if (p.name != n) continue;
      const auto it = groups.find(p.group_id);
      if (it != groups.end() && it->second == g) return &p;
    }
    return nullptr;
  }
  [[nodiscard]] std::string group_name(const Parameter& p) const {
    const auto it = groups.find(p.group_id);
    return it == groups.end() ? fmt::format("GROUP{}", p.group_id) : it->second;
  }
};

/// Walks the group/parameter records from the parameter header. Each record's "next" offset must
/// point forward, which bounds the walk (no cycles) by the section's maximum size.
ParameterSection read_parameters(const Reader& r, std::uint64_t section, std::vector<std::string>& notes) {
  ParameterSection ps;
  const std::uint64_t stated_end = section + std::max<std::uint64_t>(1, r.u8(section + 2)) * kBlock;
  const std::uint64_t limit = std::min<std::uint64_t>(r.size(), section + kMaxParameterBytes);
  std::uint64_t pos = section + 4;
  std::set<std::pair<int, std::string>> seen_params;
  std::set<int> seen_groups;
  while (true) {
    if (pos + 2 > limit) {
      if (pos + 2 > r.size())
        throw Failure{std::min(pos, r.size()), "the parameter section runs past the end of the file without an end record"};
      throw Failure{pos, fmt::format("the parameter records run past {} bytes, the largest parameter section C3D allows",
                                     kMaxParameterBytes)};
    }
    const int name_len = std::abs(static_cast<int>(r.i8(pos)));  // negative = locked
    const int id = r.i8(pos + 1);
    if (name_len == 0) break;  // end of the parameters
    if (id == 0) {
      notes.push_back(fmt::format("byte {}: a record with group id 0 ends the parameter section early", pos));
      break;
    }
    r.need(pos + 2, static_cast<std::uint64_t>(name_len) + 2, "a parameter record's name");
    const std::string name = upper(r.chars(pos + 2, static_cast<std::uint64_t>(name_len)));
    const std::uint64_t link = pos + 2 + static_cast<std::uint64_t>(name_len);
    const int offset = r.i16(link);
    if (offset < 0)
      throw Failure{link, fmt::format("record \"{}\" links to the next record {} bytes backwards; the links must move "
                                      "forward (a backward link would loop)",
                                      name, -offset)};
    const std::uint64_t next = offset == 0 ? 0 : link + static_cast<std::uint64_t>(offset);
    if (next != 0 && next > r.size())
      throw Failure{link, fmt::format("record \"{}\" links to byte {}, past the end of the {}-byte file", name, next,
                                      r.size())};
    if (id < 0) {
      if (!seen_groups.insert(-id).second) {
        notes.push_back(fmt::format("byte {}: group id {} defined twice; the first definition is kept", pos, -id));
      } else {
        ps.groups[-id] = name;
      }
    } else {
      Parameter p;
      p.group_id = id;
      p.name = name;
      p.record_offset = pos;
      r.need(link + 2, 2, "a parameter's type and dimension count");
      p.type = r.i8(link + 2);
      if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4)
        throw Failure{link + 2, fmt::format("parameter \"{}\" has element type {}; expected -1 (char), 1 (byte), 2 "
                                            "(16-bit integer) or 4 (real)",
                                            name, p.type)};
      const int ndims = r.u8(link + 3);
      if (ndims > 7)
        throw Failure{link + 3, fmt::format("parameter \"{}\" has {} dimensions; C3D allows at most 7", name, ndims)};
      r.need(link + 4, static_cast<std::uint64_t>(ndims), "a parameter's dimensions");
      p.count = 1;
      for (int k = 0; k < ndims; ++k) {
        p.dims.push_back(r.u8(link + 4 + static_cast<std::uint64_t>(k)));
        p.count *= p.dims.back();  // at most 255^7 < 2^56: no overflow in 64 bits
      }
      p.data_offset = link + 4 + static_cast<std::uint64_t>(ndims);
      const std::uint64_t bytes = p.count * static_cast<std::uint64_t>(std::abs(p.type));
      const std::uint64_t end = next != 0 ? next : r.size();
      if (p.data_offset > end || bytes > end - p.data_offset) {
        std::string dims;
        for (auto d : p.dims) dims += (dims.empty() ? "" : "x") + std::to_string(d);
        throw Failure{p.data_offset,
                      fmt::format("parameter \"{}\" has dimensions {} ({} bytes of data), more than the {} bytes {}",
                                  name, dims.empty() ? "scalar" : dims, bytes,
                                  p.data_offset > end ? 0 : end - p.data_offset,
                                  next != 0 ? "before the next record" : "left in the file")};
      }
      if (!seen_params.insert({id, name}).second) {
        notes.push_back(fmt::format("byte {}: parameter \"{}\" appears twice in its group; the first is kept", pos, name));
      } else {
        ps.params.push_back(std::move(p));
      }
    }
    if (next == 0) break;
    pos = next;
  }
  if (pos > stated_end)
    notes.push_back(fmt::format("the parameter records extend to byte {}, past the {} block(s) the parameter header "
                                "announces",
                                pos, r.u8(section + 2)));
  for (const auto& p : ps.params)
    if (!ps.groups.count(p.group_id))
      notes.push_back(fmt::format("byte {}: parameter \"{}\" belongs to group id {}, which is not defined",
                                  p.record_offset, p.name, p.group_id));
  return ps;
}

double number(const Reader& r, const Parameter& p, std::uint64_t i) {
  const std::uint64_t off = p.data_offset + i * static_cast<std::uint64_t>(std::abs(p.type));
  switch (p.type) {
    case 1: return r.u8(off);
    case 2: return r.i16(off);
    case 4: return r.real(off);
    default: return std::numeric_limits<double>::quiet_NaN();
  }
}

/// A count or frame number: 16-bit integers are read unsigned (the C3D convention since the format
/// moved past 32767), reals must hold a non-negative whole number.
std::optional<std::uint64_t> whole(const Reader& r, const Parameter& p, std::uint64_t i) {
  if (i >= p.count) return std::nullopt;
  const std::uint64_t off = p.data_offset + i * static_cast<std::uint64_t>(std::abs(p.type));
  switch (p.type) {
    case 1: return r.u8(off);
    case 2: return r.u16(off);
    case 4: {
      const double v = r.real(off);
      if (!(v >= 0.0) || v > 9.0e15 || v != std::floor(v)) return std::nullopt;
      return static_cast<std::uint64_t>(v);
    }
    default: return std::nullopt;
  }
}

/// The strings of a character parameter (first dimension = length of each), at most max_count.
std::vector<std::string> strings(const Reader& r, const Parameter& p, std::size_t max_count) {
  std::vector<std::string> out;
  if (p.type != -1) return out;
  if (p.dims.size() <= 1) {
    if (max_count > 0) out.push_back(trim(r.chars(p.data_offset, p.count)));
    return out;
  }
  const std::uint64_t len = p.dims[0];
  std::uint64_t n = 1;
  for (std::size_t k = 1; k < p.dims.size(); ++k) n *= p.dims[k];
  n = std::min<std::uint64_t>(n, max_count);
  out.reserve(static_cast<std::size_t>(n));
  for (std::uint64_t k = 0; k < n; ++k) out.push_back(trim(r.chars(p.data_offset + k * len, len)));
  return out;
}

/// GROUP:NAME, GROUP:NAME2, GROUP:NAME3… concatenated (C3D stores more than 255 labels that way).
std::vector<std::string> string_series(const Reader& r, const ParameterSection& ps, std::string_view group,
                                       std::string_view name, std::size_t wanted) {
  std::vector<std::string> out;
  for (int k = 1; out.size() < wanted; ++k) {
    const std::string n = k == 1 ? std::string(name) : fmt::format("{}{}", name, k);
    const Parameter* p = ps.find(group, n);
    if (!p) break;
    auto part = strings(r, *p, wanted - out.size());
    if (part.empty() && k > 1) break;
    out.insert(out.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
  }
  return out;
}

std::optional<double> units_per_metre(std::string units) {
  for (char& c : units) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (units == "mm" || units == "millimeters" || units == "millimetres") return 1000.0;
  if (units == "cm" || units == "centimeters" || units == "centimetres") return 100.0;
  if (units == "m" || units == "meters" || units == "metres") return 1.0;
  return std::nullopt;
}

std::string format_value(double v) { return fmt::format("{:.9g}", v); }

/// Short parameters as text for MarkerTrial::metadata.
void collect_metadata(const Reader& r, const ParameterSection& ps, std::map<std::string, std::string>& md) {
  constexpr std::uint64_t kMaxNumbers = 16;
  constexpr std::size_t kMaxStrings = 64, kMaxText = 256;
  for (const auto& p : ps.params) {
    std::string text;
    if (p.type == -1) {
      const auto s = strings(r, p, kMaxStrings + 1);
      if (s.size() > kMaxStrings) continue;
      for (const auto& x : s) text += (text.empty() ? "" : ", ") + x;
      if (text.size() > kMaxText) continue;
    } else {
      if (p.count > kMaxNumbers) continue;
      for (std::uint64_t i = 0; i < p.count; ++i) text += (i ? " " : "") + format_value(number(r, p, i));
    }
    md.emplace(ps.group_name(p) + ":" + p.name, std::move(text));
  }
}

const char* processor_name(C3dProcessor p) {
  switch (p) {
    case C3dProcessor::intel: return "Intel";
    case C3dProcessor::dec: return "DEC";
    case C3dProcessor::mips: return "SGI/MIPS";
  }
  return "?";
}

/// What every step of the parse shares: the file (its processor known once the header is read), the
/// options, the parameters once read, and the contents being filled in, warnings included.
struct ParseState {
  Reader r;
  const C3dReadOptions& opt;
  const std::string& name;
  ParameterSection ps;
  C3dContents out;

  void warn(std::string msg) { out.warnings.push_back(Warning{name, 0, std::move(msg)}); }

  /// The first element of a count or frame-number parameter; warns when it is not one.
  std::optional<std::uint64_t> whole_param(std::string_view g, std::string_view n) {
    const Parameter* p = ps.find(g, n);
    if (!p || p->count == 0) return std::nullopt;
    auto v = whole(r, *p, 0);
    if (!v) warn(fmt::format("byte {}: {}:{} is not a non-negative whole number; ignored", p->record_offset, g, n));
    return v;
  }
  [[nodiscard]] std::optional<double> real_param(std::string_view g, std::string_view n) const {
    const Parameter* p = ps.find(g, n);
    if (!p || p->count == 0 || p->type == -1) return std::nullopt;
    return number(r, *p, 0);
  }
};

/// The header words that the parameters may override.
struct Header {
  std::uint64_t section = 0;  // byte offset of the parameter section
  std::uint64_t points = 0, analog = 0, first = 0, last = 0, data_block = 0;
  double scale = 0.0, rate = 0.0;
};

/// The point data's layout once the header and the parameters are reconciled, handed from step to
/// step.
struct PointLayout {
  std::uint64_t points = 0;
  double scale = 0.0;  // POINT:SCALE: negative for float storage
  bool is_float = false;
  double rate = 0.0;  // point frames per second
  std::string units;
  double per_metre = 1.0;  // units in a metre
  std::uint64_t first = 0;  // number of the first frame
  std::uint64_t frames = 0;
  std::uint64_t data_offset = 0;  // byte offset of the first frame
  std::uint64_t frame_bytes = 0;  // points and analog samples

  /// Bytes of one stored coordinate.
  [[nodiscard]] std::uint64_t word() const { return is_float ? 4 : 2; }
};

/// Checks the header, sets the processor from the parameter section's header and reads the header
/// words.
Header read_header(ParseState& st) {
  Reader& r = st.r;
  if (r.size() < kBlock)
    throw Failure{r.size(), fmt::format("file is {} bytes long; a C3D file starts with a 512-byte header", r.size())};
  if (r.u8(1) != kFormatKey)
    throw Failure{1, fmt::format("second byte is 0x{:02X}; a C3D file has 0x50 there (not a C3D file?)", r.u8(1))};
  const std::uint8_t param_block = r.u8(0);
  if (param_block < 2)
    throw Failure{0, fmt::format("the header points to parameter block {}; the parameters start at block 2 or later",
                                 param_block)};
  Header h;
  h.section = (param_block - 1u) * kBlock;
  if (!r.has(h.section, 4))
    throw Failure{0, fmt::format("the header points to the parameter section at byte {}, past the end of the {}-byte "
                                 "file",
                                 h.section, r.size())};
  const std::uint8_t proc_byte = r.u8(h.section + 3);
  if (proc_byte < 84 || proc_byte > 86)
    throw Failure{h.section + 3, fmt::format("processor type byte is {}; expected 84 (Intel), 85 (DEC) or 86 "
                                             "(SGI/MIPS)",
                                             proc_byte)};
  r.set_processor(static_cast<C3dProcessor>(proc_byte));
  st.out.layout.processor = r.processor();

  h.points = r.u16(word_offset(2));
  h.analog = r.u16(word_offset(3));
  h.first = r.u16(word_offset(4));
  h.last = r.u16(word_offset(5));
  h.scale = r.real(word_offset(7));
  h.data_block = r.u16(word_offset(9));
  h.rate = r.real(word_offset(11));
  return h;
}

std::uint64_t point_count(ParseState& st, const Header& h) {
  std::uint64_t points = h.points;
  if (const auto used = st.whole_param("POINT", "USED")) {
    if (*used != h.points)
      st.warn(fmt::format("POINT:USED is {} but the header says {} points; POINT:USED is used", *used, h.points));
    points = *used;
  }
  // Point counts are 16-bit quantities in C3D (header word 2); a larger POINT:USED (possible only
  // as a real) is corrupt, and bounding it here bounds every allocation that follows.
  if (points > 65535)
    throw Failure{st.ps.find("POINT", "USED")->data_offset,
                  fmt::format("POINT:USED is {}; C3D holds at most 65535 points", points)};
  return points;
}

/// POINT:SCALE, whose sign gives the storage (float when negative).
double point_scale(ParseState& st, const Header& h) {
  double scale = h.scale;
  if (const auto s = st.real_param("POINT", "SCALE")) {
    if (std::isfinite(*s) && *s != 0.0 && std::isfinite(h.scale) && h.scale != 0.0 && ((*s < 0) != (h.scale < 0)))
      st.warn(fmt::format("POINT:SCALE ({}) and the header's scale ({}) disagree in sign; POINT:SCALE is used",
                          format_value(*s), format_value(h.scale)));
    scale = *s;
  }
  if (!std::isfinite(scale) || scale == 0.0)
    throw Failure{word_offset(7), fmt::format("POINT:SCALE is {}; it must be a non-zero number (negative for float "
                                              "storage)",
                                              format_value(scale))};
  return scale;
}

/// POINT:UNITS and how many of them make a metre.
void point_units(ParseState& st, PointLayout& l) {
  if (const Parameter* pu = st.ps.find("POINT", "UNITS")) {
    const auto s = strings(st.r, *pu, 1);
    if (!s.empty()) l.units = s.front();
  }
  if (l.units.empty()) {
    l.units = st.opt.default_units;
    st.warn(fmt::format("POINT:UNITS is missing or empty; assuming \"{}\"", l.units));
  }
  const auto per_metre = units_per_metre(l.units);
  if (!per_metre) {
    const Parameter* pu = st.ps.find("POINT", "UNITS");
    throw Failure{pu ? pu->data_offset : 0, fmt::format("POINT:UNITS is \"{}\"; expected mm, cm or m", l.units)};
  }
  l.per_metre = *per_metre;
}

/// First frame and frame count. TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD hold 32-bit frame
/// numbers as (low word, high word) and take precedence (trials longer than 65535 frames), then
/// POINT:LONG_FRAMES, then POINT:FRAMES, then the header's first and last frame words.
void frame_range(ParseState& st, const Header& h, PointLayout& l) {
  const Reader& r = st.r;
  l.first = h.first;
  std::optional<std::uint64_t> frames;
  const Parameter* ps_start = st.ps.find("TRIAL", "ACTUAL_START_FIELD");
  const Parameter* ps_end = st.ps.find("TRIAL", "ACTUAL_END_FIELD");
  if (ps_start && ps_end && ps_start->type == 2 && ps_end->type == 2 && ps_start->count >= 2 && ps_end->count >= 2) {
    const std::uint64_t s = static_cast<std::uint64_t>(r.u16(ps_start->data_offset)) |
                            static_cast<std::uint64_t>(r.u16(ps_start->data_offset + 2)) << 16;
    const std::uint64_t e = static_cast<std::uint64_t>(r.u16(ps_end->data_offset)) |
                            static_cast<std::uint64_t>(r.u16(ps_end->data_offset + 2)) << 16;
    if (e >= s) {
      l.first = s;
      frames = e - s + 1;
    } else {
      st.warn(fmt::format("TRIAL:ACTUAL_END_FIELD ({}) is before TRIAL:ACTUAL_START_FIELD ({}); ignored", e, s));
    }
  }
  std::optional<std::uint64_t> point_frames = st.whole_param("POINT", "LONG_FRAMES");
  if (!point_frames) point_frames = st.whole_param("POINT", "FRAMES");
  if (!frames) {
    frames = point_frames;
  } else if (point_frames && *point_frames != *frames && *frames <= 65535) {
    st.warn(fmt::format("POINT:FRAMES is {} but TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD give {} frames; the TRIAL "
                        "fields are used",
                        *point_frames, *frames));
  }
  if (!frames) frames = h.last >= h.first ? h.last - h.first + 1 : 0;
  l.frames = *frames;
}

/// Analog samples per point frame as ANALOG:USED x (ANALOG:RATE / POINT:RATE) give them, when they do.
std::optional<std::uint64_t> analog_values_from_parameters(ParseState& st, double rate) {
  std::optional<std::uint64_t> analog_from_params;
  const auto analog_used = st.whole_param("ANALOG", "USED");
  const auto analog_rate = st.real_param("ANALOG", "RATE");
  if (analog_used && *analog_used > 65535) {
    st.warn(fmt::format("ANALOG:USED is {}, more than C3D's 65535 channels; the header's analog count is used",
                        *analog_used));
  } else if (analog_used) {
    st.out.layout.analog_channels = static_cast<std::size_t>(*analog_used);
    if (*analog_used == 0) {
      analog_from_params = 0;
    } else if (analog_rate && std::isfinite(*analog_rate) && *analog_rate > 0.0) {
      const double ratio = *analog_rate / rate;
      const double rounded = std::round(ratio);
      if (rounded >= 1.0 && std::abs(ratio - rounded) < 1e-3 * rounded && rounded < 65536.0)
        analog_from_params = *analog_used * static_cast<std::uint64_t>(rounded);
      else
        st.warn(fmt::format("ANALOG:RATE / POINT:RATE = {} is not a whole number of samples per frame; the header's "
                            "analog count is used",
                            format_value(ratio)));
    }
  }
  if (analog_rate && std::isfinite(*analog_rate)) st.out.layout.analog_rate_hz = *analog_rate;
  return analog_from_params;
}

/// The data section: where it starts, the bytes of a frame (analog samples per frame from the
/// parameters, else header word 3), and whether the frames fit the file.
void data_section(ParseState& st, const Header& h, std::optional<std::uint64_t> analog_from_params, PointLayout& l) {
  const Reader& r = st.r;
  std::uint64_t analog_total = h.analog;
  std::uint64_t data_block = h.data_block;
  if (const auto ds = st.whole_param("POINT", "DATA_START")) {
    if (data_block == 0) {
      data_block = *ds;
    } else if (*ds != data_block) {
      st.warn(fmt::format("POINT:DATA_START is block {} but the header says block {}; the header is used", *ds,
                          data_block));
    }
  }
  if (data_block < 2)
    throw Failure{word_offset(9), fmt::format("the data section starts at block {}; it must follow the header "
                                              "(block 2 or later)",
                                              data_block)};
  const std::uint64_t data_offset = (data_block - 1) * kBlock;
  if (data_offset <= h.section)
    throw Failure{word_offset(9), fmt::format("the data section (byte {}) starts before the parameter section "
                                              "(byte {})",
                                              data_offset, h.section)};
  if (data_offset > r.size())
    throw Failure{word_offset(9), fmt::format("the data section starts at byte {}, past the end of the {}-byte file",
                                              data_offset, r.size())};
  const std::uint64_t available = r.size() - data_offset;
  auto frame_bytes_for = [&](std::uint64_t analog) { return (4 * l.points + analog) * l.word(); };
  if (analog_from_params && *analog_from_params != analog_total) {
    // Two readings of the layout: keep the one whose data fits the file, preferring the parameters.
    const std::uint64_t fb_param = frame_bytes_for(*analog_from_params), fb_header = frame_bytes_for(analog_total);
    const bool param_fits = fb_param == 0 || l.frames <= available / fb_param;
    const bool header_fits = fb_header == 0 || l.frames <= available / fb_header;
    if (param_fits || !header_fits) {
      st.warn(fmt::format("the header gives {} analog values per frame, ANALOG:USED and ANALOG:RATE give {}; the "
                          "parameters are used",
                          analog_total, *analog_from_params));
      analog_total = *analog_from_params;
    } else {
      st.warn(fmt::format("ANALOG:USED and ANALOG:RATE give {} analog values per frame, which do not fit the file; "
                          "the header's {} is used",
                          *analog_from_params, analog_total));
    }
  } else if (analog_from_params) {
    analog_total = *analog_from_params;
  }
  const std::uint64_t frame_bytes = frame_bytes_for(analog_total);
  st.out.layout.analog_values_per_frame = static_cast<std::size_t>(analog_total);
  st.out.layout.data_offset = data_offset;
  st.out.layout.frame_bytes = frame_bytes;
  if (frame_bytes == 0 && l.frames > 0) {
    st.warn(fmt::format("the file announces {} frames but no points and no analog channels; no frames are read",
                        l.frames));
    l.frames = 0;
  }
  if (frame_bytes > 0 && l.frames > available / frame_bytes)
    throw Failure{r.size(), fmt::format("the data section needs {} frames x {} bytes from byte {}, but the file ends "
                                        "at byte {} (truncated, or the frame count is wrong)",
                                        l.frames, frame_bytes, data_offset, r.size())};
  if (l.first + l.frames > (std::uint64_t{1} << 53)) throw Failure{word_offset(4), "frame numbers beyond 2^53"};
  l.data_offset = data_offset;
  l.frame_bytes = frame_bytes;
}

/// The point data's layout: the parameters where present, the header otherwise, warning where the
/// two disagree.
PointLayout point_layout(ParseState& st, const Header& h) {
  PointLayout l;
  l.points = point_count(st, h);
  l.scale = point_scale(st, h);
  l.is_float = l.scale < 0.0;
  st.out.layout.float_storage = l.is_float;
  st.out.layout.point_scale = l.scale;

  // Frame rate.
  l.rate = h.rate;
  if (const auto pr = st.real_param("POINT", "RATE")) l.rate = *pr;
  if (!std::isfinite(l.rate) || l.rate <= 0.0)
    throw Failure{word_offset(11), fmt::format("the point frame rate (POINT:RATE) is {}; it must be positive",
                                               format_value(l.rate))};
  point_units(st, l);
  frame_range(st, h, l);
  const std::optional<std::uint64_t> analog_from_params = analog_values_from_parameters(st, l.rate);
  data_section(st, h, analog_from_params, l);
  return l;
}

/// POINT:LABELS (+ LABELS2…), point_<n> for a missing one, prefixes stripped if asked.
std::vector<std::string> marker_labels(ParseState& st, std::size_t m) {
  std::vector<std::string> labels = string_series(st.r, st.ps, "POINT", "LABELS", m);
  if (labels.size() < m)
    st.warn(fmt::format("POINT:LABELS names {} of the {} points; the others are called point_<n>", labels.size(), m));
  labels.resize(m);
  for (std::size_t i = 0; i < m; ++i)
    if (labels[i].empty()) labels[i] = fmt::format("point_{}", i + 1);
  if (st.opt.strip_prefix) {
    std::vector<std::string> stripped(m);
    std::map<std::string, int> uses;
    for (std::size_t i = 0; i < m; ++i) {
      const auto colon = labels[i].rfind(':');
      stripped[i] = colon == std::string::npos || colon + 1 == labels[i].size() ? labels[i] : labels[i].substr(colon + 1);
      ++uses[stripped[i]];
    }
    for (std::size_t i = 0; i < m; ++i) {
      if (uses[stripped[i]] > 1 && stripped[i] != labels[i]) {
        st.warn(fmt::format("stripping the prefix of \"{}\" would give a second marker \"{}\"; its full label is kept",
                            labels[i], stripped[i]));
      } else {
        labels[i] = stripped[i];
      }
    }
  }
  std::set<std::string> names;
  for (const auto& l : labels)
    if (!names.insert(l).second) st.warn(fmt::format("two markers are labelled \"{}\"", l));
  return labels;
}

/// The marker trial: frame numbers, times and the points of every frame, in metres and model axes.
void read_frames(ParseState& st, const PointLayout& l, std::vector<std::string> labels) {
  const Reader& r = st.r;
  mocap::MarkerTrial& t = st.out.trial;
  t.format = "c3d";
  t.source_path = st.name;
  t.marker_names = std::move(labels);
  t.rate_hz = l.rate;
  t.lab_axes = st.opt.lab_axes;
  t.source_units = l.units;
  const std::size_t m = static_cast<std::size_t>(l.points);
  const std::size_t nf = static_cast<std::size_t>(l.frames);
  t.frame_numbers.resize(nf);
  t.times.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    t.frame_numbers[f] = static_cast<std::int64_t>(l.first + f);
    t.times[f] = static_cast<double>(t.frame_numbers[f] - 1) / l.rate;
  }
  t.positions.assign(nf * m, mocap::MarkerTrial::gap());
  const Eigen::Matrix3d& rot = st.opt.lab_axes.lab_to_model();
  for (std::size_t f = 0; f < nf; ++f) {
    std::uint64_t off = l.data_offset + f * l.frame_bytes;
    for (std::size_t i = 0; i < m; ++i, off += 4 * l.word()) {
      Eigen::Vector3d lab;
      bool valid;
      if (l.is_float) {
        lab = {r.real(off), r.real(off + 4), r.real(off + 8)};
        valid = r.real(off + 12) >= 0.0;  // false for a negative or NaN residual
      } else {
        lab = Eigen::Vector3d(r.i16(off), r.i16(off + 2), r.i16(off + 4)) * l.scale;
        valid = r.i16(off + 6) >= 0;
      }
      if (!valid || !lab.allFinite()) continue;
      if (st.opt.zero_is_gap && lab.x() == 0.0 && lab.y() == 0.0 && lab.z() == 0.0) continue;
      // Dividing by the per-metre factor (not multiplying by its inverse) keeps values that were
      // float32 in the file exactly recoverable by a writer multiplying back.
      t.positions[f * m + i] = rot * (l.per_metre == 1.0 ? lab : Eigen::Vector3d(lab / l.per_metre));
    }
  }
}

/// The header's event block, present when word 150 holds the event label key: up to 18 times
/// (words 153-188) and their 4-character labels (words 199-234).
void read_header_events(ParseState& st) {
  const Reader& r = st.r;
  if (r.u16(word_offset(150)) != kEventLabelKey) return;
  const std::size_t n = r.u16(word_offset(151));
  if (n > kMaxHeaderEvents) {
    st.warn(fmt::format("the header announces {} events; it holds at most 18, so none are read", n));
    return;
  }
  for (std::size_t k = 0; k < n; ++k) {
    C3dEvent e;
    e.time_s = r.real(word_offset(153) + 4 * k);
    e.label = trim(r.chars(word_offset(199) + 4 * k, 4));
    e.from_header = true;
    if (std::isfinite(e.time_s)) st.out.events.push_back(std::move(e));
    else st.warn(fmt::format("header event {} has no valid time; skipped", k + 1));
  }
}

/// The EVENT group: TIMES as (minutes, seconds) pairs, with LABELS, CONTEXTS and DESCRIPTIONS.
void read_parameter_events(ParseState& st) {
  const Reader& r = st.r;
  const Parameter* pt = st.ps.find("EVENT", "TIMES");
  if (!pt || pt->type != 4 || pt->dims.size() != 2 || pt->dims[0] != 2) return;
  std::uint64_t n = pt->dims[1];
  if (const auto used = st.whole_param("EVENT", "USED")) n = std::min(n, *used);
  const std::size_t count = static_cast<std::size_t>(n);
  std::vector<std::string> labels_e, contexts, descs;
  if (const Parameter* p = st.ps.find("EVENT", "LABELS")) labels_e = strings(r, *p, count);
  if (const Parameter* p = st.ps.find("EVENT", "CONTEXTS")) contexts = strings(r, *p, count);
  if (const Parameter* p = st.ps.find("EVENT", "DESCRIPTIONS")) descs = strings(r, *p, count);
  for (std::size_t k = 0; k < count; ++k) {
    C3dEvent e;
    e.time_s = 60.0 * number(r, *pt, 2 * k) + number(r, *pt, 2 * k + 1);  // (minutes, seconds)
    if (k < labels_e.size()) e.label = labels_e[k];
    if (k < contexts.size()) e.context = contexts[k];
    if (k < descs.size()) e.description = descs[k];
    if (std::isfinite(e.time_s)) st.out.events.push_back(std::move(e));
    else st.warn(fmt::format("EVENT:TIMES entry {} is not a number; skipped", k + 1));
  }
}

C3dContents parse(const Reader& r0, const C3dReadOptions& opt, const std::string& name) {
  ParseState st{r0, opt, name, {}, {}};

  // --- header -----------------------------------------------------------------------------
  const Header h = read_header(st);

  // --- parameters ---------------------------------------------------------------------------
  std::vector<std::string> notes;
  st.ps = read_parameters(st.r, h.section, notes);
  for (auto& n : notes) st.warn(std::move(n));
  const PointLayout l = point_layout(st, h);

  // --- labels, descriptions -----------------------------------------------------------------
  const std::size_t m = static_cast<std::size_t>(l.points);
  std::vector<std::string> labels = marker_labels(st, m);
  st.out.descriptions = string_series(st.r, st.ps, "POINT", "DESCRIPTIONS", m);
  st.out.descriptions.resize(m);

  // --- data ---------------------------------------------------------------------------------
  read_frames(st, l, std::move(labels));

  // --- events -------------------------------------------------------------------------------
  read_header_events(st);
  read_parameter_events(st);

  // --- metadata -----------------------------------------------------------------------------
  mocap::MarkerTrial& t = st.out.trial;
  collect_metadata(st.r, st.ps, t.metadata);
  t.metadata["C3D:PROCESSOR"] = processor_name(st.r.processor());
  t.metadata["C3D:STORAGE"] = l.is_float ? "float" : "integer";
  return std::move(st.out);
}

// ---------------------------------------------------------------------------------------------
// Writer (Intel processor: little-endian 16-bit words, IEEE-754 reals).

void put_u8(std::string& s, std::uint8_t v) { s.push_back(static_cast<char>(v)); }
void put_u16(std::string& s, std::uint16_t v) {
  put_u8(s, static_cast<std::uint8_t>(v & 0xFF));
  put_u8(s, static_cast<std::uint8_t>(v >> 8));
}
void put_i16(std::string& s, std::int16_t v) { put_u16(s, static_cast<std::uint16_t>(v)); }
void put_f32(std::string& s, float v) {
  const auto u = std::bit_cast<std::uint32_t>(v);
  for (int k = 0; k < 4; ++k) put_u8(s, static_cast<std::uint8_t>(u >> (8 * k)));
}
void set_u16(std::string& s, std::size_t off, std::uint16_t v) {
  s[off] = static_cast<char>(v & 0xFF);
  s[off + 1] = static_cast<char>(v >> 8);
}
void set_f32(std::string& s, std::size_t off, float v) {
  const auto u = std::bit_cast<std::uint32_t>(v);
  for (int k = 0; k < 4; ++k) s[off + static_cast<std::size_t>(k)] = static_cast<char>(u >> (8 * k));
}

/// Builds the parameter records; each links to the next by the byte count from its link field.
class ParameterWriter {
 public:
  void group(int id, std::string_view name, std::string_view description) {
    begin(-id, name);
    put_u8(body_, static_cast<std::uint8_t>(description.size()));
    body_.append(description);
    end();
  }
  void ints(int group_id, std::string_view name, const std::vector<std::int16_t>& v, bool scalar) {
    begin(group_id, name);
    put_u8(body_, 2);
    dims(scalar ? std::vector<std::size_t>{} : std::vector<std::size_t>{v.size()});
    for (auto x : v) put_i16(body_, x);
    no_description();
  }
  void real(int group_id, std::string_view name, float v) {
    begin(group_id, name);
    put_u8(body_, 4);
    dims({});
    put_f32(body_, v);
    no_description();
  }
  /// Strings padded with spaces to a common length (at least 1).
  void text(int group_id, std::string_view name, const std::vector<std::string>& v, bool single) {
    std::size_t len = 1;
    for (const auto& s : v) len = std::max(len, s.size());
    begin(group_id, name);
    put_u8(body_, static_cast<std::uint8_t>(-1 & 0xFF));
    dims(single ? std::vector<std::size_t>{len} : std::vector<std::size_t>{len, v.size()});
    for (const auto& s : v) {
      body_.append(s);
      body_.append(len - s.size(), ' ');
    }
    no_description();
  }
  /// All records, the last one linking to an end record (an empty name).
  [[nodiscard]] std::string finish() const { return records_ + std::string(2, '\0'); }

 private:
  void begin(int id, std::string_view name) {
    body_.clear();
    name_ = std::string(name);
    id_ = id;
  }
  void dims(const std::vector<std::size_t>& d) {
    put_u8(body_, static_cast<std::uint8_t>(d.size()));
    for (auto x : d) put_u8(body_, static_cast<std::uint8_t>(x));
  }
  void no_description() {
    put_u8(body_, 0);
    end();
  }
  void end() {
    put_u8(records_, static_cast<std::uint8_t>(name_.size()));
    put_u8(records_, static_cast<std::uint8_t>(static_cast<std::int8_t>(id_)));
    records_.append(name_);
    put_u16(records_, static_cast<std::uint16_t>(body_.size() + 2));  // from this field to the next record
    records_.append(body_);
  }
  std::string records_, body_, name_;
  int id_ = 0;
};

/// The parameter records encode_c3d writes for a trial stored with `scale` from block `data_start`.
std::string parameter_records(const mocap::MarkerTrial& trial, const C3dWriteOptions& options, float scale,
                              std::int64_t first, std::int64_t last, std::uint16_t data_start) {
  const std::size_t m = trial.marker_count(), nf = trial.frame_count();
  const auto chunked = [&](const std::vector<std::string>& all, std::size_t k) {
    return std::vector<std::string>(all.begin() + static_cast<std::ptrdiff_t>(std::min(all.size(), 255 * k)),
                                    all.begin() + static_cast<std::ptrdiff_t>(std::min(all.size(), 255 * (k + 1))));
  };
  const std::vector<std::string> descriptions(m, std::string());
  ParameterWriter w;
  w.group(1, "POINT", "3-D point parameters");
  w.ints(1, "USED", {static_cast<std::int16_t>(m)}, true);
  if (nf <= 65535) {
    w.ints(1, "FRAMES", {static_cast<std::int16_t>(static_cast<std::uint16_t>(nf))}, true);
  } else {
    w.real(1, "FRAMES", static_cast<float>(nf));  // C3D User Guide: counts above 65535 as a real
  }
  w.ints(1, "DATA_START", {static_cast<std::int16_t>(data_start)}, true);
  w.real(1, "SCALE", scale);
  w.real(1, "RATE", static_cast<float>(trial.rate_hz));
  w.text(1, "UNITS", {options.units}, true);
  const std::size_t chunks = std::max<std::size_t>(1, (m + 254) / 255);
  for (std::size_t k = 0; k < chunks; ++k) {
    const std::string suffix = k == 0 ? "" : std::to_string(k + 1);
    w.text(1, "LABELS" + suffix, chunked(trial.marker_names, k), false);
    w.text(1, "DESCRIPTIONS" + suffix, chunked(descriptions, k), false);
  }
  w.group(2, "ANALOG", "Analog data parameters");
  w.ints(2, "USED", {0}, true);
  w.real(2, "RATE", static_cast<float>(trial.rate_hz));
  // 32-bit first and last frame numbers as (low word, high word). They cannot say "no frame" (an end
  // field before the start is ignored by readers, an equal one is one frame), so a trial without
  // frames leaves them out and POINT:FRAMES = 0 says it (found by c3d_fuzz: an empty trial read
  // back with one frame the file did not hold).
  w.group(3, "TRIAL", "Frame range");
  const auto lo = [](std::int64_t v) { return static_cast<std::int16_t>(static_cast<std::uint16_t>(v & 0xFFFF)); };
  const auto hi = [](std::int64_t v) { return static_cast<std::int16_t>(static_cast<std::uint16_t>((v >> 16) & 0xFFFF)); };
  if (last >= first) {
    w.ints(3, "ACTUAL_START_FIELD", {lo(first), hi(first)}, false);
    w.ints(3, "ACTUAL_END_FIELD", {lo(last), hi(last)}, false);
  }
  w.group(4, "MANUFACTURER", "Software that wrote the file");
  w.text(4, "SOFTWARE", {"rameno"}, true);
  return w.finish();
}

}  // namespace

Result<C3dContents> parse_c3d(std::string_view bytes, const C3dReadOptions& options, const std::string& name) {
  try {
    return parse(Reader(bytes), options, name);
  } catch (const Failure& f) {
    ParseError e;
    e.file = name;
    e.byte_offset = f.offset;
    e.message = f.message;
    return e;
  }
}

Result<C3dContents> read_c3d(const std::string& path, const C3dReadOptions& options) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  return parse_c3d(*bytes, options, path);
}

std::optional<std::string> encode_c3d(const mocap::MarkerTrial& trial, const C3dWriteOptions& options, std::string& out) {
  const std::size_t m = trial.marker_count(), nf = trial.frame_count();
  const auto per_metre = units_per_metre(options.units);
  if (!per_metre || (*per_metre != 1000.0 && *per_metre != 1.0))
    return fmt::format("C3D units must be \"mm\" or \"m\", not \"{}\"", options.units);
  if (!(std::isfinite(trial.rate_hz) && trial.rate_hz > 0.0))
    return fmt::format("the trial's rate is {} Hz; a C3D file needs a positive frame rate", trial.rate_hz);
  if (m > 32767) return fmt::format("{} markers; C3D holds at most 32767 points", m);
  if (trial.positions.size() != nf * m)
    return fmt::format("the trial has {} positions for {} frames x {} markers", trial.positions.size(), nf, m);
  for (std::size_t f = 1; f < nf; ++f)
    if (trial.frame_numbers[f] != trial.frame_numbers[f - 1] + 1)
      return fmt::format("frame numbers {} and {} are not consecutive; C3D stores a continuous range",
                         trial.frame_numbers[f - 1], trial.frame_numbers[f]);
  // Frames without points take no bytes, and a reader cannot tell them from none (rameno's keeps
  // none: a header's frame count unbacked by data is not allocated). Found by c3d_fuzz: 5 frames
  // of 0 markers read back as 0 frames.
  if (nf > 0 && m == 0) return fmt::format("the trial has {} frames but no marker; C3D stores frames as point data", nf);
  const std::int64_t first = nf ? trial.frame_numbers.front() : 1;
  const std::int64_t last = nf ? trial.frame_numbers.back() : 0;
  if (first < 0 || last > std::int64_t{0xFFFFFFFF})
    return fmt::format("frame numbers {}..{} do not fit C3D's 32-bit frame range", first, last);
  for (const auto& n : trial.marker_names)
    if (n.size() > 255) return fmt::format("marker label \"{}…\" is longer than 255 bytes", n.substr(0, 32));

  // Coordinates in the lab's axes and the written unit, as float32.
  std::vector<float> coords(nf * m * 3, 0.0f);
  std::vector<bool> valid(nf * m, false);
  double max_abs = 0.0;
  for (std::size_t i = 0; i < nf * m; ++i) {
    const Eigen::Vector3d& p = trial.positions[i];
    if (!p.allFinite()) continue;
    const Eigen::Vector3d lab = trial.lab_axes.to_lab(p) * *per_metre;
    for (int k = 0; k < 3; ++k) {
      const float v = static_cast<float>(lab[k]);
      if (!std::isfinite(v))
        return fmt::format("marker \"{}\" frame {}: {} {} does not fit a 32-bit float", trial.marker_names[i % m],
                           trial.frame_numbers[i / m], lab[k], options.units);
      coords[3 * i + static_cast<std::size_t>(k)] = v;
      max_abs = std::max(max_abs, std::abs(static_cast<double>(v)));
    }
    valid[i] = true;
  }
  // Float storage still wants a meaningful scale (the residual is expressed with it): the largest
  // coordinate over 32000, as for integer storage (C3D User Guide, "POINT:SCALE").
  float scale = -static_cast<float>(max_abs / 32000.0);
  if (!(scale < 0.0f)) scale = -1.0f;

  std::string records = parameter_records(trial, options, scale, first, last, 0);
  const std::size_t blocks = (4 + records.size() + kBlock - 1) / kBlock;
  if (blocks > 255) return fmt::format("the parameters need {} blocks; C3D allows at most 255", blocks);
  const auto data_start = static_cast<std::uint16_t>(2 + blocks);
  // Same length: only DATA_START's value changed.
  records = parameter_records(trial, options, scale, first, last, data_start);

  out.assign(kBlock, '\0');
  out[0] = 2;
  out[1] = static_cast<char>(kFormatKey);
  set_u16(out, word_offset(2), static_cast<std::uint16_t>(m));
  set_u16(out, word_offset(3), 0);
  set_u16(out, word_offset(4), static_cast<std::uint16_t>(std::min<std::int64_t>(first, 65535)));
  set_u16(out, word_offset(5), static_cast<std::uint16_t>(std::min<std::int64_t>(std::max(first, last), 65535)));
  set_u16(out, word_offset(6), 0);
  set_f32(out, word_offset(7), scale);
  set_u16(out, word_offset(9), data_start);
  set_u16(out, word_offset(10), 0);
  set_f32(out, word_offset(11), static_cast<float>(trial.rate_hz));
  set_u16(out, word_offset(150), kEventLabelKey);
  set_u16(out, word_offset(151), 0);

  std::string section;
  put_u8(section, 0);
  put_u8(section, 0);
  put_u8(section, static_cast<std::uint8_t>(blocks));
  put_u8(section, static_cast<std::uint8_t>(C3dProcessor::intel));
  section += records;
  section.resize(blocks * kBlock, '\0');
  out += section;

  out.reserve(out.size() + nf * m * 16 + kBlock);
  for (std::size_t i = 0; i < nf * m; ++i) {
    for (int k = 0; k < 3; ++k) put_f32(out, coords[3 * i + static_cast<std::size_t>(k)]);
    put_f32(out, valid[i] ? 0.0f : -1.0f);
  }
  out.resize((out.size() + kBlock - 1) / kBlock * kBlock, '\0');
  return std::nullopt;
}

Result<void> write_c3d(const std::string& path, const mocap::MarkerTrial& trial, const C3dWriteOptions& options, const std::vector<std::string>& inputs) {
  std::string bytes;
  if (auto err = encode_c3d(trial, options, bytes)) return ParseError{{}, 0, 0, {}, *err};
  std::vector<std::string> protect = inputs;
  if (!trial.source_path.empty()) protect.push_back(trial.source_path);
  return write_file_atomic(path, bytes, protect);
}

}  // namespace rameno::io
