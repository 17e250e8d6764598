// PLY's per-face `stiffness` (N/m, the tissue stiffness palpation renders):
// read in any numeric type and encoding into triangle_stiffness, one value
// per triangle of a face, written back when the mesh has it.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "geometry/mesh_io.hpp"

namespace {

using vfix::geometry::encode_mesh;
using vfix::geometry::load_mesh_from_memory;
using vfix::geometry::LoadedMesh;
using vfix::geometry::LoadOptions;
using vfix::geometry::MeshLoadError;
using vfix::geometry::TriangleMesh;

// The unit cube as six outward quads.
constexpr double kCube[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
constexpr int kQuads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                              {2, 3, 7, 6}, {0, 4, 7, 3}, {1, 2, 6, 5}};

LoadedMesh load(const std::string& bytes, const LoadOptions& o = {}) {
  MeshLoadError err;
  auto m = load_mesh_from_memory(bytes, "test.ply", "ply", o, &err);
  EXPECT_TRUE(m) << err.text();
  return m ? *m : LoadedMesh{};
}

// ASCII, `stiffness` as `type`, declared before or after the index list.
std::string ascii_cube(const std::string& type, const std::vector<std::string>& values,
                       bool before) {
  std::string s = "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 6\n";
  const std::string l = "property list uchar int vertex_indices\n";
  if (!before) s += l;
  s += "property ";
  s += type;
  s += " stiffness\n";
  if (before) s += l;
  s += "end_header\n";
  for (const auto& v : kCube) {
    for (double c : v) {
      s += std::to_string(c);
      s += ' ';
    }
    s += '\n';
  }
  for (int f = 0; f < 6; ++f) {
    const std::string& k = values[static_cast<std::size_t>(f)];
    if (before) {
      s += k;
      s += ' ';
    }
    s += '4';
    for (int c : kQuads[f]) {
      s += ' ';
      s += std::to_string(c);
    }
    if (!before) {
      s += ' ';
      s += k;
    }
    s += '\n';
  }
  return s;
}

template <class T>
void put(std::string& out, T v, bool big) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof v);
  if (big)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(b, sizeof b);
}

TEST(PlyStiffness, AsciiFloatAfterTheIndicesGoesToEveryTriangleOfItsFace) {
  const LoadedMesh m = load(ascii_cube("float", {"100", "200", "300", "400", "500", "600.5"}, false));
  ASSERT_EQ(m.mesh.triangles.size(), 12u);
  ASSERT_EQ(m.mesh.triangle_stiffness.size(), 12u);
  for (std::size_t t = 0; t < 12; ++t)
    EXPECT_EQ(m.mesh.triangle_stiffness[t], t / 2 == 5 ? 600.5 : 100.0 * (t / 2 + 1)) << t;
  EXPECT_TRUE(m.report.warnings.empty());
}

TEST(PlyStiffness, AsciiUcharBeforeTheIndicesAndNotScaledByTheLengthUnit) {
  LoadOptions mm;
  mm.metres_per_unit = 1e-3;
  const LoadedMesh m = load(ascii_cube("uchar", {"1", "2", "3", "4", "5", "255"}, true), mm);
  ASSERT_EQ(m.mesh.triangle_stiffness.size(), 12u);
  EXPECT_EQ(m.mesh.triangle_stiffness[0], 1.0);
  EXPECT_EQ(m.mesh.triangle_stiffness[11], 255.0);
  EXPECT_NEAR(m.mesh.vertices[6].x(), 1e-3, 1e-18);  // lengths are converted
}

TEST(PlyStiffness, NoPropertyNoAnnotation) {
  std::string s = ascii_cube("float", {"1", "2", "3", "4", "5", "6"}, false);
  s.replace(s.find("stiffness"), 9, "quality__");
  const LoadedMesh m = load(s);
  EXPECT_EQ(m.mesh.triangles.size(), 12u);
  EXPECT_TRUE(m.mesh.triangle_stiffness.empty());
}

