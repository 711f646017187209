#include "rameno/mocap/outliers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace rameno::mocap {

const char* to_string(OutlierReason r) {
  switch (r) {
    case OutlierReason::non_finite: return "non-finite";
    case OutlierReason::absurd: return "absurd";
    case OutlierReason::swap: return "swap";
    case OutlierReason::speed: return "speed";
    case OutlierReason::jump: return "jump";
    case OutlierReason::rigidity: return "rigidity";
  }
  return "?";
}

const char* to_string(SwapAction a) {
  switch (a) {
    case SwapAction::swap_back: return "swap-back";
    case SwapAction::gap: return "gap";
    case SwapAction::keep: return "keep";
  }
  return "?";
}

namespace {

constexpr double kMadToSigma = 1.4826;   // MAD of a normal distribution times this is its sigma
constexpr std::size_t kStepWindow = 3;   // steps on each side whose median a step is compared with
constexpr std::size_t kMinGhostFrames = 5;
constexpr std::size_t kMinPairFrames = 10;  // frames a pair must be seen in to have a reference distance
constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

// Median of v (reordered); NaN when empty. The upper median for an even count: a robust scale
// needs no interpolation.
double median_of(std::vector<double>& v) {
  if (v.empty()) return kNotMeasured;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Median and 1.4826 MAD of v (reordered).
std::pair<double, double> median_and_spread(std::vector<double>& v) {
  const double med = median_of(v);
  for (double& x : v) x = std::abs(x - med);
  return {med, kMadToSigma * median_of(v)};
}

// Componentwise median of n (≤ 6) vectors: the usual mean of the two middle values for an even n.
Eigen::Vector3d median3(const std::array<Eigen::Vector3d, 2 * kStepWindow>& v, std::size_t n) {
  Eigen::Vector3d out;
  std::array<double, 2 * kStepWindow> c{};
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < n; ++i) c[i] = v[i][k];
    std::sort(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(n));
    out[k] = n % 2 ? c[n / 2] : 0.5 * (c[n / 2 - 1] + c[n / 2]);
  }
  return out;
}

enum class Edge : std::uint8_t { end, gap, jump, speed };
[[nodiscard]] bool is_break(Edge e) { return e == Edge::jump || e == Edge::speed; }

// A piece of one marker's trajectory between jumps, gaps and the trial's ends.
struct Piece {
  std::size_t first = 0, last = 0;
  Edge left = Edge::end, right = Edge::end;
  [[nodiscard]] std::size_t length() const { return last - first + 1; }
};

// Where a marker's group partners are: trial columns and the pair table of their distances.
struct GroupTable {
  std::vector<std::size_t> cols;
  std::vector<double> ref, tol;  // per pair (i < j, row-major upper triangle)
  std::vector<double> dist;      // frames x pairs, NaN where a marker is missing
  [[nodiscard]] std::size_t pairs() const { return ref.size(); }
  [[nodiscard]] std::size_t pair(std::size_t i, std::size_t j) const {
    if (i > j) std::swap(i, j);
    const std::size_t k = cols.size();
    return i * k - i * (i + 1) / 2 + (j - i - 1);
  }
};

class OutlierScan {
 public:
  OutlierScan(MarkerTrial& t, const OutlierOptions& o, OutlierReport& r)
      : t_(t), o_(o), r_(r), nf_(t.frame_count()), nm_(t.marker_count()),
        reason_(nf_ * nm_, kNone), size_(nf_ * nm_, 0.0) {}

  void coordinates();
  void swaps(GroupTable& g);
  void motion(std::size_t m, std::vector<Warning>* warnings);
  void rigidity(GroupTable& g);
  void distances(GroupTable& g) const;
  void runs();

