#include "rameno/io/chain_file.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string_view>
#include <utility>

namespace rameno::io {

namespace {
ParseError err(const std::string& file, const std::string& msg) { return ParseError{file, 0, 0, {}, msg}; }

bool string_list(const nlohmann::json& j, std::vector<std::string>& out) {
  if (!j.is_array()) return false;
  for (const auto& v : j) {
    if (!v.is_string() || v.get<std::string>().empty()) return false;
    out.push_back(v.get<std::string>());
  }
  return true;
}
/// Offset of the first bracket that opens more than `limit` levels, outside strings; nullopt when
/// none does. A chain file needs four ({ "chains": [ { "joints": [ … ] } ] }); checked before
/// nlohmann builds the document, which costs tens of bytes a level.
std::optional<std::size_t> chain_too_deep(std::string_view s, std::size_t limit) {
  std::size_t depth = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '"') {
      for (++i; i < s.size() && s[i] != '"'; ++i)
        if (s[i] == '\\') ++i;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return i;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::nullopt;
}

/// 1-based line and column of byte `pos`.
std::pair<std::size_t, std::size_t> chain_line_col(std::string_view text, std::size_t pos) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

constexpr std::size_t kChainMaxDepth = 16;
}  // namespace

Result<ChainFile> parse_chain_file(std::string_view text, const std::string& file) {
  if (const auto at = chain_too_deep(text, kChainMaxDepth)) {
    const auto [line, col] = chain_line_col(text, *at);
    return ParseError{file, line, col, {},
                      "nesting deeper than " + std::to_string(kChainMaxDepth) + " levels: a chain file needs four"};
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann reports a byte position (1-based: the byte it stopped at); turn it into line and column.
    const std::size_t pos = std::min<std::size_t>(e.byte, text.size());
    const auto [line, col] = chain_line_col(text, pos > 0 ? pos - 1 : 0);
    return ParseError{file, line, col, {}, "not valid JSON: " + std::string(e.what())};
  } catch (const nlohmann::json::exception& e) {
    // Not a syntax error but a value nlohmann cannot hold (a number beyond double's range, found
    // by chain_file_fuzz); it gives no position.
    return ParseError{file, 0, 0, {}, "not valid JSON: " + std::string(e.what())};
  }
  if (!j.is_object()) return err(file, "expected a JSON object with \"chains\" or \"primary_bases\"");
  ChainFile cf;
  for (const auto& [key, value] : j.items()) {
    if (key == "primary_bases") {
      if (!string_list(value, cf.primary_bases)) return err(file, "\"primary_bases\" must be a list of joint names");
    } else if (key == "chains") {
      if (!value.is_array()) return err(file, "\"chains\" must be a list of chains");
      for (std::size_t i = 0; i < value.size(); ++i) {
        const auto& c = value[i];
        const std::string where = "chain " + std::to_string(i + 1);
        if (!c.is_object()) return err(file, where + ": expected an object with \"joints\" and \"effectors\"");
        model::ChainSpec spec;
        // A name that is not a string is an error, not nlohmann's type_error (json::value() throws).
        if (const auto n = c.find("name"); n != c.end() && !n->is_string())
          return err(file, where + ": \"name\" must be a string");
        spec.name = c.value("name", std::string("chain") + std::to_string(i + 1));
        if (!c.contains("joints") || !string_list(c["joints"], spec.joints) || spec.joints.empty())
          return err(file, where + ": \"joints\" must be a non-empty list of joint names");
        if (!c.contains("effectors") || !string_list(c["effectors"], spec.effectors) || spec.effectors.empty())
          return err(file, where + ": \"effectors\" must be a non-empty list of marker names or short names");
        for (const auto& [k, v] : c.items())
          if (k != "name" && k != "joints" && k != "effectors")
            return err(file, where + ": unknown key \"" + k + "\" (expected name, joints, effectors)");
        cf.chains.push_back(std::move(spec));
      }
    } else {
      return err(file, "unknown key \"" + key + "\" (expected \"chains\" or \"primary_bases\")");
    }
  }
  if (cf.chains.empty() && cf.primary_bases.empty()) return err(file, "the file names neither chains nor primary bases");
  return cf;
}

Result<ChainFile> read_chain_file(const std::string& path) {
  auto bytes = read_file_bytes(path, 16u << 20);
  if (!bytes.ok()) return bytes.error();
  return parse_chain_file(*bytes, path);
}

}  // namespace rameno::io