TEST(PlyStiffness, NaNIsNoneAndNegativeOrInfiniteIsNoneWithOneWarning) {
  const LoadedMesh m = load(ascii_cube("double", {"nan", "-3", "inf", "400", "-1", "600"}, false));
  ASSERT_EQ(m.mesh.triangle_stiffness.size(), 12u);
  for (std::size_t t : {0u, 1u, 2u, 3u, 4u, 5u, 8u, 9u}) EXPECT_TRUE(std::isnan(m.mesh.triangle_stiffness[t])) << t;
  EXPECT_EQ(m.mesh.triangle_stiffness[6], 400.0);
  EXPECT_EQ(m.mesh.triangle_stiffness[10], 600.0);
  int warned = 0;
  for (const std::string& w : m.report.warnings) {
    if (w.find("stiffness") != std::string::npos) {
      ++warned;
      EXPECT_NE(w.find("3 face stiffness"), std::string::npos) << w;
      EXPECT_NE(w.find("triangle 3"), std::string::npos) << w;
    }
  }
  EXPECT_EQ(warned, 1);
}

TEST(PlyStiffness, BinaryBothByteOrdersAnyNumericType) {
  for (bool big : {false, true}) {
    for (const char* type : {"double", "float", "int", "ushort"}) {
      std::string s = "ply\nformat ";
      s += big ? "binary_big_endian" : "binary_little_endian";
      s += " 1.0\nelement vertex 8\nproperty double x\nproperty double y\nproperty double z\n"
           "element face 6\nproperty uchar flags\nproperty list uchar uint vertex_indices\n"
           "property ";
      s += type;
      s += " stiffness\nend_header\n";
      for (const auto& v : kCube)
        for (double c : v) put<double>(s, c, big);
      for (int f = 0; f < 6; ++f) {
        put<uint8_t>(s, 7, big);
        put<uint8_t>(s, 4, big);
        for (int c : kQuads[f]) put<uint32_t>(s, static_cast<uint32_t>(c), big);
        const double k = 250.0 * (f + 1);
        const std::string t = type;
        if (t == "double") put<double>(s, k, big);
        else if (t == "float") put<float>(s, static_cast<float>(k), big);
        else if (t == "int") put<int32_t>(s, static_cast<int32_t>(k), big);
        else put<uint16_t>(s, static_cast<uint16_t>(k), big);
      }
      const LoadedMesh m = load(s);
      ASSERT_EQ(m.mesh.triangle_stiffness.size(), 12u) << type << big;
      for (std::size_t t = 0; t < 12; ++t)
        EXPECT_EQ(m.mesh.triangle_stiffness[t], 250.0 * static_cast<double>(t / 2 + 1)) << type << big;
    }
  }
}

TEST(PlyStiffness, WrittenWhenPresentAndReadBackExactly) {
  const LoadedMesh m = load(ascii_cube("double", {"100", "nan", "300.25", "1e-3", "5e4", "0"}, false));
  std::string error;
  const auto bytes = encode_mesh(m.mesh, "ply", 1e-3, &error);
  ASSERT_TRUE(bytes) << error;
  EXPECT_NE(bytes->find("property double stiffness"), std::string::npos);
  LoadOptions mm;
  mm.metres_per_unit = 1e-3;
  const LoadedMesh back = load(*bytes, mm);
  ASSERT_EQ(back.mesh.triangle_stiffness.size(), 12u);
  for (std::size_t t = 0; t < 12; ++t) {
    const double a = m.mesh.triangle_stiffness[t], b = back.mesh.triangle_stiffness[t];
    EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << t << ": " << a << " " << b;
  }
  EXPECT_TRUE(back.report.warnings.empty());
  // Without an annotation (or with one of the wrong length) nothing is written.
  TriangleMesh plain = m.mesh;
  plain.triangle_stiffness.clear();
  EXPECT_EQ(encode_mesh(plain, "ply", 1.0, &error)->find("stiffness"), std::string::npos);
  plain.triangle_stiffness.assign(3, 1.0);
  EXPECT_EQ(encode_mesh(plain, "ply", 1.0, &error)->find("stiffness"), std::string::npos);
}

TEST(PlyStiffness, CleaningKeepsEachTriangleItsStiffness) {
  // A seventh face repeating the first: dropped as a duplicate, the others
  // keep their values in order.
  std::string s = ascii_cube("float", {"1", "2", "3", "4", "5", "6"}, false);
  s.replace(s.find("element face 6"), 14, "element face 7");
  s += "4 0 3 2 1 99\n";
  const LoadedMesh m = load(s);
  ASSERT_EQ(m.mesh.triangles.size(), 12u);
  ASSERT_EQ(m.mesh.triangle_stiffness.size(), 12u);
  for (std::size_t t = 0; t < 12; ++t) EXPECT_EQ(m.mesh.triangle_stiffness[t], static_cast<double>(t / 2 + 1));
}

}  // namespace
