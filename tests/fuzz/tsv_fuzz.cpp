// libFuzzer target: Qualisys TSV (io/qualisys_tsv.hpp). On success the trial is touched and
// written back (format_qualisys_tsv), which reads every position again.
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
    if (!io::tsv_unwritable_reason(*r)) fuzz::sink(static_cast<double>(io::format_qualisys_tsv(*r).size()));
  }
  return 0;
}
