#pragma once
/// \file
/// The page of `rameno view` from files (docs/VIEWER.md): a solve folder's motion.json embedded in
/// the viewer's page template (report/viewer_page.hpp).

#include <string>

#include "rameno/core/result.hpp"

namespace rameno::pipeline {

/// motion.json in the solve folder `solve_dir` (the -o folder of a solve that wrote it).
[[nodiscard]] std::string viewer_motion_path(const std::string& solve_dir);

/// The page for `solve_dir` from the template at `template_path`; the caller writes it. Fails,
/// naming what to do, when `solve_dir` is not a folder or holds no motion.json, and for what
/// report::viewer_page refuses. A non-empty `compare_dir` (another solve folder, checked the same
/// way) is embedded beside it for the page to overlay.
[[nodiscard]] Result<std::string> make_viewer_page(const std::string& solve_dir, const std::string& template_path,
                                                   const std::string& compare_dir = {});

}  // namespace rameno::pipeline