 private:
  static constexpr std::uint8_t kNone = 0xff;
  [[nodiscard]] bool present(std::size_t f, std::size_t m) const { return !t_.is_gap(f, m); }
  void remove(std::size_t f, std::size_t m, OutlierReason why, double size);
  [[nodiscard]] double jump_threshold(std::size_t m);
  void cut_pieces(std::size_t m, double threshold);
  [[nodiscard]] Eigen::Vector3d velocity_at(std::size_t m, const Piece& p, bool at_end) const;
  struct Offset {
    double raw = 0.0;     // metres off the curve
    double excess = 0.0;  // less the room the curve needs
  };
  [[nodiscard]] Offset piece_offset(std::size_t m, const Piece& p, const Piece* before, const Piece* after);
  void judge_cluster(std::size_t m, std::size_t a, std::size_t b, double threshold);
  [[nodiscard]] bool swap_continues(std::size_t a, std::size_t b, std::size_t first, std::size_t last) const;
  void swap_run(std::size_t a, std::size_t b, std::size_t first, std::size_t last);

  MarkerTrial& t_;
  const OutlierOptions& o_;
  OutlierReport& r_;
  std::size_t nf_, nm_;
  std::vector<std::uint8_t> reason_;  // per sample: OutlierReason removed for, or kNone
  std::vector<double> size_;          // per sample: how far off it was (metres), for the report
  // Scratch reused across markers: steps, their departures, the pieces of one trajectory.
  std::vector<Eigen::Vector3d> step_;
  std::vector<double> departure_, scratch_;
  std::vector<std::uint8_t> has_;     // has_[f]: the step from f-1 to f is measured
  std::vector<Edge> edge_;            // edge_[f]: what lies between frame f-1 and f
  std::vector<Piece> pieces_;
  std::vector<std::uint8_t> state_;   // judge_cluster: each short piece undecided, real or a ghost
  std::vector<Offset> offset_;        // judge_cluster: how far each lies off
  std::vector<double> room_;          // piece_offset: per frame, the distance less the room
  std::vector<std::size_t> kept_jumps_;
};

void OutlierScan::remove(std::size_t f, std::size_t m, OutlierReason why, double size) {
  const std::size_t i = f * nm_ + m;
  reason_[i] = static_cast<std::uint8_t>(why);
  size_[i] = size;
  t_.positions[i] = MarkerTrial::gap();
  if (!t_.filled.empty()) t_.filled[i] = 0;
  ++r_.removed_by_reason[static_cast<std::size_t>(why)];
  ++r_.samples_removed;
  ++r_.removed_per_marker[m];
}

void OutlierScan::coordinates() {
  for (std::size_t f = 0; f < nf_; ++f)
    for (std::size_t m = 0; m < nm_; ++m) {
      const Eigen::Vector3d& p = t_.at(f, m);
      if (p.array().isNaN().all()) continue;  // a gap already
      ++r_.samples_checked;
      if (!p.allFinite()) remove(f, m, OutlierReason::non_finite, 0.0);
      else if (const double big = p.cwiseAbs().maxCoeff(); big > o_.max_abs_coordinate_m)
        remove(f, m, OutlierReason::absurd, big);
    }
}

// ---- segments: distances, swaps, rigidity ----------------------------------------------------

void OutlierScan::distances(GroupTable& g) const {
  const std::size_t k = g.cols.size(), np = k * (k - 1) / 2;
  g.dist.assign(nf_ * np, kNotMeasured);
  for (std::size_t f = 0; f < nf_; ++f)
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = i + 1; j < k; ++j)
        if (present(f, g.cols[i]) && present(f, g.cols[j]))
          g.dist[f * np + g.pair(i, j)] = (t_.at(f, g.cols[i]) - t_.at(f, g.cols[j])).norm();
  g.ref.assign(np, kNotMeasured);
  g.tol.assign(np, kNotMeasured);
  std::vector<double> v;
  v.reserve(nf_);
  for (std::size_t p = 0; p < np; ++p) {
    v.clear();
    for (std::size_t f = 0; f < nf_; ++f)
      if (const double d = g.dist[f * np + p]; std::isfinite(d)) v.push_back(d);
    if (v.size() < kMinPairFrames) continue;
    const auto [med, spread] = median_and_spread(v);
    g.ref[p] = med;
    g.tol[p] = std::max(o_.rigidity_tolerance_m, o_.rigidity_noise_factor * spread);
  }
}

