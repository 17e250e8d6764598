// Every writer's output reads back as the same mesh: exactly for OBJ, OFF
// and PLY (doubles), to float precision for binary STL.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "geometry/mesh_io.hpp"

namespace {

using vfix::geometry::TriangleMesh;
using vfix::geometry::Vec3;

TriangleMesh tetra_mm() {
  // Coordinates that are not exact in binary, in metres; written in mm.
  TriangleMesh m;
  m.vertices = {{0.0001, 0.0002, 0.0003}, {0.0101, 0.0002, 0.0003}, {0.0001, 0.0102, 0.0003},
                {0.0001, 0.0002, 0.0103}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return m;
}

class RoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(RoundTrip, WriteThenReadGivesTheMeshBack) {
  const std::string ext = GetParam();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vfix_mesh_rt_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / ("tetra" + ext);
  const TriangleMesh m = tetra_mm();
  std::string why;
  ASSERT_TRUE(vfix::geometry::write_mesh(path, m, 1e-3, &why)) << why;
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp-" + std::to_string(::getpid())));

  vfix::geometry::LoadOptions mm;
  mm.metres_per_unit = 1e-3;
  mm.units_given = true;
  vfix::geometry::MeshLoadError err;
  const auto back = vfix::geometry::load_mesh(path, mm, &err);
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(back) << err.text();
  ASSERT_EQ(back->mesh.vertices.size(), m.vertices.size());
  ASSERT_EQ(back->mesh.triangles.size(), m.triangles.size());
  // Indexed formats keep the vertex order; STL re-derives it by welding.
  if (ext != ".stl") {
    EXPECT_EQ(back->mesh.triangles, m.triangles);
  }
  EXPECT_EQ(back->report.flipped_triangles, 0u);
  EXPECT_TRUE(back->report.closed);
  // Written as v/1e-3 and read as x*1e-3: the same double only up to the
  // roundings of the conversion; float32 in STL.
  const double tol = ext != ".stl" ? 4e-18 : 1e-9;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = back->mesh.vertices[back->mesh.triangles[t][k]];
      const Vec3 b = m.vertices[m.triangles[t][k]];
      EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol) << ext << " triangle " << t << " corner " << k;
    }
}

INSTANTIATE_TEST_SUITE_P(Writers, RoundTrip, ::testing::Values(".stl", ".ply", ".obj", ".off", ".PLY"),
                         [](const auto& param_info) {
                           std::string n = param_info.param + 1;
                           return n == "PLY" ? std::string("ply_upper") : n;
                         });

TEST(MeshWrite, BinaryStlHeaderDoesNotBeginWithSolid) {
  std::string why;
  const auto bytes = vfix::geometry::encode_mesh(tetra_mm(), "stl", 1.0, &why);
  ASSERT_TRUE(bytes) << why;
  EXPECT_EQ(bytes->size(), 84u + 50u * 4u);
  EXPECT_NE(bytes->rfind("solid", 0), 0u);
}

TEST(MeshWrite, RefusesBadInputWithTheFileNamed) {
  std::string why;
  EXPECT_FALSE(vfix::geometry::write_mesh("/tmp/x.3mf", tetra_mm(), 1.0, &why));
  EXPECT_EQ(why, "/tmp/x.3mf: unknown extension '.3mf' (expected .stl, .obj, .ply or .off)");
  TriangleMesh bad = tetra_mm();
  bad.triangles.push_back({0, 1, 7});
  EXPECT_FALSE(vfix::geometry::write_mesh("/tmp/x.obj", bad, 1.0, &why));
  EXPECT_EQ(why, "/tmp/x.obj: triangle 4 refers to vertex 7, the mesh has 4");
  EXPECT_FALSE(vfix::geometry::write_mesh("/nonexistent-dir/x.obj", tetra_mm(), 1.0, &why));
  EXPECT_EQ(why.rfind("/nonexistent-dir/x.obj: cannot create: ", 0), 0u) << why;
  EXPECT_FALSE(vfix::geometry::encode_mesh(tetra_mm(), "obj", 0.0, &why));
}

}  // namespace
