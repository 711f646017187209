#include "rameno/eval/experiment.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace rameno::eval {
namespace {

// The thesis's tables 9.1–9.6 (chapter 9), columns ABD, FLX, EX, IN, as printed there (decimal
// commas, hyphens); thesis_cell() rewrites them in format_cell's style.
struct ThesisRow {
  const char* table;
  const char* configuration;
  std::array<const char*, 4> cells;
};
constexpr ThesisRow kThesis[] = {
    {"9.1", "D", {"1,8 (1-3)", "2 (1-6)", "6,3 (1-31)", "6 (1-31)"}},
    {"9.1", "EL", {"3,2 (1-24)", "3 (1-15)", "13,5 (2-164)", "11,4 (1-81)"}},
    {"9.1", "EM", {"3,7 (1-35)", "2,7 (1-10)", "7,8 (1-61)", "8 (1-32)"}},
    {"9.2", "ELEMD", {"149 (2-N) 8", "68 (2-N) 3", "143 (3-N) 6", "152 (1-N) 5"}},
    {"9.2", "EMEL", {"14 (1-323)", "21 (2-412)", "42 (1-N) 1", "52 (3-888)"}},
    {"9.2", "DEM", {"25 (1-310)", "36 (2-747)", "50 (2-N) 1", "89 (2-N) 3"}},
    {"9.2", "DEL", {"269 (1-N) 23", "256 (1-N) 21", "243 (2-N) 14", "284 (1-N) 17"}},
    {"9.3", "ELEMD", {"125 (2-N) 3", "49 (3-N) 2", "153 (4-N) 6", "146 (3-N) 5"}},
    {"9.3", "EMELD", {"121 (2-N) 3", "62 (3-N) 1", "171 (4-N) 4", "235 (2-N) 8"}},
    {"9.3", "DELEM", {"93 (1-N) 3", "53 (3-N) 2", "147 (3-N) 6", "168 (2-N) 4"}},
    {"9.3", "DEMEL", {"118 (1-N) 4", "49 (2-N) 1", "306 (4-N) 9", "238 (2-N) 3"}},
    {"9.3", "EMDEL", {"82 (4-N) 2", "38 (2-N) 1", "132 (4-N) 5", "134 (2-N) 4"}},
    {"9.3", "ELDEM", {"126 (2-N) 3", "75 (2-N) 4", "286 (4-N) 7", "216 (4-N) 8"}},
    {"9.3", "EMEL", {"58 (2-N) 1", "17 (2-406)", "70 (3-N) 1", "34 (2-247)"}},
    {"9.3", "ELEM", {"15 (1-78)", "24 (3-648)", "79 (3-N) 3", "45 (4-968)"}},
    {"9.3", "DEM", {"84 (1-N) 2", "36 (2-N) 1", "56 (2-N) 1", "89 (2-N) 3"}},
    {"9.3", "EMD", {"57 (2-563)", "22 (2-638)", "55 (4-723)", "102 (2-N) 3"}},
    {"9.3", "DEL", {"113 (1-N) 3", "108 (2-N) 4", "101 (2-N) 2", "190 (1-N) 10"}},
    {"9.3", "ELD", {"73 (1-360)", "100 (1-N) 5", "156 (3-N) 11", "121 (2-N) 3"}},
    {"9.4", "D", {"488 (1-N) 55", "393 (1-N) 44", "313 (1-N) 35", "462 (1-N) 52"}},
    {"9.4", "EL", {"500,6 (1-N) 56", "429 (1-N) 48", "305 (1-N) 34", "411,7 (1-N) 46"}},
    {"9.4", "EM", {"385 (1-N) 42", "385,5 (1-N) 43", "271 (1-N) 30", "342 (1-N) 38"}},
    {"9.5", "ELEMD", {"749 (2-N) 84", "471 (2-N) 52", "468 (3-N) 52", "632 (1-N) 69"}},
    {"9.5", "EMEL", {"553 (1-N) 61", "394 (2-N) 43", "343 (2-N) 38", "520 (3-N) 57"}},
    {"9.5", "DEM", {"624 (1-N) 70", "481 (2-N) 51", "410 (3-N) 46", "590 (3-N) 65"}},
    {"9.5", "DEL", {"561 (1-N) 63", "467 (1-N) 52", "551 (2-N) 61", "752 (1-N) 82"}},
    {"9.6", "ELEMD", {"569 (2-N) 63", "567 (5-N) 60", "446 (5-N) 48", "812 (5-N) 87"}},
    {"9.6", "EMELD", {"651 (2-N) 71", "435 (2-N) 46", "586 (4-N) 51", "857 (2-N) 94"}},
    {"9.6", "DELEM", {"573 (1-N) 64", "545 (2-N) 58", "420 (3-N) 44", "818 (6-N) 88"}},
    {"9.6", "DEMEL", {"594 (1-N) 64", "526 (4-N) 54", "600 (4-N) 51", "842 (4-N) 91"}},
    {"9.6", "EMDEL", {"598 (3-N) 66", "444 (2-N) 47", "429 (4-N) 46", "734 (2-N) 79"}},
    {"9.6", "ELDEM", {"695 (3-N) 75", "490 (2-N) 51", "614 (5-N) 52", "842 (5-N) 91"}},
    {"9.6", "EMEL", {"548 (2-N) 61", "399 (2-N) 44", "360 (3-N) 40", "571 (2-N) 63"}},
    {"9.6", "ELEM", {"616 (2-N) 69", "623 (3-N) 69", "369 (4-N) 41", "680 (3-N) 76"}},
    {"9.6", "DEM", {"602 (1-N) 66", "658 (4-N) 71", "423 (4-N) 47", "788 (4-N) 86"}},
    {"9.6", "EMD", {"586 (4-N) 65", "449 (2-N) 49", "424 (3-N) 47", "707 (2-N) 77"}},
    {"9.6", "DEL", {"573 (1-N) 59", "463 (1-N) 52", "397 (2-N) 44", "621 (1-N) 68"}},
    {"9.6", "ELD", {"525 (1-N) 59", "414 (1-N) 46", "384 (3-N) 40", "627 (2-N) 69"}},
};
constexpr std::array<std::string_view, 4> kThesisTrials = {"ABD", "FLX", "EX", "IN"};

// "ELEMD" -> {"EL", "EM", "D"}.
Configuration config(const char* name) {
  Configuration c;
  c.name = name;
  std::string_view s(name);
  while (!s.empty()) {
    if (s.substr(0, 2) == "EL" || s.substr(0, 2) == "EM") {
      c.effectors.emplace_back(s.substr(0, 2));
      s.remove_prefix(2);
    } else {
      c.effectors.emplace_back(s.substr(0, 1));
      s.remove_prefix(1);
    }
  }
  return c;
}

std::vector<Configuration> configs(std::initializer_list<const char*> names) {
  std::vector<Configuration> out;
  for (const char* n : names) out.push_back(config(n));
  return out;
}

std::vector<Series> make_series() {
  const auto single = configs({"D", "EL", "EM"});
  const auto averaging = configs({"ELEMD", "EMEL", "DEM", "DEL"});
  // The thesis's row order of tables 9.3 and 9.6: the six orders of three, then the six pairs.
  const auto sequential = configs({"ELEMD", "EMELD", "DELEM", "DEMEL", "EMDEL", "ELDEM", "EMEL", "ELEM", "DEM", "EMD",
                                   "DEL", "ELD"});
  std::vector<Series> out;
  auto add = [&](std::string id, std::string title, ik::MultiEffector mode, std::string method,
                 anatomy::ShoulderModel stiffness, std::optional<bool> limits, const std::vector<Configuration>& rows,
                 std::string thesis, std::string note) {
    out.push_back(Series{std::move(id), std::move(title), mode, std::move(method), stiffness, limits, rows,
                         std::move(thesis), std::move(note)});
  };
  using M = ik::MultiEffector;
  using S = anatomy::ShoulderModel;
  add("9.1", "single end effector, no limits", M::sequential, "single", S::none, false, single, "9.1", "");
  add("9.2", "averaging, no limits", M::averaging, "averaging", S::none, false, averaging, "9.2", "");
  add("9.3", "sequential, no limits", M::sequential, "sequential", S::none, false, sequential, "9.3", "");
  add("9.4", "single end effector, rotation limits", M::sequential, "single", S::none, true, single, "9.4", "");
  add("9.5", "averaging, rotation limits", M::averaging, "averaging", S::none, true, averaging, "9.5", "");
  add("9.6", "sequential, rotation limits", M::sequential, "sequential", S::none, true, sequential, "9.6", "");
  const std::string m1 =
      "The thesis prints no table (§9.3.2): with one EE \"very similar to table 9.4\", with several \"similar to "
      "tables 9.5 and 9.6, slightly worse\".";
  const std::string m2 =
      "The thesis prints no table (§9.3.2): with one EE \"would correspond to table 9.1\", failures only in EX and IN; "
      "with several EEs \"noticeably worse\", closer to tables 9.5 and 9.6, pairs much better than triples.";
  add("model1-9.1", "shoulder model 1 (limits + every dependency), single end effector", M::sequential, "single",
      S::model1, std::nullopt, single, "", m1);
  add("model1-9.2", "shoulder model 1, averaging", M::averaging, "averaging", S::model1, std::nullopt, averaging, "", m1);
  add("model1-9.3", "shoulder model 1, sequential", M::sequential, "sequential", S::model1, std::nullopt, sequential, "", m1);
  add("model2-9.1", "shoulder model 2 (GH-driven dependencies, no limits), single end effector", M::sequential, "single",
      S::model2, std::nullopt, single, "", m2);
  add("model2-9.2", "shoulder model 2, averaging", M::averaging, "averaging", S::model2, std::nullopt, averaging, "", m2);
  add("model2-9.3", "shoulder model 2, sequential", M::sequential, "sequential", S::model2, std::nullopt, sequential, "", m2);
  return out;
}

}  // namespace