// A pair is swapped in a frame when, with its two labels exchanged, every distance to the group's
// other markers seen there agrees with its reference, and as labelled at least one does not.
void OutlierScan::swaps(GroupTable& g) {
  const std::size_t k = g.cols.size(), np = g.pairs();
  // open[pair] = first frame of the run of swapped frames in progress, or npos.
  constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> open(np, npos);
  std::vector<std::uint8_t> taken(k);
  for (std::size_t f = 0; f <= nf_; ++f) {
    std::fill(taken.begin(), taken.end(), 0);
    for (std::size_t a = 0; a < k; ++a)
      for (std::size_t b = a + 1; b < k; ++b) {
        const std::size_t ab = g.pair(a, b);
        bool swapped = false;
        if (f < nf_ && !taken[a] && !taken[b]) {
          const double* d = &g.dist[f * np];
          bool broken = false, fits = true;
          std::size_t seen = 0;
          for (std::size_t c = 0; c < k && fits; ++c) {
            if (c == a || c == b) continue;
            const std::size_t ac = g.pair(a, c), bc = g.pair(b, c);
            if (!std::isfinite(d[ac]) || !std::isfinite(d[bc]) || !std::isfinite(g.ref[ac]) || !std::isfinite(g.ref[bc]))
              continue;
            ++seen;
            broken = broken || std::abs(d[ac] - g.ref[ac]) > g.tol[ac] || std::abs(d[bc] - g.ref[bc]) > g.tol[bc];
            fits = std::abs(d[bc] - g.ref[ac]) <= g.tol[ac] && std::abs(d[ac] - g.ref[bc]) <= g.tol[bc];
          }
          swapped = seen > 0 && broken && fits;
        }
        if (swapped) {
          taken[a] = taken[b] = 1;
          if (open[ab] == npos) open[ab] = f;
        } else if (open[ab] != npos) {
          if (swap_continues(g.cols[a], g.cols[b], open[ab], f - 1)) swap_run(g.cols[a], g.cols[b], open[ab], f - 1);
          open[ab] = npos;
        }
      }
  }
}

// A swap shows in time too: where the run begins and ends, each trajectory continues into the
// other's. Frames [first, last] of markers a and b pass when, at every edge of the run with both
// markers seen on either side, the exchanged continuation is less than half as long as the
// labelled one (a ghost near a marker of the pair can fake the distances of one frame, not this).
bool OutlierScan::swap_continues(std::size_t a, std::size_t b, std::size_t first, std::size_t last) const {
  auto edge_ok = [&](std::size_t before, std::size_t after) {
    if (!present(before, a) || !present(before, b) || !present(after, a) || !present(after, b)) return true;
    const double labelled = (t_.at(after, a) - t_.at(before, a)).norm() + (t_.at(after, b) - t_.at(before, b)).norm();
    const double exchanged = (t_.at(after, b) - t_.at(before, a)).norm() + (t_.at(after, a) - t_.at(before, b)).norm();
    return exchanged < 0.5 * labelled;
  };
  return (first == 0 || edge_ok(first - 1, first)) && (last + 1 >= nf_ || edge_ok(last, last + 1));
}

