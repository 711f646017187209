// Bounded resources (docs/RELIABILITY.md "Bounded resources"): inputs whose header or structure
// claims far more than the file holds — a TSV or TRC header declaring 10^9 frames or markers, a
// VRML or X3D humanoid nested 10^6 deep, a C3D parameter section or record pointing past the end
// of the file, a C3D header claiming billions of frames. Each must be refused with a clear error
// (or read as what the file really holds), allocate no more than a small multiple of the file's
// size, never recurse without a limit (a 10^6-deep recursion overflows the stack: the test would
// crash), and take less than a second per megabyte.
//
// Allocation is measured by replacing the global operator new / delete of this test executable,
// and pugixml's allocation functions (its DOM pages come from malloc, not operator new): while a
// Peak is alive, the bytes held through them (malloc_usable_size of each block) are tracked and
// their highest value above the start is kept. Every container of the readers goes through one
// of the two.
#include <gtest/gtest.h>
#include <malloc.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <pugixml.hpp>
#include <string>

#include "rameno/io/c3d.hpp"
#include "rameno/io/hanim.hpp"
#include "rameno/io/qualisys_tsv.hpp"
#include "rameno/io/trc.hpp"

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long long> g_held{0};
std::atomic<long long> g_peak{0};

void* counted_malloc(std::size_t n) {
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p && g_counting.load(std::memory_order_relaxed)) {
    const long long held = g_held.fetch_add(static_cast<long long>(malloc_usable_size(p))) +
                           static_cast<long long>(malloc_usable_size(p));
    long long peak = g_peak.load();
    while (held > peak && !g_peak.compare_exchange_weak(peak, held)) {
    }
  }
  return p;
}

void* counted_new(std::size_t n) {
  void* p = counted_malloc(n);
  if (!p) throw std::bad_alloc();
  return p;
}

void counted_delete(void* p) noexcept {
  if (!p) return;
  if (g_counting.load(std::memory_order_relaxed)) g_held.fetch_sub(static_cast<long long>(malloc_usable_size(p)));
  std::free(p);
}

}  // namespace

