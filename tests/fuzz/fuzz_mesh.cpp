// libFuzzer target over the mesh readers: every input is read as each
// format and as "recognise it yourself". A refusal must carry a message; an
// accepted mesh must be sound (indices in range, finite metres, report
// counts equal to the mesh) and must survive a write and a read in every
// writer's format. Built with clang (-fsanitize=fuzzer,address,undefined)
// under VFIX_BUILD_FUZZERS; replay_main.cpp drives it over the corpus in
// ordinary builds.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "geometry/mesh_io.hpp"

namespace {

using vfix::geometry::LoadedMesh;

[[noreturn]] void fail(const char* what, std::string_view detail = {}) {
  std::fprintf(stderr, "fuzz_mesh invariant broken: %s %.*s\n", what, static_cast<int>(detail.size()),
               detail.data());
  std::abort();
}

void check(const LoadedMesh& m) {
  const auto& mesh = m.mesh;
  if (mesh.triangles.empty()) fail("accepted a mesh without triangles");
  for (const auto& t : mesh.triangles)
    for (uint32_t i : t)
      if (i >= mesh.vertices.size()) fail("index out of range");
  for (const auto& v : mesh.vertices)
    if (!v.allFinite()) fail("non-finite vertex");
  if (m.report.vertices != mesh.vertices.size() || m.report.triangles != mesh.triangles.size())
    fail("report counts differ from the mesh");
  if (m.report.closed != m.report.volume.has_value()) fail("volume without closedness or back");
}

// `exact`: the mesh was cleaned, so reading it back (which cleans) must not
// change it. An uncleaned one may lose its degenerate faces on the way.
void round_trip(const LoadedMesh& m, bool exact) {
  for (const char* fmt : {"stl", "ply", "obj", "off"}) {
    std::string why;
    const auto bytes = vfix::geometry::encode_mesh(m.mesh, fmt, 1.0, &why);
    if (!bytes) fail("encode refused a loaded mesh:", why);
    vfix::geometry::MeshLoadError e;
    const auto back = vfix::geometry::load_mesh_from_memory(*bytes, "round-trip", fmt, {}, &e);
    // float32 STL may merge or flatten what doubles kept apart; the others
    // write every double exactly and must give the same mesh back.
    if (std::string_view(fmt) == "stl" || !exact) {
      if (back) check(*back);
      continue;
    }
    if (!back) fail("a written mesh does not read back:", e.text());
    if (back->mesh.triangles.size() != m.mesh.triangles.size() ||
        back->mesh.vertices.size() != m.mesh.vertices.size())
      fail("a written mesh reads back different:", fmt);
    check(*back);
  }
}

// FUZZ_MESH_FORMAT=ply (stl, obj, off) spends a run on one reader only.
const char* only_format() {
  static const char* f = std::getenv("FUZZ_MESH_FORMAT");
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  for (const char* fmt : {"stl", "obj", "ply", "off", ""}) {
    if (only_format() != nullptr && std::string_view(only_format()) != fmt) continue;
    // Options vary with the input, deterministically: the sniffing pass
    // analyses the mesh as read (degenerate faces and all), and every third
    // input also welds within a tolerance.
    vfix::geometry::LoadOptions options;
    options.clean = *fmt != '\0';
    options.weld_tolerance = size % 3 == 0 ? 1e-3 : 0.0;
    vfix::geometry::MeshLoadError error;
    const auto m = vfix::geometry::load_mesh_from_memory(bytes, "fuzz", fmt, options, &error);
    if (!m) {
      if (error.message.empty() || error.file != "fuzz") fail("refusal without a message");
      continue;
    }
    check(*m);
    round_trip(*m, options.clean);
  }
  return 0;
}