void OutlierScan::swap_run(std::size_t a, std::size_t b, std::size_t first, std::size_t last) {
  OutlierRun run;
  run.marker = a;
  run.partner = b;
  run.first = first;
  run.last = last;
  run.reason = OutlierReason::swap;
  run.repaired = o_.swaps == SwapAction::swap_back;
  run.detail = fmt::format("labels {} and {} exchanged (their distances to the segment's other markers fit only "
                           "swapped); {}",
                           t_.marker_names[a], t_.marker_names[b],
                           o_.swaps == SwapAction::swap_back ? "swapped back"
                           : o_.swaps == SwapAction::gap     ? "both made gaps"
                                                             : "left as they are");
  for (std::size_t f = first; f <= last; ++f) {
    if (o_.swaps == SwapAction::swap_back) {
      std::swap(t_.at(f, a), t_.at(f, b));
      if (!t_.filled.empty()) std::swap(t_.filled[f * nm_ + a], t_.filled[f * nm_ + b]);
      r_.samples_swapped += 2;
    } else if (o_.swaps == SwapAction::gap) {
      remove(f, a, OutlierReason::swap, 0.0);
      remove(f, b, OutlierReason::swap, 0.0);
    }
  }
  r_.runs.push_back(std::move(run));
}

// In each frame, the marker breaking the most pairs (at least two, and more than half of those
// it is seen in) is removed, and again with what remains.
void OutlierScan::rigidity(GroupTable& g) {
  const std::size_t k = g.cols.size(), np = g.pairs();
  std::vector<std::uint8_t> out(k);
  std::vector<std::size_t> broken(k), seen(k);
  std::vector<double> excess(k), worst(k);
  for (std::size_t f = 0; f < nf_; ++f) {
    const double* d = &g.dist[f * np];
    std::fill(out.begin(), out.end(), 0);
    for (;;) {
      std::fill(broken.begin(), broken.end(), 0);
      std::fill(seen.begin(), seen.end(), 0);
      std::fill(excess.begin(), excess.end(), 0.0);
      std::fill(worst.begin(), worst.end(), 0.0);
      for (std::size_t i = 0; i < k; ++i)
        for (std::size_t j = i + 1; j < k; ++j) {
          const std::size_t p = g.pair(i, j);
          if (out[i] || out[j] || !std::isfinite(d[p]) || !std::isfinite(g.ref[p])) continue;
          ++seen[i];
          ++seen[j];
          const double off = std::abs(d[p] - g.ref[p]);
          if (off <= g.tol[p]) continue;
          for (std::size_t x : {i, j}) {
            ++broken[x];
            excess[x] += off / g.tol[p];
            worst[x] = std::max(worst[x], off);
          }
        }
      std::size_t pick = k;
      for (std::size_t i = 0; i < k; ++i) {
        if (broken[i] < 2 || 2 * broken[i] <= seen[i]) continue;
        if (pick == k || broken[i] > broken[pick] || (broken[i] == broken[pick] && excess[i] > excess[pick])) pick = i;
      }
      if (pick == k) break;
      out[pick] = 1;
      remove(f, g.cols[pick], OutlierReason::rigidity, worst[pick]);
    }
  }
}

// ---- motion -------------------------------------------------------------------------------

// The jump threshold of marker m, metres: the floor the acceleration bound gives at this rate, or
// the marker's own noise, whichever is larger. Fills step_ and departure_.
double OutlierScan::jump_threshold(std::size_t m) {
  step_.assign(nf_, Eigen::Vector3d::Zero());
  departure_.assign(nf_, kNotMeasured);
  has_.assign(nf_, 0);
  for (std::size_t f = 1; f < nf_; ++f)
    if (present(f, m) && present(f - 1, m)) {
      step_[f] = t_.at(f, m) - t_.at(f - 1, m);
      has_[f] = 1;
    }
  std::array<Eigen::Vector3d, 2 * kStepWindow> around;
  scratch_.clear();
  for (std::size_t f = 1; f < nf_; ++f) {
    if (!has_[f]) continue;
    std::size_t n = 0;
    const std::size_t lo = f > kStepWindow ? f - kStepWindow : 1, hi = std::min(nf_ - 1, f + kStepWindow);
    for (std::size_t j = lo; j <= hi; ++j)
      if (j != f && has_[j]) around[n++] = step_[j];
    if (n < 2) continue;
    departure_[f] = (step_[f] - median3(around, n)).norm();
    scratch_.push_back(departure_[f]);
  }
  const double dt = 1.0 / t_.rate_hz;
  const double floor_m = o_.max_acceleration_m_s2 * dt * dt;
  if (scratch_.empty()) return floor_m;
  const auto [med, spread] = median_and_spread(scratch_);
  return std::max(floor_m, med + o_.noise_factor * spread);
}