void* operator new(std::size_t n) { return counted_new(n); }
void* operator new[](std::size_t n) { return counted_new(n); }
void operator delete(void* p) noexcept { counted_delete(p); }
void operator delete[](void* p) noexcept { counted_delete(p); }
void operator delete(void* p, std::size_t) noexcept { counted_delete(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_delete(p); }
// The nothrow forms too (std::stable_sort's temporary buffer uses them): under AddressSanitizer the
// defaults are its own, and a block from its operator new freed here would be a mismatch.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_malloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_malloc(n); }
void operator delete(void* p, const std::nothrow_t&) noexcept { counted_delete(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { counted_delete(p); }

namespace rameno::io {
namespace {

/// The most bytes held through operator new above the level at construction, while it lives.
/// Blocks freed during the measurement that were allocated before it make the level dip below
/// the start; the peak is measured from the start, so that can only under-count by those blocks,
/// which the tests keep out by allocating their inputs first.
class Peak {
 public:
  Peak() {
    pugi::set_memory_management_functions(counted_malloc, counted_delete);
    g_held = 0;
    g_peak = 0;
    g_counting = true;
    start_ = std::chrono::steady_clock::now();
  }
  ~Peak() { g_counting = false; }
  /// Stops counting; returns the peak in bytes.
  long long stop() {
    g_counting = false;
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    return g_peak.load();
  }
  [[nodiscard]] double seconds() const { return seconds_; }

 private:
  std::chrono::steady_clock::time_point start_;
  double seconds_ = 0.0;
};

/// The time bound: under a second per megabyte (at least a second for small inputs).
double time_budget_s(std::size_t bytes) { return std::max(1.0, static_cast<double>(bytes) / 1e6); }

/// The allocation bound: a small multiple of the input (8 bytes of memory per byte of file; a
/// parsed coordinate takes 8 bytes for as little as 2 of text, "0\t") plus 64 KiB of fixed costs.
long long allocation_budget(std::size_t bytes) { return 8 * static_cast<long long>(bytes) + (64 << 10); }

/// The measured figures, in the test's output (docs/RELIABILITY.md quotes them).
void print_measure(long long peak, std::size_t bytes, double seconds) {
  std::printf("      input %zu bytes, peak allocation %lld bytes (%.2f x the input), %.3f s\n", bytes, peak,
              static_cast<double>(peak) / static_cast<double>(bytes), seconds);
}

#define EXPECT_BOUNDED(peak, bytes, seconds)                                                          \
  do {                                                                                                 \
    print_measure((peak), (bytes), (seconds));                                                         \
    EXPECT_LE((peak), allocation_budget(bytes)) << "allocated " << (peak) << " bytes for a " << (bytes) \
                                                << "-byte input";                                      \
    EXPECT_LT((seconds), time_budget_s(bytes)) << (bytes) << " bytes took " << (seconds) << " s";       \
  } while (0)

TEST(BoundedResources, CountingOperatorNewSeesAllocations) {
  // The instrument itself: a 1 MB vector made while counting shows as about 1 MB.
  Peak p;
  std::vector<char>* v = new std::vector<char>(1 << 20);
  const long long peak = p.stop();
  delete v;
  EXPECT_GE(peak, 1 << 20);
  EXPECT_LT(peak, 2 << 20);
}

/// A trial of `frames` x `markers` measured points, for the text writers.
mocap::MarkerTrial synthetic(std::size_t frames, std::size_t markers) {
  mocap::MarkerTrial t;
  t.rate_hz = 100.0;
  t.marker_names.resize(markers);
  for (std::size_t m = 0; m < markers; ++m) t.marker_names[m] = "M" + std::to_string(m);
  t.resize(frames, markers);
  for (std::size_t i = 0; i < t.positions.size(); ++i)
    t.positions[i] = Eigen::Vector3d(0.001 * static_cast<double>(i % 997), 0.5, -0.25);
  return t;
}

/// `text` with the value after "KEY\t" on its line replaced.
std::string with_tsv_key(std::string text, const std::string& key, const std::string& value) {
  const std::size_t k = text.find(key + "\t");
  EXPECT_NE(k, std::string::npos) << key;
  const std::size_t v = k + key.size() + 1, e = text.find('\n', v);
  return text.replace(v, e - v, value);
}

TEST(BoundedResources, TsvHeaderDeclaringABillionFramesKeepsTheFramesTheFileHolds) {
  const std::string text = with_tsv_key(format_qualisys_tsv(synthetic(2000, 10)), "NO_OF_FRAMES", "1000000000");
  std::vector<Warning> w;
  Peak p;
  const auto r = parse_qualisys_tsv(text, "billion.tsv", {}, &w);
  const long long peak = p.stop();
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->frame_count(), 2000u);
  ASSERT_FALSE(w.empty());
  EXPECT_NE(w[0].message.find("declares 1000000000 frames but the file has 2000"), std::string::npos) << w[0].message;
  EXPECT_BOUNDED(peak, text.size(), p.seconds());
}

TEST(BoundedResources, TsvHeaderDeclaringABillionMarkersIsRefused) {
  const std::string text = with_tsv_key(format_qualisys_tsv(synthetic(2000, 10)), "NO_OF_MARKERS", "1000000000");
  Peak p;
  const auto r = parse_qualisys_tsv(text, "billion.tsv");
  const long long peak = p.stop();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().line, 3u) << r.error().to_string();
  EXPECT_NE(r.error().message.find("NO_OF_MARKERS is 1000000000 but MARKER_NAMES"), std::string::npos)
      << r.error().to_string();
  EXPECT_BOUNDED(peak, text.size(), p.seconds());
}

TEST(BoundedResources, TsvListingManyMarkerNamesCostsMemoryLinearInThem) {
  // The other way to claim many markers: list them. 200,000 names and no data: nothing is
  // reserved per frame or per declared marker, the names cost memory linear in their number.
  std::string names;
  for (int i = 0; i < 200000; ++i) names += "\t" + std::to_string(i);
  std::string text = with_tsv_key(format_qualisys_tsv(synthetic(1, 1)), "NO_OF_MARKERS", "200000");
  text = with_tsv_key(text, "MARKER_NAMES", names.substr(1));
  text = text.substr(0, text.find('\n', text.find("MARKER_NAMES")) + 1);
  Peak p;
  const auto r = parse_qualisys_tsv(text, "names.tsv");
  const long long peak = p.stop();
  if (r.ok()) {
    EXPECT_EQ(r->marker_count(), 200000u);
  }
  // Names are the one part of a file whose memory is not a small multiple of its text: each is a
  // std::string (32 bytes, more past 15 characters) in the trial, a field view (16 bytes) and an
  // entry of the duplicate check (~56 bytes) while it is read, for as little as 2 bytes of text
  // ("a\t"). The bound is linear in the names: 160 bytes a name (measured: ~118).
  print_measure(peak, text.size(), p.seconds());
  EXPECT_LE(peak, 160 * 200000LL + (64 << 10)) << peak;
  EXPECT_LT(p.seconds(), time_budget_s(text.size()));
}

/// `text` with field `column` (0-based) of TRC line 3 (the header values) replaced.
std::string with_trc_value(std::string text, std::size_t column, const std::string& value) {
  std::size_t b = text.find('\n', text.find('\n') + 1) + 1;  // start of line 3
  for (std::size_t c = 0; c < column; ++c) b = text.find('\t', b) + 1;
  const std::size_t e = text.find_first_of("\t\n", b);
  return text.replace(b, e - b, value);
}

TEST(BoundedResources, TrcHeaderDeclaringABillionFramesKeepsTheFramesTheFileHolds) {
  const std::string text = with_trc_value(format_trc(synthetic(2000, 10)), 2, "1000000000");
  std::vector<Warning> w;
  Peak p;
  const auto r = parse_trc(text, "billion.trc", {}, &w);
  const long long peak = p.stop();
  ASSERT_TRUE(r.ok()) << r.error().to_string();
  EXPECT_EQ(r->frame_count(), 2000u);
  ASSERT_FALSE(w.empty());
  EXPECT_NE(w[0].message.find("declares 1000000000 frames but the file has 2000"), std::string::npos) << w[0].message;
  EXPECT_BOUNDED(peak, text.size(), p.seconds());
}

TEST(BoundedResources, TrcHeaderDeclaringABillionMarkersIsRefused) {
  const std::string text = with_trc_value(format_trc(synthetic(2000, 10)), 3, "1000000000");
  Peak p;
  const auto r = parse_trc(text, "billion.trc");
  const long long peak = p.stop();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("NumMarkers is 1000000000 but line 4 names 10"), std::string::npos)
      << r.error().to_string();
  EXPECT_BOUNDED(peak, text.size(), p.seconds());
}

/// `depth` nested `open`, each on its own line, then as many `close`; the header first.
std::string nested(const std::string& header, const std::string& open, const std::string& close, std::size_t depth) {
  std::string s = header;
  s.reserve(header.size() + depth * (open.size() + close.size() + 2));
  for (std::size_t i = 0; i < depth; ++i) s += open + "\n";
  for (std::size_t i = 0; i < depth; ++i) s += close;
  return s + "\n";
}

constexpr std::size_t kMillion = 1000000;

TEST(BoundedResources, VrmlNestedAMillionDeepIsRefusedAtTheDepthLimit) {
  const std::string text = nested("#VRML V2.0 utf8\n", "Transform { children [", "] }", kMillion);
  Peak p;
  const auto r = parse_hanim(text, "deep.wrl");
  const long long peak = p.stop();
  ASSERT_FALSE(r.ok());
  // Line 1 is the header; the 257th Transform, on line 258, is one too deep for max_depth 256.
  EXPECT_EQ(r.error().line, 258u) << r.error().to_string();
  EXPECT_NE(r.error().message.find("nested deeper than 256 levels"), std::string::npos) << r.error().to_string();
  EXPECT_BOUNDED(peak, text.size(), p.seconds());
}

TEST(BoundedResources, VrmlJointsNestedAMillionDeepAreRefusedAtTheDepthLimit) {
  const std::string text =
      nested("#VRML V2.0 utf8\nHumanoid { name \"h\" humanoidBody [\n", "Joint { name \"j\" children [", "] }",
             kMillion) +
      "] }\n";
  Peak p;
  const auto r = parse_hanim(text, "deep_joints.wrl");
  const long long peak = p.stop();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("deeper than 256"), std::string::npos) << r.error().to_string();
  EXPECT_GT(r.error().line, 2u) << r.error().to_string();
  EXPECT_BOUNDED(peak, text.size(), p.seconds());
}

TEST(BoundedResources, VrmlFieldValueBracketsNestedAMillionDeepAreRead) {
  // Brackets without nodes, inside a field of a node rameno skips: skipped by counting, so they
  // cost neither stack nor memory; the file is still refused (no humanoid), with a message.
  const std::string text = nested("#VRML V2.0 utf8\nWorldInfo { info ", "[", "]", kMillion) + "}\n";
  Peak p;
  const auto r = parse_hanim(text, "brackets.wrl");
  const long long peak = p.stop();
  ASSERT_FALSE(r.ok());
  EXPECT_FALSE(r.error().message.empty());
  EXPECT_BOUNDED(peak, text.size(), p.seconds());
}

TEST(BoundedResources, X3dNestedAMillionDeepIsRefusedAtTheDepthLimit) {
  const std::string text = nested("<?xml version=\"1.0\"?>\n<X3D><Scene>\n", "<Transform>", "</Transform>", kMillion) +
                           "</Scene></X3D>\n";
  Peak p;
  const auto r = parse_hanim(text, "deep.x3d");
  const long long peak = p.stop();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("nested deeper than 256 levels"), std::string::npos) << r.error().to_string();
  EXPECT_GT(r.error().line, 256u) << r.error().to_string();
  EXPECT_BOUNDED(peak, text.size(), p.seconds());
}

