#include "rameno/report/outliers.hpp"

#include <fmt/format.h>

namespace rameno::report {
namespace {

// A CSV field in quotes, quotes inside doubled (RFC 4180).
std::string quoted_field(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

const char* action_of(const mocap::OutlierRun& run, const mocap::OutlierOptions& o) {
  if (run.reason != mocap::OutlierReason::swap) return "gap";
  if (run.repaired) return "swapped-back";
  return o.swaps == mocap::SwapAction::gap ? "gap" : "kept";
}

}  // namespace

std::string outlier_csv(const mocap::OutlierReport& r, const mocap::MarkerTrial& t) {
  std::string s = "marker,partner,first_frame,last_frame,frames,reason,action,detail\n";
  for (const auto& run : r.runs)
    s += fmt::format("{},{},{},{},{},{},{},{}\n", quoted_field(t.marker_names[run.marker]),
                     run.partner ? quoted_field(t.marker_names[*run.partner]) : std::string(),
                     t.frame_numbers[run.first], t.frame_numbers[run.last], run.frames(), mocap::to_string(run.reason),
                     action_of(run, r.options), quoted_field(run.detail));
  return s;
}

}  // namespace rameno::report
