// `rameno experiment` (the thesis's chapter 9 protocol, docs/EXPERIMENTS.md): the table cells as
// the thesis writes them, its frame selection, and a small end-to-end run whose tables.md,
// results.json, per-frame CSVs and SVG agree with one another; and the realism block of
// `rameno solve`'s summary.json.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rameno/eval/experiment.hpp"
#include "rameno/io/marker_file.hpp"
#include "cli_support.hpp"

namespace fs = std::filesystem;
using rameno::clitest::TempDir;
using rameno::clitest::run;
using rameno::clitest::slurp;

namespace {

const std::string kTrials = std::string(RAMENO_DATA_DIR) + "/trials/synthetic/";

std::vector<std::string> split(const std::string& line, char sep = ',') {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

using rameno::eval::Cell;
using rameno::eval::FrameOutcome;

TEST(ExperimentCells, AreWrittenAsTheThesisWritesThem) {
  // Three frames converged in 1, 2 and 3 iterations: mean 2, no ".0".
  std::vector<FrameOutcome> f{{1, true}, {2, true}, {3, true}};
  EXPECT_EQ(rameno::eval::format_cell(rameno::eval::make_cell(f)), "2 (1\u20133)");
  // Means keep one decimal: (1 + 2 + 2 + 2) / 4 = 1.75 -> 1.8 (table 9.1's "1,8 (1-3)").
  f = {{1, true}, {2, true}, {2, true}, {3, true}, {1, true}};
  EXPECT_EQ(rameno::eval::format_cell(rameno::eval::make_cell(f)), "1.8 (1\u20133)");
  // Failed frames count at the cap in the mean, the maximum is N and their number follows:
  // (2 + 10 + 1000 + 1000) / 4 = 503.
  f = {{2, true}, {10, true}, {1000, false}, {1000, false}};
  Cell c = rameno::eval::make_cell(f);
  EXPECT_EQ(c.failed, 2u);
  EXPECT_DOUBLE_EQ(c.mean, 503.0);
  EXPECT_EQ(c.min, 2);
  EXPECT_EQ(c.max, 1000);
  EXPECT_EQ(rameno::eval::format_cell(c), "503 (2\u2013N) 2");
  // A failure is counted at the cap whatever iteration count the solver reported for it.
  f = {{5, true}, {37, false}};
  c = rameno::eval::make_cell(f);
  EXPECT_DOUBLE_EQ(c.mean, 502.5);
  EXPECT_EQ(rameno::eval::format_cell(c), "502.5 (5\u2013N) 1");
  // A frame that converged at the cap is not a failure.
  f = {{1000, true}, {4, true}};
  EXPECT_EQ(rameno::eval::format_cell(rameno::eval::make_cell(f)), "502 (4\u20131000)");
  EXPECT_EQ(rameno::eval::format_mean(500.64), "500.6");
  EXPECT_EQ(rameno::eval::format_mean(6.0), "6");
}

TEST(ExperimentCells, TheThesisValuesAreItsTables) {
  // Table 9.1, D on ABD; table 9.4, EL on ABD; table 9.3, the last row on IN.
  EXPECT_EQ(rameno::eval::thesis_cell("9.1", "D", "ABD").value(), "1.8 (1\u20133)");
  EXPECT_EQ(rameno::eval::thesis_cell("9.4", "EL", "ABD").value(), "500.6 (1\u2013N) 56");
  EXPECT_EQ(rameno::eval::thesis_cell("9.3", "ELD", "IN").value(), "121 (2\u2013N) 3");
  EXPECT_FALSE(rameno::eval::thesis_cell("9.1", "ELEMD", "ABD"));
  EXPECT_FALSE(rameno::eval::thesis_cell("9.1", "D", "OTHER"));
}

TEST(ExperimentProtocol, SeriesAndConfigurations) {
  const auto& all = rameno::eval::thesis_series();
  ASSERT_EQ(all.size(), 12u);
  std::map<std::string, std::size_t> rows;
  for (const auto& s : all) rows[s.id] = s.configurations.size();
  EXPECT_EQ(rows["9.1"], 3u);
  EXPECT_EQ(rows["9.2"], 4u);
  EXPECT_EQ(rows["9.3"], 12u);  // the six orders of three and the six ordered pairs
  EXPECT_EQ(rows["9.6"], 12u);
  EXPECT_EQ(rows["model2-9.3"], 12u);
  const auto& seq = all[2];
  for (const auto& c : seq.configurations) {
    EXPECT_GE(c.effectors.size(), 2u);
    std::string joined;
    for (const auto& e : c.effectors) joined += e;
    EXPECT_EQ(joined, c.name);
  }
  std::string why;
  auto sel = rameno::eval::select_series("model1", &why);
  ASSERT_TRUE(sel) << why;
  EXPECT_EQ(sel->size(), 3u);
  sel = rameno::eval::select_series("9.4, 9.1", &why);
  ASSERT_TRUE(sel) << why;
  ASSERT_EQ(sel->size(), 2u);
  EXPECT_EQ((*sel)[0]->id, "9.1");  // protocol order
  EXPECT_EQ(rameno::eval::select_series("all")->size(), 12u);
  EXPECT_FALSE(rameno::eval::select_series("9.7", &why));
  EXPECT_NE(why.find("9.7"), std::string::npos);
}

TEST(ExperimentProtocol, TheFrameSelectionIs113FramesFrom80To1200) {
  rameno::io::MarkerFileOptions o;
  auto trial = rameno::io::read_marker_file(kTrials + "ABD.tsv", o);
  ASSERT_TRUE(trial.ok()) << trial.error().to_string();
  ASSERT_EQ(trial->frame_count(), 1400u);
  const auto picked = rameno::eval::thesis_frames().pick(*trial);
  ASSERT_EQ(picked.size(), 113u);
  EXPECT_EQ(trial->frame_numbers[picked.front()], 80);
  EXPECT_EQ(trial->frame_numbers[picked.back()], 1200);
  for (std::size_t i = 1; i < picked.size(); ++i)
    EXPECT_EQ(trial->frame_numbers[picked[i]] - trial->frame_numbers[picked[i - 1]], 10);
  // The same selection as the command line's --frames 80:1200:10.
  const auto parsed = rameno::ik::FrameSelection::parse(rameno::eval::kThesisFrames);
  ASSERT_TRUE(parsed);
  EXPECT_EQ(parsed->pick(*trial), picked);
}

TEST(ExperimentCli, OneSeriesEndToEnd) {
  TempDir dir("experiment");
  const fs::path out = dir.path / "out";
  std::string text;
  ASSERT_EQ(run("experiment " + kTrials + "ABD.tsv " + kTrials + "FLX.tsv --series 9.2 --threads 2 -o " + out.string(), &text), 0)
      << text;
  EXPECT_NE(text.find("[4/4] 9.2 DEL"), std::string::npos) << text;  // progress on stderr

  const nlohmann::json j = nlohmann::json::parse(slurp(out / "results.json"));
  EXPECT_EQ(j["protocol"]["frames"], "80:1200:10");
  EXPECT_EQ(j["protocol"]["max_iterations"], 1000);
  ASSERT_EQ(j["trials"].size(), 2u);
  EXPECT_EQ(j["trials"][0]["name"], "ABD");
  EXPECT_EQ(j["trials"][1]["name"], "FLX");
  EXPECT_EQ(j["trials"][0]["frames_selected"], 113);
  ASSERT_EQ(j["series"].size(), 1u);
  const auto& s = j["series"][0];
  EXPECT_EQ(s["id"], "9.2");
  ASSERT_EQ(s["configurations"].size(), 4u);

  const std::string md = slurp(out / "tables.md");
  EXPECT_NE(md.find("## Series 9.2"), std::string::npos);
  EXPECT_NE(md.find("| configuration | ABD | ABD *thesis* | FLX | FLX *thesis* |"), std::string::npos) << md;

  for (const auto& conf : s["configurations"]) {
    // The per-frame CSV gives back every cell.
    const std::string csv = slurp(out / conf["csv"].get<std::string>());
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    const auto header = split(line);
    ASSERT_EQ(header[0], "trial");
    ASSERT_EQ(header[5], "counted_iterations");
    std::map<std::string, std::vector<FrameOutcome>> per_trial;
    while (std::getline(in, line)) {
      const auto f = split(line);
      ASSERT_EQ(f.size(), header.size()) << line;
      per_trial[f[0]].push_back({std::stoi(f[3]), f[4] == "1"});
      if (f[4] == "1") EXPECT_EQ(f[3], f[5]);
      else EXPECT_EQ(f[5], "1000");
    }
    for (const std::string trial : {"ABD", "FLX"}) {
      const auto& cell = conf["cells"][trial];
      const Cell c = rameno::eval::make_cell(per_trial[trial]);
      EXPECT_EQ(per_trial[trial].size(), 113u);
      EXPECT_EQ(cell["frames"], 113);
      EXPECT_EQ(cell["failed"].get<std::size_t>(), c.failed) << conf["name"] << " " << trial;
      EXPECT_NEAR(cell["mean"].get<double>(), c.mean, 1e-9);
      EXPECT_EQ(cell["min"].get<int>(), c.min);
      EXPECT_EQ(cell["max"].get<int>(), c.max);
      EXPECT_EQ(cell["text"].get<std::string>(), rameno::eval::format_cell(c));
      // The thesis's value beside ours, and both in tables.md's row.
      const auto thesis = rameno::eval::thesis_cell("9.2", conf["name"].get<std::string>(), trial);
      ASSERT_TRUE(thesis);
      EXPECT_EQ(cell["thesis"], *thesis);
      EXPECT_NE(md.find(cell["text"].get<std::string>() + " | " + *thesis), std::string::npos);
      // Realism of every cell, with the truth of the bundled trials.
      const auto& r = cell["realism"];
      ASSERT_TRUE(r.is_object());
      EXPECT_EQ(r["frames"], 113);
      EXPECT_GE(r["scapula_upward_rotation_err_deg"]["rms"].get<double>(), 0.0);
      EXPECT_LE(r["scapula_upward_rotation_err_deg"]["rms"].get<double>(), 180.0);
      ASSERT_TRUE(r["truth"].is_object());
      EXPECT_EQ(r["truth"]["frames"], 113);
      EXPECT_GT(r["truth"]["ts_error_mm"]["rms"].get<double>(), 0.0);
      ASSERT_TRUE(r["ts_off_thorax_mm"].is_object());
    }
  }
  // The plot: an SVG with axes, ticks, a legend naming every configuration, one line each.
  for (const std::string trial : {"ABD", "FLX"}) {
    const std::string svg = slurp(out / "plots" / (trial + "-9.2.svg"));
    EXPECT_EQ(svg.rfind("<svg", 0), 0u);
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
    EXPECT_NE(svg.find("frame number"), std::string::npos);
    EXPECT_NE(svg.find(">1000<"), std::string::npos);
    EXPECT_NE(svg.find(">1200<"), std::string::npos);
    std::size_t lines = 0;
    for (std::size_t p = svg.find("<polyline"); p != std::string::npos; p = svg.find("<polyline", p + 1)) ++lines;
    EXPECT_EQ(lines, 4u);
    for (const char* name : {">ELEMD<", ">EMEL<", ">DEM<", ">DEL<"}) EXPECT_NE(svg.find(name), std::string::npos) << name;
  }
}

TEST(ExperimentCli, BadUsage) {
  TempDir dir("experiment-usage");
  std::string text;
  EXPECT_EQ(run("experiment " + kTrials + "ABD.tsv --series 9.9 -o " + dir.path.string(), &text), 2) << text;
  EXPECT_NE(text.find("9.9"), std::string::npos);
  EXPECT_EQ(run("experiment " + kTrials + "ABD.tsv --protocol other -o " + dir.path.string(), &text), 2) << text;
  EXPECT_EQ(run("experiment " + kTrials + "ABD.tsv " + kTrials + "ABD.tsv -o " + dir.path.string(), &text), 2) << text;
}

TEST(SolveRealism, SummaryJsonHasARealismBlock) {
  TempDir dir("solve-realism");
  std::string text;
  ASSERT_EQ(run("solve " + kTrials + "ABD.tsv --model " + kTrials + "ABD.subject.x3d --frames 80:1200:50 -o " +
                    dir.path.string(),
                &text),
            0)
      << text;
  EXPECT_NE(text.find("realism ("), std::string::npos) << text;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir.path / "summary.json"));
  ASSERT_TRUE(j.contains("realism")) << j.dump(2);
  const auto& r = j["realism"];
  EXPECT_EQ(r["rhythm"], "combined");
  for (const char* k : {"scapula_protraction_err_deg", "scapula_upward_rotation_err_deg", "scapula_tilt_err_deg",
                        "clavicle_elevation_err_deg", "clavicle_retraction_err_deg", "ts_off_thorax_mm", "ai_off_thorax_mm",
                        "ts_from_rhythm_mm", "ai_from_rhythm_mm"}) {
    ASSERT_TRUE(r[k].is_object()) << k;
    EXPECT_LE(std::abs(r[k]["mean"].get<double>()), r[k]["rms"].get<double>() + 1e-9) << k;
    EXPECT_LE(r[k]["rms"].get<double>(), r[k]["max"].get<double>() + 1e-9) << k;
  }
  EXPECT_EQ(r["frames"], j["frames"]);
  ASSERT_TRUE(r["truth"].is_object());
  EXPECT_EQ(r["truth"]["frames"], j["frames"]);
  // The truth block of the solve and the realism's truth errors measure TS the same way.
  ASSERT_TRUE(j.contains("truth"));
  EXPECT_NEAR(r["truth"]["ts_error_mm"]["rms"].get<double>(), j["truth"]["ts_error_mm"].get<double>(), 1e-6);
  const auto& e = r["thorax_ellipsoid"];
  ASSERT_TRUE(e.is_object());
  for (int i = 0; i < 3; ++i) EXPECT_GT(e["radii_mm"][i].get<double>(), 50.0);
}

}  // namespace