// Cuts marker m's trajectory into pieces at its jumps (departure beyond `threshold`), its steps
// faster than the speed bound (across a gap too) and its gaps.
void OutlierScan::cut_pieces(std::size_t m, double threshold) {
  pieces_.clear();
  const double dt = 1.0 / t_.rate_hz;
  std::size_t prev = nf_;  // the last present frame, nf_ = none yet
  for (std::size_t f = 0; f < nf_; ++f) {
    if (!present(f, m)) continue;
    Edge e = Edge::end;
    if (prev != nf_) {
      const double speed = (t_.at(f, m) - t_.at(prev, m)).norm() / (static_cast<double>(f - prev) * dt);
      if (speed > o_.max_speed_m_s) e = Edge::speed;
      else if (prev + 1 < f) e = Edge::gap;
      else if (departure_[f] > threshold) e = Edge::jump;
      else {
        pieces_.back().last = f;
        prev = f;
        continue;
      }
      pieces_.back().right = e;
    }
    pieces_.push_back(Piece{f, f, e, Edge::end});
    prev = f;
  }
}

// The velocity (metres a frame) at a piece's end or start, from up to three steps.
Eigen::Vector3d OutlierScan::velocity_at(std::size_t m, const Piece& p, bool at_end) const {
  const std::size_t k = std::min<std::size_t>(3, p.length() - 1);
  if (k == 0) return Eigen::Vector3d::Constant(kNotMeasured);
  const double kd = static_cast<double>(k);
  return at_end ? Eigen::Vector3d((t_.at(p.last, m) - t_.at(p.last - k, m)) / kd)
                : Eigen::Vector3d((t_.at(p.first + k, m) - t_.at(p.first, m)) / kd);
}

// How far piece p lies off the curve its real neighbours `before` and `after` (either may be null,
// not both) continue into, metres: the median over its frames, as it is and less the room the
// curve needs. Between two neighbours the curve is the cubic Hermite bridge from one to the other
// (no room); next to one it is a straight extrapolation, with room for the acceleration bound.
OutlierScan::Offset OutlierScan::piece_offset(std::size_t m, const Piece& p, const Piece* before, const Piece* after) {
  const double dt = 1.0 / t_.rate_hz;
  scratch_.clear();
  room_.clear();
  if (before && after) {
    const double fa = static_cast<double>(before->last), fb = static_cast<double>(after->first), n = fb - fa;
    const Eigen::Vector3d pa = t_.at(before->last, m), pb = t_.at(after->first, m), chord = (pb - pa) / n;
    const Eigen::Vector3d va = velocity_at(m, *before, true), vb = velocity_at(m, *after, false);
    const Eigen::Vector3d ma = (va.allFinite() ? va : chord) * n, mb = (vb.allFinite() ? vb : chord) * n;
    for (std::size_t f = p.first; f <= p.last; ++f) {
      const double u = (static_cast<double>(f) - fa) / n, u2 = u * u, u3 = u2 * u;
      const Eigen::Vector3d ref =
          (2 * u3 - 3 * u2 + 1) * pa + (u3 - 2 * u2 + u) * ma + (-2 * u3 + 3 * u2) * pb + (u3 - u2) * mb;
      scratch_.push_back((t_.at(f, m) - ref).norm());
      room_.push_back(scratch_.back());
    }
  } else {
    const Piece& k = before ? *before : *after;
    const std::size_t f0 = before ? k.last : k.first;
    Eigen::Vector3d v = velocity_at(m, k, before != nullptr);
    if (!v.allFinite()) v.setZero();
    for (std::size_t f = p.first; f <= p.last; ++f) {
      const double x = static_cast<double>(f) - static_cast<double>(f0), gone = std::abs(x) * dt;
      const double room = 0.5 * o_.max_acceleration_m_s2 * gone * gone;
      scratch_.push_back((t_.at(f, m) - (t_.at(f0, m) + v * x)).norm());
      room_.push_back(scratch_.back() - room);
    }
  }
  const double raw = median_of(scratch_);
  return Offset{raw, median_of(room_)};
}