ik::FrameSelection thesis_frames() {
  ik::FrameSelection s;
  s.start = 80;
  s.stop = 1200;
  s.step = 10;
  return s;
}

const std::vector<Series>& thesis_series() {
  static const std::vector<Series> series = make_series();
  return series;
}

std::optional<std::vector<const Series*>> select_series(std::string_view list, std::string* why) {
  std::vector<const Series*> out;
  const auto& all = thesis_series();
  auto add = [&](const Series* s) {
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  };
  std::size_t pos = 0;
  bool any = false;
  while (pos <= list.size()) {
    const std::size_t comma = std::min(list.find(',', pos), list.size());
    std::string_view item = list.substr(pos, comma - pos);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    pos = comma + 1;
    if (item.empty()) continue;
    any = true;
    bool found = false;
    for (const auto& s : all) {
      const bool prefix = s.id.size() > item.size() && s.id.compare(0, item.size(), item) == 0 && s.id[item.size()] == '-';
      if (item == "all" || s.id == item || prefix) {
        add(&s);
        found = true;
      }
    }
    if (!found) {
      if (why) {
        *why = "unknown series \"" + std::string(item) + "\" (all, or one of:";
        for (const auto& s : all) *why += " " + s.id;
        *why += ", model1, model2)";
      }
      return std::nullopt;
    }
  }
  if (!any) {
    if (why) *why = "no series named";
    return std::nullopt;
  }
  // In protocol order, whatever the order asked.
  std::sort(out.begin(), out.end());
  return out;
}

