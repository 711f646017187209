#pragma once
/// \file
/// The page of `rameno view` (docs/VIEWER.md): the viewer's page template (viewer/, bundled by
/// esbuild at build time) with a solve's motion.json (report/motion_json.hpp) embedded, one
/// self-contained HTML file that works offline. The files come from pipeline/viewer_page.hpp.

#include <string>

#include "rameno/core/result.hpp"

namespace rameno::report {

/// The comment in the template that the motion replaces.
inline constexpr const char* kViewerMotionSlot = "<!--RAMENO-MOTION-->";

/// The page: `template_html` with `motion_json` in a <script type="application/json"
/// id="rameno-motion"> element in place of the slot. The paths only name the texts in messages.
/// Fails when the motion is not JSON or not a rameno motion (checked here, so that a wrong file
/// gives a message rather than a blank page), and when the template has no slot.
/// A second motion (`compare_json`, read from `compare_path`; `rameno view A --compare B`) goes into
/// a <script type="application/json" id="rameno-motion-compare"> beside it, checked the same way:
/// the page overlays it on the first.
[[nodiscard]] Result<std::string> viewer_page(const std::string& motion_json, const std::string& motion_path,
                                              const std::string& template_html, const std::string& template_path,
                                              const std::string* compare_json = nullptr,
                                              const std::string& compare_path = {});

}  // namespace rameno::report