// Short pieces a..b (joined by jumps) next to longer pieces: which are ghosts. The piece lying
// closest to the curve of its real neighbours is taken as real when, less the room the curve
// needs, it lies within twice the jump threshold, and becomes a neighbour of the others; again,
// until the closest lies farther: it and every piece left are ghosts. So a clean stretch between
// ghosts is judged against the nearest real samples, not across the whole cluster.
void OutlierScan::judge_cluster(std::size_t m, std::size_t a, std::size_t b, double threshold) {
  const Piece* first = a > 0 && is_break(pieces_[a].left) ? &pieces_[a - 1] : nullptr;
  const Piece* last = b + 1 < pieces_.size() && is_break(pieces_[b].right) ? &pieces_[b + 1] : nullptr;
  if (!first && !last) return;  // nothing to judge against
  const std::size_t k = b - a + 1;
  state_.assign(k, 0);  // 0 undecided, 1 real, 2 ghost
  offset_.assign(k, Offset{});
  auto real_left = [&](std::size_t i) -> const Piece* {
    for (std::size_t j = i; j-- > 0;)
      if (state_[j] == 1) return &pieces_[a + j];
    return first;
  };
  auto real_right = [&](std::size_t i) -> const Piece* {
    for (std::size_t j = i + 1; j < k; ++j)
      if (state_[j] == 1) return &pieces_[a + j];
    return last;
  };
  for (;;) {
    std::size_t best = k;
    for (std::size_t i = 0; i < k; ++i) {
      if (state_[i] != 0) continue;
      offset_[i] = piece_offset(m, pieces_[a + i], real_left(i), real_right(i));
      if (best == k || offset_[i].raw < offset_[best].raw) best = i;
    }
    if (best == k) return;
    if (offset_[best].excess <= 2.0 * threshold) {
      state_[best] = 1;
      continue;
    }
    for (std::size_t i = 0; i < k; ++i) {
      if (state_[i] != 0) continue;
      const Piece& p = pieces_[a + i];
      const OutlierReason why = p.left == Edge::speed || p.right == Edge::speed ? OutlierReason::speed : OutlierReason::jump;
      for (std::size_t f = p.first; f <= p.last; ++f) remove(f, m, why, offset_[i].raw);
      state_[i] = 2;
    }
    return;
  }
}

void OutlierScan::motion(std::size_t m, std::vector<Warning>* warnings) {
  const double threshold = jump_threshold(m);
  r_.jump_threshold_m[m] = threshold;
  cut_pieces(m, threshold);
  const auto ghost_max =
      std::max(kMinGhostFrames, static_cast<std::size_t>(std::llround(o_.max_ghost_s * t_.rate_hz)));
  auto is_short = [&](const Piece& p) {
    return p.length() <= ghost_max && (is_break(p.left) || is_break(p.right));
  };
  for (std::size_t i = 0; i < pieces_.size();) {
    if (!is_short(pieces_[i])) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < pieces_.size() && is_break(pieces_[j].right) && is_short(pieces_[j + 1])) ++j;
    judge_cluster(m, i, j, threshold);
    i = j + 1;
  }
  // Steps faster than a human moves left between pieces that were kept: a ghost longer than
  // max_ghost_s, or a label that moved to another marker. Said, not removed.
  kept_jumps_.clear();
  for (std::size_t i = 0; i + 1 < pieces_.size(); ++i)
    if (pieces_[i].right == Edge::speed && present(pieces_[i].last, m) && present(pieces_[i + 1].first, m))
      kept_jumps_.push_back(pieces_[i + 1].first);
  if (warnings && !kept_jumps_.empty()) {
    std::string at;
    for (std::size_t k = 0; k < kept_jumps_.size() && k < 3; ++k)
      at += fmt::format("{}{}", k ? ", " : "", t_.frame_numbers[kept_jumps_[k]]);
    if (kept_jumps_.size() > 3) at += ", …";
    warnings->push_back(warning(fmt::format(
        "{}: marker {} moves faster than {:g} m/s {} time{} (frame {}) between stretches that were kept: a ghost "
        "longer than {} frames, or a label moved to another marker; check it",
        t_.source_path, t_.marker_names[m], o_.max_speed_m_s, kept_jumps_.size(), kept_jumps_.size() == 1 ? "" : "s",
        at, ghost_max)));
  }
}