std::optional<std::string> thesis_cell(std::string_view table, std::string_view configuration, std::string_view trial) {
  const auto t = std::find(kThesisTrials.begin(), kThesisTrials.end(), trial);
  if (t == kThesisTrials.end()) return std::nullopt;
  for (const auto& row : kThesis) {
    if (table != row.table || configuration != row.configuration) continue;
    std::string out;
    for (const char* c = row.cells[static_cast<std::size_t>(t - kThesisTrials.begin())]; *c; ++c) {
      if (*c == ',') out += '.';
      else if (*c == '-') out += "\u2013";
      else out += *c;
    }
    return out;
  }
  return std::nullopt;
}

Cell make_cell(std::span<const FrameOutcome> frames, int cap) {
  Cell c;
  c.frames = frames.size();
  if (frames.empty()) return c;
  double sum = 0.0;
  c.min = cap;
  c.max = 0;
  for (const auto& f : frames) {
    const int it = f.converged ? std::min(f.iterations, cap) : cap;
    if (!f.converged) ++c.failed;
    sum += it;
    c.min = std::min(c.min, it);
    c.max = std::max(c.max, it);
  }
  c.mean = sum / static_cast<double>(frames.size());
  return c;
}

std::string format_mean(double mean) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f", mean);
  std::string s = buf;
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s;
}

std::string format_cell(const Cell& c) {
  if (c.frames == 0) return "-";
  const std::string head = format_mean(c.mean) + " (" + std::to_string(c.min) + "\u2013";
  if (c.failed > 0) return head + "N) " + std::to_string(c.failed);
  return head + std::to_string(c.max) + ")";
}

std::string_view limits_name(std::optional<bool> limits) { return !limits ? "auto" : *limits ? "on" : "off"; }

}  // namespace rameno::eval
