// libFuzzer target: chain-file JSON (io/chain_file.hpp). On success every chain is touched.
#include "fuzz_common.hpp"
#include "rameno/io/chain_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rameno;
  const auto r = io::parse_chain_file(fuzz::as_text(data, size), "fuzz.json");
  fuzz::check_failure(r);
  if (!r.ok()) return 0;
  for (const auto& c : r->chains) {
    fuzz::sink(c.name);
    for (const auto& j : c.joints) fuzz::sink(j);
    for (const auto& e : c.effectors) fuzz::sink(e);
  }
  for (const auto& b : r->primary_bases) fuzz::sink(b);
  return 0;
}
