#include "rameno/mocap/name_match.hpp"

#include <algorithm>
#include <cctype>
#include <map>

namespace rameno::mocap {

std::string_view without_subject_prefix(std::string_view name) {
  const std::size_t colon = name.rfind(':');
  if (colon == std::string_view::npos || colon + 1 >= name.size()) return name;
  return name.substr(colon + 1);
}

std::string common_subject_prefix(const std::vector<std::string>& names) {
  std::map<std::string, std::size_t> count;
  for (const auto& n : names) {
    const std::string_view tail = without_subject_prefix(n);
    if (tail.size() == n.size()) continue;
    ++count[n.substr(0, n.size() - tail.size())];
  }
  for (const auto& [prefix, k] : count)
    if (2 * k > names.size()) return prefix;
  return {};
}

std::string fold_marker_name(std::string_view name) {
  std::string out;
  out.reserve(name.size());
  for (const char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c)) out += static_cast<char>(std::tolower(c));
  }
  return out;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  // d[i][j]: distance between a's first i and b's first j characters; three rows suffice.
  std::vector<std::size_t> prev2(m + 1), prev(m + 1), cur(m + 1);
  for (std::size_t j = 0; j <= m; ++j) prev[j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) cur[j] = std::min(cur[j], prev2[j - 2] + 1);
    }
    prev2.swap(prev);
    prev.swap(cur);
  }
  return prev[m];
}

namespace {

// Lower case, "right" -> "r" and "left" -> "l".
std::string side_folded(std::string_view name) {
  std::string s;
  for (const char ch : name) s += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  for (const auto& [word, letter] : {std::pair<std::string_view, char>{"right", 'r'}, {"left", 'l'}})
    for (std::size_t at; (at = s.find(word)) != std::string::npos;) s.replace(at, word.size(), 1, letter);
  return s;
}

}  // namespace

bool mirrored_names(std::string_view a, std::string_view b) {
  const std::string x = side_folded(a), y = side_folded(b);
  if (x.size() != y.size()) return false;
  std::size_t differing = 0;
  bool sides = true;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] == y[i]) continue;
    ++differing;
    sides = sides && ((x[i] == 'r' && y[i] == 'l') || (x[i] == 'l' && y[i] == 'r'));
  }
  return differing == 1 && sides;
}

std::vector<std::string> near_names(std::string_view name, const std::vector<std::string>& candidates,
                                    std::size_t limit) {
  const std::string folded = fold_marker_name(name);
  struct Near {
    std::size_t distance, order;
  };
  std::vector<Near> found;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const std::string& c = candidates[i];
    if (c == name || mirrored_names(c, name)) continue;
    const std::string fc = fold_marker_name(c);
    if (fc.empty() || folded.empty()) continue;
    const std::size_t allowed = std::max<std::size_t>(1, std::min(fc.size(), folded.size()) / 4);
    // Folded-equal names (case, separators) come first: distance 0 before any typo.
    const std::size_t d = fc == folded ? 0 : edit_distance(fc, folded) + 1;
    if (d == 0 || d - 1 <= allowed) found.push_back(Near{d, i});
  }
  std::stable_sort(found.begin(), found.end(), [](const Near& x, const Near& y) { return x.distance < y.distance; });
  std::vector<std::string> out;
  for (const auto& f : found) {
    if (out.size() >= limit || f.distance > found.front().distance) break;
    if (std::find(out.begin(), out.end(), candidates[f.order]) == out.end()) out.push_back(candidates[f.order]);
  }
  return out;
}

std::string did_you_mean(const std::vector<std::string>& candidates) {
  if (candidates.empty()) return {};
  std::string out = "; did you mean ";
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (i) out += i + 1 == candidates.size() ? " or " : ", ";
    out += candidates[i];
  }
  return out + "?";
}

}  // namespace rameno::mocap
