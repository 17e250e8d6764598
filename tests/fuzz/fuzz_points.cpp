// libFuzzer target over the point-file reader (geometry/point_io.hpp):
// every input is read as x y z text and as a PLY (cloud or mesh). A refusal
// must carry a message naming the file; an accepted set must be finite,
// its text spans in order and inside the text, and it must survive a write
// back in its own format: the same points, in the same order. Built with
// clang under VFIX_BUILD_FUZZERS; replay_main.cpp drives it over the corpus
// in ordinary builds (tests/unit/cli).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "geometry/point_io.hpp"

namespace {

using vfix::geometry::PointFile;

[[noreturn]] void fail(const char* what, std::string_view detail = {}) {
  std::fprintf(stderr, "fuzz_points invariant broken: %s %.*s\n", what, static_cast<int>(detail.size()),
               detail.data());
  std::abort();
}

void check(const PointFile& pf) {
  if (pf.points.empty()) fail("accepted a set without points");
  for (const auto& p : pf.points)
    if (!p.allFinite()) fail("non-finite point");
  if (pf.kind != vfix::geometry::PointFileKind::xyz) return;
  if (pf.spans.size() != pf.points.size()) fail("a span per point");
  std::size_t pos = 0;
  for (const auto& s : pf.spans)
    for (std::size_t k = 0; k < 3; ++k) {
      if (s.begin[k] < pos || s.end[k] <= s.begin[k] || s.end[k] > pf.text.size()) fail("span out of order");
      pos = s.end[k];
    }
}

void round_trip(const PointFile& pf, std::string_view ext, double unit) {
  std::string why;
  const auto bytes = vfix::geometry::encode_points(pf, pf.points, unit, &why);
  if (!bytes) fail("encode refused a loaded set:", why);
  vfix::geometry::PointLoadOptions o;
  o.metres_per_unit = unit;
  vfix::geometry::MeshLoadError e;
  const auto back = vfix::geometry::load_points_from_memory(*bytes, "round-trip", ext, o, &e);
  if (!back) fail("a written set does not read back:", e.text());
  if (back->points.size() != pf.points.size()) fail("a written set reads back a different count");
  check(*back);
  // Unit 1: the shortest text of a double reads back to it exactly; other
  // units may move a coordinate by an ulp on the way out and in.
  if (unit == 1.0 && back->points != pf.points) fail("a written set reads back different points");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  for (const char* ext : {"xyz", "csv", "ply"}) {
    vfix::geometry::PointLoadOptions o;
    // The unit varies with the input, deterministically.
    o.metres_per_unit = size % 2 == 0 ? 1.0 : 1e-3;
    o.min_points = size % 3 == 0 ? 3 : 1;
    vfix::geometry::MeshLoadError error;
    const auto pf = vfix::geometry::load_points_from_memory(bytes, "fuzz", ext, o, &error);
    if (!pf) {
      if (error.message.empty() || error.file != "fuzz") fail("refusal without a message");
      continue;
    }
    if (pf->points.size() < o.min_points) fail("accepted fewer points than the minimum");
    check(*pf);
    round_trip(*pf, ext, o.metres_per_unit);
  }
  return 0;
}
