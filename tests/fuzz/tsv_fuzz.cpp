// libFuzzer target: Qualisys TSV (io/qualisys_tsv.hpp). On success the trial is touched and
// written back (format_qualisys_tsv), which must read back with the same frames and markers.
#include "fuzz_common.hpp"
#include "rameno/io/qualisys_tsv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rameno;
  std::vector<Warning> warnings;
  const auto r = io::parse_qualisys_tsv(fuzz::as_text(data, size), "fuzz.tsv", {}, &warnings);
  fuzz::check_failure(r);
  fuzz::touch(warnings);
  if (r.ok()) {
    fuzz::touch(*r);
    if (!io::tsv_unwritable_reason(*r)) {
      const auto again = io::parse_qualisys_tsv(io::format_qualisys_tsv(*r), "again.tsv");
      fuzz::require(again.ok() && again->frame_count() == r->frame_count() && again->marker_names == r->marker_names,
                    "format_qualisys_tsv gave text that does not read back with the same frames and markers");
    }
  }
  return 0;
}