std::string run_detail(OutlierReason why, double size, const OutlierOptions& o, double threshold) {
  switch (why) {
    case OutlierReason::non_finite: return "a coordinate is not a finite number";
    case OutlierReason::absurd: return fmt::format("a coordinate of {:.3g} m, beyond ±{:g} m", size, o.max_abs_coordinate_m);
    case OutlierReason::speed:
      return fmt::format("{:.3f} m off the trajectory around it, reached faster than {:g} m/s", size, o.max_speed_m_s);
    case OutlierReason::jump:
      return fmt::format("{:.3f} m off the trajectory around it (jump threshold {:.1f} mm)", size, threshold * 1e3);
    case OutlierReason::rigidity:
      return fmt::format("breaks its segment's rigidity: a distance {:.0f} mm off its median", size * 1e3);
    case OutlierReason::swap: return "swapped";
  }
  return {};
}

// Merges the removed samples into runs (one marker, one reason, consecutive frames), then sorts
// them with the swap runs.
void OutlierScan::runs() {
  for (std::size_t m = 0; m < nm_; ++m)
    for (std::size_t f = 0; f < nf_;) {
      const std::uint8_t why = reason_[f * nm_ + m];
      if (why == kNone || why == static_cast<std::uint8_t>(OutlierReason::swap)) {
        ++f;
        continue;
      }
      std::size_t e = f;
      double size = 0.0;
      while (e < nf_ && reason_[e * nm_ + m] == why) size = std::max(size, size_[e++ * nm_ + m]);
      OutlierRun run;
      run.marker = m;
      run.first = f;
      run.last = e - 1;
      run.reason = static_cast<OutlierReason>(why);
      run.detail = run_detail(run.reason, size, o_, r_.jump_threshold_m[m]);
      r_.runs.push_back(std::move(run));
      f = e;
    }
  std::stable_sort(r_.runs.begin(), r_.runs.end(), [](const OutlierRun& x, const OutlierRun& y) {
    return x.marker != y.marker ? x.marker < y.marker : x.first < y.first;
  });
}

Result<void> check_outlier_options(const OutlierOptions& o) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(o.max_abs_coordinate_m)) return argument_error("the coordinate bound must be a positive length in metres");
  if (!positive(o.max_speed_m_s)) return argument_error("the speed bound must be a positive speed in m/s");
  if (!positive(o.max_acceleration_m_s2)) return argument_error("the acceleration bound must be positive, in m/s²");
  if (!positive(o.noise_factor) || !positive(o.rigidity_noise_factor))
    return argument_error("the noise factors must be positive");
  if (!(std::isfinite(o.max_ghost_s) && o.max_ghost_s >= 0.0))
    return argument_error("the longest ghost must be a duration in seconds, 0 or more");
  if (!positive(o.rigidity_tolerance_m)) return argument_error("the rigidity tolerance must be a positive length in metres");
  return {};
}

}  // namespace

