#pragma once
// The Simbody side of `make bench-compare` (bench/compare/compare_main.cpp): a chain of 1-DOF pins
// solved by Simbody's Assembler with a Markers goal. Plain types only: this header is shared by a
// translation unit built with NDEBUG (rameno's) and one built without it (Simbody's, as Debian's
// libsimbody-dev is), so nothing whose layout depends on NDEBUG may cross it.
#include <array>
#include <cstddef>
#include <memory>
#include <vector>

namespace rameno_compare {

/// One joint of the chain: its rest centre (model space, metres), its parent (−1: ground, whose
/// frame is model space) and its rotation axes, outermost first (R = R(a_1) R(a_2) … as composed).
struct PinJoint {
  std::array<double, 3> center{};
  int parent = -1;
  std::vector<std::array<double, 3>> axes;
};
/// A marker fixed on a joint's segment: its rest position minus the joint's centre (model space).
struct ChainMarker {
  int joint = 0;
  std::array<double, 3> offset{};
  double weight = 1.0;
};

class SimbodyChain {
 public:
  SimbodyChain(const std::vector<PinJoint>& joints, const std::vector<ChainMarker>& markers, double accuracy);
  ~SimbodyChain();
  SimbodyChain(const SimbodyChain&) = delete;
  SimbodyChain& operator=(const SimbodyChain&) = delete;

  /// Moves the observations (markers × 3, model space, metres) and tracks from the last solution
  /// (Assembler::track). Returns the assembler's goal.
  double track(const double* observations);
  /// Moves the observations and assembles from the rest pose (every q 0; Assembler::assemble).
  double assemble_from_rest(const double* observations);
  /// Squared distances of the markers from their observations at the current solution (markers).
  void squared_errors(double* out) const;
  /// The pin angles (outermost first per joint, joints in order), radians.
  [[nodiscard]] std::vector<double> angles() const;
  [[nodiscard]] std::size_t marker_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rameno_compare
