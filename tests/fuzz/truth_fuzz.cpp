// libFuzzer target: ground-truth CSV of synthetic trials (io/truth.hpp). On success every frame,
// angle and metadata entry is touched, and the truth written back when it is consistent, which must
// read back with the same frames and columns.
#include "fuzz_common.hpp"
#include "rameno/io/truth.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rameno;
  const auto r = io::parse_truth_csv(fuzz::as_text(data, size), "fuzz.truth.csv");
  fuzz::check_failure(r);
  if (!r.ok()) return 0;
  const sim::GroundTruth& t = *r;
  fuzz::sink(t.rate_hz);
  for (const auto f : t.frame_numbers) fuzz::sink(static_cast<double>(f));
  for (const double v : t.times) fuzz::sink(v);
  for (const auto& [k, v] : t.metadata) fuzz::sink(k + v);
  for (const auto& l : t.dof_labels) fuzz::sink(l);
  for (const double v : t.dof_angles) fuzz::sink(v);
  for (const auto& f : t.frames) {
    fuzz::sink(f.root_translation.sum() + f.root_rotation.coeffs().sum() + f.humerothoracic_rotation.coeffs().sum());
    for (const auto& q : f.joint_rotations) fuzz::sink(q.coeffs().sum());
    for (const auto& p : f.points) fuzz::sink(p.sum());
  }
  if (!t.inconsistency()) {
    const auto again = io::parse_truth_csv(io::format_truth_csv(t), "again.truth.csv");
    fuzz::require(again.ok() && again->frames.size() == t.frames.size() && again->dof_labels == t.dof_labels,
                  "format_truth_csv gave text that does not read back with the same frames and columns");
  }
  return 0;
}
