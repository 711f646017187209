#include "rameno/pipeline/viewer_page.hpp"

#include <filesystem>

#include "rameno/io/result.hpp"
#include "rameno/report/viewer_page.hpp"

namespace rameno::pipeline {

std::string viewer_motion_path(const std::string& solve_dir) {
  return (std::filesystem::path(solve_dir) / "motion.json").string();
}

Result<std::string> make_viewer_page(const std::string& solve_dir, const std::string& template_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(solve_dir, ec))
    return ParseError{{}, 0, 0, {},
                      solve_dir + ": no such folder (give the -o folder of rameno solve … --format csv,json -o " +
                          solve_dir + ")"};
  if (!fs::is_directory(solve_dir, ec))
    return ParseError{{}, 0, 0, {}, solve_dir + " is a file, not a folder (give the -o folder of rameno solve, which holds motion.json)"};
  const std::string motion_path = viewer_motion_path(solve_dir);
  auto motion = io::read_file_bytes(motion_path, std::uint64_t{1} << 30);
  if (!motion.ok()) {
    if (!fs::exists(motion_path, ec))
      return ParseError{{}, 0, 0, {},
                        solve_dir + " holds no motion.json: write it with rameno solve … --format csv,json -o " +
                            solve_dir};
    return motion.error();
  }
  auto tpl = io::read_file_bytes(template_path);
  if (!tpl.ok()) return tpl.error();
  return report::viewer_page(*motion, motion_path, *tpl, template_path);
}

}  // namespace rameno::pipeline
