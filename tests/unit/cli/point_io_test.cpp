// The point-file reader and writer (geometry/point_io.hpp): x y z text in
// its variants, PLY clouds in every encoding, mesh vertices kept as read,
// writes that keep the layout and order, refusals that name the place.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "geometry/mesh_io.hpp"
#include "geometry/point_io.hpp"

namespace {

using vfix::geometry::load_points_from_memory;
using vfix::geometry::MeshLoadError;
using vfix::geometry::parse_xyz;
using vfix::geometry::PointFile;
using vfix::geometry::PointFileKind;
using vfix::geometry::PointLoadOptions;
using vfix::geometry::Vec3;

PointFile must_load(std::string_view bytes, std::string_view ext, double unit = 1.0) {
  PointLoadOptions o;
  o.metres_per_unit = unit;
  MeshLoadError e;
  auto pf = load_points_from_memory(bytes, "t", ext, o, &e);
  EXPECT_TRUE(pf.has_value()) << e.text();
  return pf ? *pf : PointFile{};
}

MeshLoadError must_refuse(std::string_view bytes, std::string_view ext, std::size_t min_points = 1) {
  PointLoadOptions o;
  o.min_points = min_points;
  MeshLoadError e;
  EXPECT_FALSE(load_points_from_memory(bytes, "t", ext, o, &e).has_value()) << bytes;
  EXPECT_EQ(e.file, "t");
  EXPECT_FALSE(e.message.empty());
  return e;
}

TEST(PointIo, ReadsBlankAndCommaSeparatedTextWithHeaderCommentsAndCrlf) {
  const PointFile a = must_load("# scan 3\nx y z\n1 2 3\n\n 4\t5  6 # tip\n-7e-1 +8 9.5\n", "xyz", 1e-3);
  ASSERT_EQ(a.points.size(), 3U);
  EXPECT_TRUE(a.has_header);
  EXPECT_EQ(a.kind, PointFileKind::xyz);
  EXPECT_NEAR(a.points[1].z(), 0.006, 1e-15);  // mm to m, once
  EXPECT_NEAR(a.points[2].x(), -0.0007, 1e-15);
  const PointFile b = must_load("\xEF\xBB\xBFX,Y,Z\r\n1, 2 ,3\r\n4,5,6\r\n7,8,9", "csv");
  ASSERT_EQ(b.points.size(), 3U);
  EXPECT_TRUE(b.has_header);
  EXPECT_EQ(b.points[2], Vec3(7, 8, 9));
}

TEST(PointIo, WritesBackTheSameTextWithOnlyTheNumbersChanged) {
  const std::string text = "x, y, z\r\n# kept\n1.5, 2, 3 # tip\n\n4\t5\t6\n";
  const PointFile pf = must_load(text, "csv");
  std::string why;
  const auto same = vfix::geometry::encode_points(pf, pf.points, 1.0, &why);
  ASSERT_TRUE(same) << why;
  EXPECT_EQ(*same, text);  // shortest numbers read back as written
  std::vector<Vec3> moved = pf.points;
  moved[0] = Vec3(-1, 0.25, 10);
  const auto changed = vfix::geometry::encode_points(pf, moved, 1.0, &why);
  ASSERT_TRUE(changed) << why;
  EXPECT_EQ(*changed, "x, y, z\r\n# kept\n-1, 0.25, 10 # tip\n\n4\t5\t6\n");
  EXPECT_FALSE(vfix::geometry::encode_points(pf, {Vec3::Zero()}, 1.0, &why));
  EXPECT_NE(why.find("1 points to write in place of 2"), std::string::npos) << why;
}

std::string ply_header(const char* format, std::size_t n, const char* props) {
  return std::string("ply\nformat ") + format + " 1.0\ncomment a cloud\nelement vertex " +
         std::to_string(n) + "\n" + props + "end_header\n";
}

template <class T>
void put(std::string& s, T v, bool big_endian) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof v);
  if (big_endian)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  s.append(b, sizeof b);
}

TEST(PointIo, ReadsPlyCloudsInEveryEncodingAndSkipsOtherProperties) {
  const std::vector<Vec3> p = {{1, 2, 3}, {-4, 5.5, 6}, {7, 8, -9}};
  std::string ascii = ply_header("ascii", 3, "property uchar red\nproperty float x\nproperty float y\nproperty float z\n");
  for (const Vec3& v : p) ascii += "200 " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  for (bool be : {false, true}) {
    std::string bin = ply_header(be ? "binary_big_endian" : "binary_little_endian", 3,
                                 "property double x\nproperty double y\nproperty double z\nproperty uchar red\n");
    for (const Vec3& v : p) {
      for (int k = 0; k < 3; ++k) put<double>(bin, v[k], be);
      put<uint8_t>(bin, 7, be);
    }
    const PointFile pf = must_load(bin, "ply");
    EXPECT_EQ(pf.kind, PointFileKind::ply_cloud);
    EXPECT_EQ(pf.format, be ? "ply-binary-be" : "ply-binary-le");
    ASSERT_EQ(pf.points.size(), 3U);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(pf.points[i], p[i]);
  }
  const PointFile a = must_load(ascii, "PLY");
  ASSERT_EQ(a.points.size(), 3U);
  EXPECT_NEAR(a.points[1].y(), 5.5, 1e-6);
  // Written back as a PLY that reads back to the same doubles.
  std::string why;
  const auto bytes = vfix::geometry::encode_points(a, a.points, 1.0, &why);
  ASSERT_TRUE(bytes) << why;
  const PointFile back = must_load(*bytes, "ply");
  EXPECT_EQ(back.kind, PointFileKind::ply_cloud);
  EXPECT_EQ(back.points, a.points);
}

