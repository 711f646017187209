#pragma once
// Internal to the X3D and VRML writers (hanim_x3d.cpp, motion_x3d.cpp); not part of the public API:
// the DEF names of one file. X3D DEF names are XML IDs (NCName): letters, digits, _ - . and
// non-ASCII, not starting with a digit, '-' or '.'; every other byte becomes '_'. VRML97
// identifiers may not hold '.', so there it becomes '_' too. A name already handed out gets the
// suffix _2, _3, … so that every DEF in the file is unique.

#include <cctype>
#include <string>
#include <string_view>
#include <unordered_set>
#include <utility>

namespace rameno::io {

class DefNames {
 public:
  /// Names start with `prefix`; '.' is kept when `allow_dot` (X3D), replaced otherwise (VRML97).
  explicit DefNames(std::string prefix = {}, bool allow_dot = true) : prefix_(std::move(prefix)), allow_dot_(allow_dot) {}

  std::string make(std::string_view base) {
    std::string id;
    for (const char c : prefix_ + std::string(base)) {
      const auto u = static_cast<unsigned char>(c);
      id += (std::isalnum(u) || c == '_' || c == '-' || (c == '.' && allow_dot_) || u >= 0x80) ? c : '_';
    }
    if (id.empty() || std::isdigit(static_cast<unsigned char>(id[0])) || id[0] == '-' || id[0] == '.') id.insert(0, "_");
    std::string candidate = id;
    for (int k = 2; !used_.insert(candidate).second; ++k) candidate = id + "_" + std::to_string(k);
    return candidate;
  }

 private:
  std::string prefix_;
  bool allow_dot_;
  std::unordered_set<std::string> used_;
};

}  // namespace rameno::io
