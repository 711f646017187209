// libFuzzer target: Biovision BVH (io/bvh.hpp). On success every frame is read through
// Bvh::frame(), then the hierarchy becomes a skeleton and the frames a motion (skeleton_from_bvh,
// motion_from_bvh), the conversions `rameno` runs after reading, and written back (format_bvh,
// which must read again; bvh_from_motion). skeleton_from_bvh throws std::invalid_argument for
// duplicate joint names, as documented; nothing else may throw.
#include <stdexcept>

#include "fuzz_common.hpp"
#include "rameno/io/bvh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rameno;
  std::vector<Warning> warnings;
  const auto r = io::parse_bvh(fuzz::as_text(data, size), "fuzz.bvh", {}, &warnings);
  fuzz::check_failure(r);
  fuzz::touch(warnings);
  if (!r.ok()) return 0;
  const io::Bvh& b = *r;
  fuzz::sink(b.frame_time_s);
  for (const auto& j : b.joints) {
    fuzz::sink(j.name);
    fuzz::sink(j.offset.sum());
    if (j.end_site) fuzz::sink(j.end_site->sum());
    if (j.parent) fuzz::sink(b.joints.at(*j.parent).offset.x());
    fuzz::sink(static_cast<double>(j.first_channel + j.channels.size()));
  }
  const std::size_t channels = b.channel_count();
  for (std::size_t f = 0; f < b.frame_count; ++f)
    for (std::size_t c = 0; c < channels; ++c) fuzz::sink(b.frame(f)[c]);
  model::Skeleton skeleton;
  try {
    skeleton = io::skeleton_from_bvh(b, 0.01);
  } catch (const std::invalid_argument& e) {
    fuzz::sink(std::string(e.what()));
    return 0;
  }
  fuzz::touch(skeleton);
  std::vector<Warning> motion_warnings;
  const model::Motion motion = io::motion_from_bvh(b, skeleton, 0.01, &motion_warnings);
  fuzz::touch(motion_warnings);
  fuzz::sink(static_cast<double>(motion.frame_count()));
  for (const auto& t : motion.root_translation) fuzz::sink(t.sum());
  for (const auto& q : motion.joint_rotations) fuzz::sink(q.coeffs().sum());
  // What `rameno` writes back: the text of the BVH read must read again, and the motion must
  // convert back to a BVH on its skeleton (bvh_from_motion throws only for a motion that does not
  // fit, which this one does by construction).
  std::vector<Warning> again_warnings;
  const auto again = io::parse_bvh(io::format_bvh(b), "again.bvh", {}, &again_warnings);
  if (!again.ok() || again->joints.size() != b.joints.size() || again->frame_count != b.frame_count) {
    std::fprintf(stderr, "format_bvh gave text that does not read back: %s\n",
                 again.ok() ? "other joints or frames" : again.error().to_string().c_str());
    std::abort();
  }
  if (motion.frame_count() > 0) {
    const io::Bvh back = io::bvh_from_motion(skeleton, motion);
    fuzz::sink(static_cast<double>(back.values.size()));
  }
  return 0;
}
