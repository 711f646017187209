#include "rameno/report/export.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/synthetic_solve.hpp"
#include "rameno/io/bvh.hpp"
#include "rameno/io/hanim.hpp"

namespace rameno::report {
namespace {

using namespace rameno::io;     // the formats under test
using namespace rameno::model;  // Motion and its curves

namespace fs = std::filesystem;

TEST(ExportFormats, ParseNamesAndRejectUnknownOnes) {
  auto f = parse_export_formats("csv, X3D,bvh,x3d");
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, (std::vector<ExportFormat>{ExportFormat::csv, ExportFormat::x3d, ExportFormat::bvh}));
  EXPECT_EQ(parse_export_formats("all")->size(), 7u);
  std::string why;
  EXPECT_FALSE(parse_export_formats("csv,fbx", &why));
  EXPECT_NE(why.find("fbx"), std::string::npos);
  EXPECT_FALSE(parse_export_formats("csv,,x3d", &why));
  EXPECT_EQ(export_file_name(ExportFormat::sites), "sites.csv");
  EXPECT_EQ(parse_site_spheres("Scapula"), SiteSpheres::scapula);
  EXPECT_FALSE(parse_site_spheres("some"));
}

TEST(WriteExports, WritesEveryChosenFileAndReportsTheReduction) {
  static const testing::SyntheticSolve sy(60);
  const SolveRecord rec = sy.record();
  const fs::path dir = fs::temp_directory_path() / ("rameno-export-test-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ExportOptions o;
  o.formats = *parse_export_formats("mot,x3d,wrl,bvh,json,sites");
  o.reduction.rotation_rad = 0.5 * 3.14159265358979 / 180.0;
  o.reduction.position_m = 0.001;
  ExportReport rep;
  ASSERT_TRUE(write_exports(dir.string(), rec, o, {}, &rep).ok());
  ASSERT_EQ(rep.files.size(), 6u);
  for (const auto& f : rep.files) {
    EXPECT_TRUE(fs::exists(f.path)) << f.path;
    EXPECT_EQ(fs::file_size(f.path), f.bytes);
  }
  ASSERT_TRUE(rep.scene);
  EXPECT_LT(rep.scene->rotation.keys, rep.scene->rotation.samples);
  EXPECT_NE(rep.summary().find("key reduction"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "angles.csv"));  // csv is write_solve_outputs' job
  EXPECT_TRUE(read_hanim((dir / "motion.x3d").string()).ok());
  EXPECT_TRUE(read_hanim((dir / "motion.wrl").string()).ok());
  auto b = read_bvh((dir / "motion.bvh").string());
  ASSERT_TRUE(b.ok()) << b.error().to_string();
  EXPECT_EQ(b->frame_count, 60u);

  // Smoothing: refused above Nyquist (50 Hz frames), applied below, and reported.
  o.smooth_hz = 30.0;
  const auto e = write_exports(dir.string(), rec, o);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().to_string().find("half the frame rate"), std::string::npos) << e.error().to_string();
  // The chain solve of this trial flips the shoulder between two frames: smoothing would smear it,
  // and is refused with the default bound (an argument error naming the joint), applied with 180°.
  o.smooth_hz = 6.0;
  const auto refused = write_exports(dir.string(), rec, o);
  ASSERT_FALSE(refused.ok());
  EXPECT_TRUE(refused.error().argument);
  EXPECT_NE(refused.error().to_string().find("would move the rotation of r_shoulder by"), std::string::npos)
      << refused.error().to_string();
  o.smooth_max_change_rad = 3.14159265358979;
  { const auto e6 = write_exports(dir.string(), rec, o, {}, &rep); ASSERT_TRUE(e6.ok()) << e6.error().to_string(); }
  EXPECT_GT(rep.smoothing->max_rotation_change_rad, 10.0 * 3.14159265358979 / 180.0);
  ASSERT_TRUE(rep.smoothing && rep.smoothing->applied);
  EXPECT_NE(rep.summary().find("smoothing: 6 Hz"), std::string::npos) << rep.summary();
  // It never writes over an input.
  o.formats = {ExportFormat::bvh};
  EXPECT_FALSE(write_exports(dir.string(), rec, o, {(dir / "motion.bvh").string()}).ok());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rameno::report
