#include "rameno/report/viewer_page.hpp"

#include <cstring>
#include <optional>
#include <nlohmann/json.hpp>

namespace rameno::report {
namespace {

// An error in the motion or the template, the message naming it.
ParseError failure(std::string message) { return ParseError{{}, 0, 0, {}, std::move(message), false}; }

// Inside <script>, "</" could end the element: in JSON it can only occur inside a string, where
// "<\/" means the same.
std::string script_safe(const std::string& json) {
  std::string safe;
  safe.reserve(json.size() + 64);
  for (std::size_t i = 0; i < json.size(); ++i) {
    safe += json[i];
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') safe += '\\';
  }
  return safe;
}

// Nothing, or why `text` is not a rameno motion.
std::optional<ParseError> not_a_motion(const std::string& text, const std::string& path) {
  try {
    const auto j = nlohmann::json::parse(text);
    if (!j.is_object() || j.value("format", "") != "rameno-motion")
      return failure(path + ": not a rameno motion file (its \"format\" is not \"rameno-motion\")");
  } catch (const nlohmann::json::parse_error& e) {
    return failure(path + ": not valid JSON (" + e.what() + ")");
  }
  return std::nullopt;
}

}  // namespace

Result<std::string> viewer_page(const std::string& motion_json, const std::string& motion_path,
                                const std::string& template_html, const std::string& template_path,
                                const std::string* compare_json, const std::string& compare_path) {
  if (auto e = not_a_motion(motion_json, motion_path)) return *e;
  if (compare_json)
    if (auto e = not_a_motion(*compare_json, compare_path)) return *e;
  const std::size_t at = template_html.find(kViewerMotionSlot);
  if (at == std::string::npos)
    return failure(template_path + " is not a rameno viewer template (no " + kViewerMotionSlot +
                   " slot for the motion)");
  std::string page = template_html.substr(0, at);
  page += "<script type=\"application/json\" id=\"rameno-motion\">";
  page += script_safe(motion_json);
  page += "</script>";
  if (compare_json) {
    page += "<script type=\"application/json\" id=\"rameno-motion-compare\">";
    page += script_safe(*compare_json);
    page += "</script>";
  }
  page += template_html.substr(at + std::strlen(kViewerMotionSlot));
  return page;
}

}  // namespace rameno::report
