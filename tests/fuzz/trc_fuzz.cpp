// libFuzzer target: OpenSim TRC (io/trc.hpp). On success the trial is touched and written back
// (format_trc) when it can be, which must read back with the same frames and markers.
#include "fuzz_common.hpp"
#include "rameno/io/trc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rameno;
  std::vector<Warning> warnings;
  const auto r = io::parse_trc(fuzz::as_text(data, size), "fuzz.trc", {}, &warnings);
  fuzz::check_failure(r);
  fuzz::touch(warnings);
  if (r.ok()) {
    fuzz::touch(*r);
    if (!io::trc_unwritable_reason(*r)) {
      const auto again = io::parse_trc(io::format_trc(*r), "again.trc");
      fuzz::require(again.ok() && again->frame_count() == r->frame_count() && again->marker_names == r->marker_names,
                    "format_trc gave text that does not read back with the same frames and markers");
    }
  }
  return 0;
}