TEST(PointIo, LoadMeshStillRefusesAFacelessPlyUnlessAskedForPoints) {
  const std::string cloud = ply_header("ascii", 1, "property float x\nproperty float y\nproperty float z\n") + "1 2 3\n";
  vfix::geometry::LoadOptions lo;
  MeshLoadError e;
  EXPECT_FALSE(vfix::geometry::load_mesh_from_memory(cloud, "c", "ply", lo, &e));
  EXPECT_NE(e.message.find("a point cloud is not a surface"), std::string::npos) << e.text();
  lo.allow_point_cloud = true;
  const auto m = vfix::geometry::load_mesh_from_memory(cloud, "c", "ply", lo, &e);
  ASSERT_TRUE(m) << e.text();
  EXPECT_TRUE(m->mesh.triangles.empty());
  EXPECT_EQ(m->mesh.vertices.size(), 1U);
  // Not for the other formats: an OBJ without faces stays refused.
  EXPECT_FALSE(vfix::geometry::load_mesh_from_memory("v 1 2 3\n", "c", "obj", lo, &e));
}

TEST(PointIo, AMeshKeepsItsVerticesAsReadAndItsTrianglesOnTheWayBack) {
  // Vertex 4 repeats vertex 1, and vertex 5 is unused: cleaning would weld
  // and drop them, the points keep them.
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nv 5 5 5\nf 1 2 3\nf 1 4 3\n";
  const PointFile pf = must_load(obj, "obj");
  EXPECT_EQ(pf.kind, PointFileKind::mesh);
  ASSERT_EQ(pf.points.size(), 5U);
  EXPECT_EQ(pf.points[4], Vec3(5, 5, 5));
  std::vector<Vec3> moved = pf.points;
  for (Vec3& v : moved) v += Vec3(0, 0, 1);
  std::string why;
  const auto bytes = vfix::geometry::encode_points(pf, moved, 1.0, &why);
  ASSERT_TRUE(bytes) << why;
  const PointFile back = must_load(*bytes, "obj");
  EXPECT_EQ(back.points, moved);
  EXPECT_EQ(back.mesh.triangles, pf.mesh.triangles);
}

TEST(PointIo, RefusesMalformedTextNamingTheLineAndWhatWasExpected) {
  struct Case {
    std::string text, where, message;
  };
  const std::vector<Case> cases = {
      {"", "", "the file is empty"},
      {"# only a comment\n\n", "", "no points"},
      {"x y z\n", "", "a header and no points"},
      {"1 2 3\n4 5\n", "line 2", "expected 3 coordinates (x y z), found 2 fields"},
      {"1 2 3 4\n", "line 1", "found 4 fields"},
      {"1,2,\n", "line 1", "empty field for z"},
      {"1 2 3\nx y z\n", "line 2", "expected a number for x, found 'x'"},
      {"1 2 3\n1 2 nan\n", "line 2", "non-finite coordinate 'nan'"},
      {"1 2 3\n1 inf 2\n", "line 2", "non-finite coordinate 'inf'"},
      {"1 2 3\n1 2 1e999\n", "line 2", "expected a number for z"},
      {"1 2 3\n1 2 3a\n", "line 2", "expected a number for z, found '3a'"},
      {"x y 3\n", "line 1", "expected a number for x"},
      {std::string("1 2 3\n\x01", 7), "byte 6", "control byte 0x01"},
  };
  for (const Case& c : cases) {
    const MeshLoadError e = must_refuse(c.text, "xyz");
    EXPECT_EQ(e.where, c.where) << c.text << " -> " << e.text();
    EXPECT_NE(e.message.find(c.message), std::string::npos) << c.text << " -> " << e.text();
  }
  const MeshLoadError few = must_refuse("1 2 3\n4 5 6\n", "xyz", 3);
  EXPECT_EQ(few.message, "2 points (expected at least 3)");
  EXPECT_NE(must_refuse("1 2 3\n", "las").message.find("unknown extension 'las'"), std::string::npos);
}

TEST(PointIo, RefusesMalformedPlyNamingTheByte) {
  std::string bin = ply_header("binary_little_endian", 2, "property float x\nproperty float y\nproperty float z\n");
  const std::size_t body = bin.size();
  for (int i = 0; i < 5; ++i) put<float>(bin, 1.0f, false);
  const MeshLoadError e = must_refuse(bin, "ply");
  EXPECT_EQ(e.where, "byte " + std::to_string(body)) << e.text();
  EXPECT_NE(e.message.find("truncated"), std::string::npos) << e.text();
  std::string nan = ply_header("ascii", 1, "property float x\nproperty float y\nproperty float z\n") + "1 nan 2\n";
  EXPECT_NE(must_refuse(nan, "ply").message.find("non-finite"), std::string::npos);
  EXPECT_NE(must_refuse(ply_header("ascii", 0, "property float x\nproperty float y\nproperty float z\n"), "ply", 3)
                .message.find("0 points (expected at least 3)"),
            std::string::npos);
}

}  // namespace