/// A small, valid C3D file: 3 markers, 50 frames, float storage.
std::string small_c3d() {
  std::string out;
  const auto why = encode_c3d(synthetic(50, 3), {}, out);
  EXPECT_FALSE(why) << *why;
  return out;
}

/// Offset of parameter `name`'s record (its name-length byte) in C3D bytes; npos when absent.
std::size_t param_record(const std::string& c3d, const std::string& name) {
  const std::size_t section = (static_cast<unsigned char>(c3d[0]) - 1u) * 512u;
  for (std::size_t at = c3d.find(name, section); at != std::string::npos; at = c3d.find(name, at + 1))
    if (static_cast<unsigned char>(c3d[at - 2]) == name.size()) return at - 2;
  return std::string::npos;
}

TEST(BoundedResources, C3dParameterSectionPastTheEndIsRefused) {
  std::string c3d = small_c3d();
  c3d[0] = static_cast<char>(200);  // parameter block 200: byte 101,888 of a file a few KB long
  Peak p;
  const auto r = parse_c3d(c3d, {}, "past.c3d");
  const long long peak = p.stop();
  ASSERT_FALSE(r.ok());
  ASSERT_TRUE(r.error().byte_offset.has_value());
  EXPECT_EQ(*r.error().byte_offset, 0u);
  EXPECT_NE(r.error().message.find("past the end"), std::string::npos) << r.error().to_string();
  EXPECT_BOUNDED(peak, c3d.size(), p.seconds());
}

