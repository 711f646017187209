// libFuzzer target: joint descriptions in the legacy syntax (io/joint_description.hpp,
// parse_joint_description_legacy). On success the set is touched and written back.
#include "joint_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rameno;
  std::vector<Warning> warnings;
  const auto r = io::parse_joint_description_legacy(fuzz::as_text(data, size), "fuzz.joints", &warnings);
  fuzz::check_failure(r);
  fuzz::touch(warnings);
  if (r.ok()) fuzz::touch(*r);
  return 0;
}
