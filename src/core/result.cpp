#include "rameno/core/result.hpp"

namespace rameno {

std::string ParseError::to_string() const {
  if (file.empty() && line == 0 && !byte_offset) return message;  // not about a place in a file
  std::string s = file.empty() ? std::string("<input>") : file;
  if (byte_offset) {
    s += ": byte " + std::to_string(*byte_offset);
  } else if (line > 0) {
    s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
  }
  s += ": " + message;
  return s;
}

std::string Warning::to_string() const {
  if (file.empty() && line == 0) return "warning: " + message;
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) s += ":" + std::to_string(line);
  return s + ": warning: " + message;
}

}  // namespace rameno