TEST(BoundedResources, C3dParameterRecordLinkingPastTheEndIsRefused) {
  std::string c3d = small_c3d();
  const std::size_t rec = param_record(c3d, "LABELS");
  ASSERT_NE(rec, std::string::npos);
  const std::size_t link = rec + 2 + 6;  // after the name: the 16-bit offset to the next record
  c3d[link] = static_cast<char>(0xFF);
  c3d[link + 1] = static_cast<char>(0x7F);
  Peak p;
  const auto r = parse_c3d(c3d, {}, "link.c3d");
  const long long peak = p.stop();
  ASSERT_FALSE(r.ok());
  ASSERT_TRUE(r.error().byte_offset.has_value());
  EXPECT_EQ(*r.error().byte_offset, link);
  EXPECT_NE(r.error().message.find("past the end"), std::string::npos) << r.error().to_string();
  EXPECT_BOUNDED(peak, c3d.size(), p.seconds());
}

TEST(BoundedResources, C3dParameterDataLargerThanTheFileIsRefused) {
  // LABELS (char, 2 dimensions: length x count) claiming 255 x 255 x … over 7 dimensions.
  std::string c3d = small_c3d();
  const std::size_t rec = param_record(c3d, "LABELS");
  ASSERT_NE(rec, std::string::npos);
  const std::size_t dims = rec + 2 + 6 + 2 + 1;  // name, link, type: the dimension count
  c3d[dims] = 7;
  for (std::size_t i = 1; i <= 7; ++i) c3d[dims + i] = static_cast<char>(0xFF);
  Peak p;
  const auto r = parse_c3d(c3d, {}, "dims.c3d");
  const long long peak = p.stop();
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(r.error().byte_offset.has_value());
  EXPECT_FALSE(r.error().message.empty());
  EXPECT_BOUNDED(peak, c3d.size(), p.seconds());
}

TEST(BoundedResources, C3dHeaderClaimingBillionsOfFramesIsRefused) {
  std::string c3d = small_c3d();
  // TRIAL:ACTUAL_END_FIELD, two 16-bit words (low, high): 0xFFFFFFFF frames; and the header's
  // last frame word 0xFFFF.
  const std::size_t rec = param_record(c3d, "ACTUAL_END_FIELD");
  ASSERT_NE(rec, std::string::npos);
  const std::size_t data = rec + 2 + 16 + 2 + 1 + 1 + 1;  // name, link, type, 1 dimension, its size
  for (std::size_t i = 0; i < 4; ++i) c3d[data + i] = static_cast<char>(0xFF);
  c3d[8] = c3d[9] = static_cast<char>(0xFF);
  Peak p;
  const auto r = parse_c3d(c3d, {}, "frames.c3d");
  const long long peak = p.stop();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("4294967295 frames"), std::string::npos) << r.error().to_string();
  EXPECT_BOUNDED(peak, c3d.size(), p.seconds());
}

}  // namespace
}  // namespace rameno::io
