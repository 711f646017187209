// libFuzzer target: H-Anim humanoids in X3D XML (io/hanim.hpp). Inputs that are not X3D XML by
// their first bytes are left to vrml_fuzz. On success the skeleton is touched and written back
// as X3D (format_hanim_x3d) when it can be.
#include "fuzz_common.hpp"
#include "rameno/io/hanim.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rameno;
  const std::string_view text = fuzz::as_text(data, size);
  if (io::detect_hanim_syntax(text) != io::HanimSyntax::x3d_xml) return 0;
  std::vector<Warning> warnings;
  const auto r = io::parse_hanim(text, "fuzz.x3d", {}, &warnings);
  fuzz::check_failure(r);
  fuzz::touch(warnings);
  if (r.ok()) {
    fuzz::touch(*r);
    if (!io::hanim_unwritable_reason(*r)) fuzz::sink(static_cast<double>(io::format_hanim_x3d(*r).size()));
  }
  return 0;
}
