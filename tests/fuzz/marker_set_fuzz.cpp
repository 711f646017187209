// libFuzzer target: marker-set JSON (io/marker_set.hpp). On success every entry, scaling rule and
// probe is touched, the look-ups run for every name, and the set is written back, which must read
// back equal.
#include "fuzz_common.hpp"
#include "rameno/io/marker_set.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rameno;
  std::vector<Warning> warnings;
  const auto r = io::parse_marker_set(fuzz::as_text(data, size), "fuzz.json", &warnings);
  fuzz::check_failure(r);
  fuzz::touch(warnings);
  if (!r.ok()) return 0;
  const mocap::MarkerSet& set = *r;
  fuzz::sink(set.name + set.description);
  for (const auto& m : set.markers) {
    fuzz::sink(m.name + m.site + m.group + m.description);
    fuzz::sink(m.weight);
    if (m.short_name) fuzz::sink(*m.short_name);
    if (m.segment) fuzz::sink(*m.segment);
    for (const auto& a : m.aliases) fuzz::sink(a);
    for (const auto& c : m.cluster) fuzz::sink(c);
    if (const auto i = set.find(m.name)) fuzz::sink(set.markers.at(*i).weight);
  }
  for (const auto& s : set.scaling) {
    fuzz::sink(s.name);
    for (const auto& j : s.joints) fuzz::sink(j);
    for (const auto& p : s.pairs) fuzz::sink(p.a + p.b);
  }
  fuzz::sink(static_cast<double>(set.probes.size()));
  if (!set.validate()) {
    const auto again = io::parse_marker_set(io::format_marker_set(set), "again.json");
    fuzz::require(again.ok() && *again == set, "format_marker_set gave JSON that does not read back equal");
  }
  return 0;
}
