#include "rameno/pipeline/viewer_page.hpp"

#include <filesystem>
#include <optional>

#include "rameno/io/result.hpp"
#include "rameno/report/viewer_page.hpp"

namespace rameno::pipeline {

std::string viewer_motion_path(const std::string& solve_dir) {
  return (std::filesystem::path(solve_dir) / "motion.json").string();
}

namespace {

// The motion.json of a solve folder, or what is wrong with the folder.
Result<std::string> read_motion(const std::string& solve_dir) {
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
  return motion;
}

}  // namespace

Result<std::string> make_viewer_page(const std::string& solve_dir, const std::string& template_path,
                                     const std::string& compare_dir) {
  auto motion = read_motion(solve_dir);
  if (!motion.ok()) return motion.error();
  std::optional<std::string> compare;
  if (!compare_dir.empty()) {
    auto b = read_motion(compare_dir);
    if (!b.ok()) return b.error();
    compare = std::move(*b);
  }
  auto tpl = io::read_file_bytes(template_path);
  if (!tpl.ok()) return tpl.error();
  return report::viewer_page(*motion, viewer_motion_path(solve_dir), *tpl, template_path,
                             compare ? &*compare : nullptr, viewer_motion_path(compare_dir));
}

}  // namespace rameno::pipeline
