// libFuzzer target: C3D (io/c3d.hpp). On success the trial, descriptions, events and layout are
// touched and the trial encoded again (encode_c3d), which must read back with the same frames and markers.
#include "fuzz_common.hpp"
#include "rameno/io/c3d.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rameno;
  const auto r = io::parse_c3d(fuzz::as_text(data, size), {}, "fuzz.c3d");
  fuzz::check_failure(r);
  if (r.ok()) {
    const io::C3dContents& c = *r;
    fuzz::touch(c.trial);
    fuzz::touch(c.warnings);
    for (const auto& d : c.descriptions) fuzz::sink(d);
    for (const auto& e : c.events) {
      fuzz::sink(e.label + e.context + e.description);
      fuzz::sink(e.time_s);
    }
    fuzz::sink(c.layout.point_scale + c.layout.analog_rate_hz);
    fuzz::sink(static_cast<double>(c.layout.data_offset + c.layout.frame_bytes + c.layout.analog_channels +
                                   c.layout.analog_values_per_frame));
    std::string out;
    if (!io::encode_c3d(c.trial, {}, out)) {
      const auto again = io::parse_c3d(out, {}, "again.c3d");
      fuzz::require(again.ok() && again->trial.frame_count() == c.trial.frame_count() &&
                        again->trial.marker_names == c.trial.marker_names,
                    "encode_c3d gave bytes that do not read back with the same frames and markers");
    }
  }
  return 0;
}
