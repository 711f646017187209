// libFuzzer target: H-Anim humanoids in VRML97 and ClassicVRML (io/hanim.hpp), and the syntax
// detection of whatever is not X3D XML (x3d_fuzz reads that). On success the skeleton is touched
// and written back as X3D (format_hanim_x3d) when it can be, which must read back equal.
#include "fuzz_common.hpp"
#include "rameno/io/hanim.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rameno;
  const std::string_view text = fuzz::as_text(data, size);
  if (io::detect_hanim_syntax(text) == io::HanimSyntax::x3d_xml) return 0;
  std::vector<Warning> warnings;
  const auto r = io::parse_hanim(text, "fuzz.wrl", {}, &warnings);
  fuzz::check_failure(r);
  fuzz::touch(warnings);
  if (r.ok()) {
    fuzz::touch(*r);
    // Written as X3D and read again, a model is the same (io/hanim.hpp, "Order"; up to rounding).
    if (!io::hanim_unwritable_reason(*r)) {
      const auto again = io::parse_hanim(io::format_hanim_x3d(*r), "again.x3d");
      if (!again.ok() || !fuzz::same_skeleton(*again, *r)) {
        std::fprintf(stderr, "format_hanim_x3d gave X3D that does not read back equal: %s\n",
                     again.ok() ? "a different skeleton" : again.error().to_string().c_str());
        std::abort();
      }
    }
  }
  return 0;
}