Result<OutlierReport> detect_outliers(MarkerTrial& trial, const OutlierOptions& options, std::span<const RigidGroup> groups,
                                      std::vector<Warning>* warnings) {
  if (auto e = check_outlier_options(options); !e) return e.error();
  if (trial.positions.size() != trial.frame_count() * trial.marker_count())
    throw std::invalid_argument("detect_outliers: positions do not match frames x markers");
  std::vector<GroupTable> tables;
  for (const auto& g : groups) {
    GroupTable table;
    for (const auto& name : g.markers) {
      const auto col = trial.find_marker(name);
      if (!col) return argument_error("rigid group: \"" + name + "\" is not a marker of " + trial.source_path);
      if (std::find(table.cols.begin(), table.cols.end(), *col) == table.cols.end()) table.cols.push_back(*col);
    }
    if (table.cols.size() >= 3) tables.push_back(std::move(table));
  }
  OutlierReport r;
  r.options = options;
  r.removed_per_marker.assign(trial.marker_count(), 0);
  r.jump_threshold_m.assign(trial.marker_count(), 0.0);
  OutlierScan scan(trial, options, r);
  scan.coordinates();
  if (options.check_rigidity) {
    for (auto& g : tables) {
      scan.distances(g);
      scan.swaps(g);
    }
    r.groups_checked = tables.size();
  }
  const bool rate_ok = std::isfinite(trial.rate_hz) && trial.rate_hz > 0.0;
  if (options.check_motion && !rate_ok && warnings)
    warnings->push_back(warning(trial.source_path + " states no frame rate: its markers' motion is not checked"));
  if (options.check_motion && rate_ok)
    for (std::size_t m = 0; m < trial.marker_count(); ++m) scan.motion(m, warnings);
  if (options.check_rigidity)
    for (auto& g : tables) {
      scan.distances(g);  // again: the swaps were repaired and the ghosts removed
      scan.rigidity(g);
    }
  scan.runs();
  return r;
}

std::string format_outlier_summary(const OutlierReport& r) {
  if (r.runs.empty()) return fmt::format("outliers: none found in {} samples\n", r.samples_checked);
  std::string s = fmt::format("outliers: {} of {} samples made gaps", r.samples_removed, r.samples_checked);
  std::size_t kept = 0;
  for (const auto& run : r.runs) kept += run.reason == OutlierReason::swap && !run.repaired && r.options.swaps == SwapAction::keep;
  if (kept) s += fmt::format("; {} swapped label{} left as {}", kept, kept == 1 ? "" : "s", kept == 1 ? "it is" : "they are");
  std::string by;
  for (std::size_t k = 0; k < kOutlierReasonCount; ++k)
    if (r.removed_by_reason[k])
      by += fmt::format("{}{} {}", by.empty() ? "" : ", ", to_string(static_cast<OutlierReason>(k)), r.removed_by_reason[k]);
  if (!by.empty()) s += " (" + by + ")";
  std::size_t swapped_pairs = 0;
  for (const auto& run : r.runs) swapped_pairs += run.reason == OutlierReason::swap && run.repaired;
  if (swapped_pairs)
    s += fmt::format("; {} swapped label{} swapped back ({} samples)", swapped_pairs, swapped_pairs == 1 ? "" : "s",
                     r.samples_swapped);
  return s + "\n";
}

std::string format_outlier_runs(const OutlierReport& r, const MarkerTrial& trial, std::size_t limit) {
  std::size_t width = 6;
  for (const auto& run : r.runs) width = std::max(width, trial.marker_names[run.marker].size());
  std::string s;
  std::size_t shown = 0;
  for (const auto& run : r.runs) {
    if (limit && shown == limit) {
      s += fmt::format("  … and {} more\n", r.runs.size() - shown);
      break;
    }
    const auto first = trial.frame_numbers[run.first], last = trial.frame_numbers[run.last];
    const std::string frames = first == last ? fmt::format("frame {}", first) : fmt::format("frames {}-{}", first, last);
    s += fmt::format("  {:<{}}  {:<17}  {}: {}\n", trial.marker_names[run.marker], width, frames, to_string(run.reason),
                     run.detail);
    ++shown;
  }
  return s;
}

}  // namespace rameno::mocap
