// The readers on the awkward files of tests/data/meshes (made by
// make_awkward.py there): each good one gives the unit cube (or the
// tetrahedron) it encodes; each bad one is refused with the exact position
// and message.
#include <gtest/gtest.h>

#include <string>

#include "geometry/mesh_io.hpp"

namespace {

using vfix::geometry::load_mesh;
using vfix::geometry::load_mesh_from_memory;
using vfix::geometry::LoadedMesh;
using vfix::geometry::LoadOptions;
using vfix::geometry::MeshLoadError;

std::string data(const std::string& name) { return std::string(VFIX_MESH_DATA_DIR) + "/" + name; }

struct Good {
  const char* file;
  const char* format;
  std::size_t vertices_in, triangles_in, polygons, welded;
  double volume;
};

class GoodFile : public ::testing::TestWithParam<Good> {};

TEST_P(GoodFile, LoadsAsAClosedOutwardSolid) {
  const Good& g = GetParam();
  MeshLoadError err;
  const auto m = load_mesh(data(g.file), {}, &err);
  ASSERT_TRUE(m) << err.text();
  EXPECT_EQ(m->format, g.format);
  const auto& r = m->report;
  EXPECT_EQ(r.vertices_in, g.vertices_in);
  EXPECT_EQ(r.triangles_in, g.triangles_in);
  EXPECT_EQ(r.polygons_triangulated, g.polygons);
  EXPECT_EQ(r.welded_vertices, g.welded);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_EQ(r.components, 1u);
  ASSERT_TRUE(r.volume);
  EXPECT_NEAR(*r.volume, g.volume, 1e-12);
  EXPECT_EQ(r.flipped_triangles, 0u) << "these files are already outward";
  EXPECT_TRUE(r.units_assumed);
}

INSTANTIATE_TEST_SUITE_P(
    AwkwardFiles, GoodFile,
    ::testing::Values(
        // CRLF, tabs, scientific notation, "endsolid cube".
        Good{"cube_ascii_crlf.stl", "stl-ascii", 36, 12, 0, 28, 1.0},
        // Binary, its header beginning with "solid"; upper-case extension.
        Good{"cube_binary_solid_header.STL", "stl-binary", 36, 12, 0, 28, 1.0},
        // Quads, "f 1/1/1", "f 1//1", "f 1/2", negative indices, a missing .mtl.
        Good{"cube_quads_refs.obj", "obj", 8, 12, 6, 0, 1.0},
        Good{"CUBE_UPPER.OBJ", "obj", 8, 12, 0, 0, 1.0},
        // Extra vertex properties in odd order, x y z not first, another element.
        Good{"cube_ascii_extra_props.ply", "ply-ascii", 8, 12, 6, 0, 1.0},
        // uchar/int lists, a float list on faces, an element after the faces.
        Good{"cube_binary_le.ply", "ply-binary-le", 8, 12, 6, 0, 1.0},
        // Big endian, double coordinates, int/uint lists.
        Good{"cube_binary_be.ply", "ply-binary-be", 8, 12, 6, 0, 1.0},
        // Comments, blank lines, counts without the edge count, face colours.
        Good{"cube_comments.off", "off", 8, 12, 6, 0, 1.0},
        Good{"tetra_counts_on_header.off", "off", 4, 4, 0, 0, 1.0 / 6},
        Good{"tetra_no_header.off", "off", 4, 4, 0, 0, 1.0 / 6}),
    [](const auto& param_info) {
      std::string n = param_info.param.file;
      for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return n;
    });

struct Bad {
  const char* file;
  const char* where;
  const char* message;
};

class BadFile : public ::testing::TestWithParam<Bad> {};

TEST_P(BadFile, IsRefusedWithPositionAndReason) {
  const Bad& b = GetParam();
  MeshLoadError err;
  const auto m = load_mesh(data(b.file), {}, &err);
  ASSERT_FALSE(m) << b.file << " loaded";
  EXPECT_EQ(err.file, data(b.file));
  EXPECT_EQ(err.where, b.where);
  EXPECT_EQ(err.message, b.message);
  const std::string prefix = std::string(b.where).empty() ? data(b.file) + ": "
                                                          : data(b.file) + ":" + b.where + ": ";
  EXPECT_EQ(err.text(), prefix + b.message);
}

INSTANTIATE_TEST_SUITE_P(
    AwkwardFiles, BadFile,
    ::testing::Values(
        Bad{"empty.stl", "", "the file is empty (expected a mesh)"},
        Bad{"stl_garbage.stl", "",
            "not an STL file: 6 bytes are too few for a binary STL (84-byte header and count) "
            "and it does not begin with 'solid' as an ASCII STL does"},
        Bad{"stl_binary_truncated.stl", "byte 354",
            "binary STL truncated: the count at byte 80 declares 12 triangles, which need 684 "
            "bytes; the file ends after 354 bytes, inside triangle 6"},
        // A count of 2^32-1 in a 184-byte file: refused before any allocation.
        Bad{"stl_huge_count.stl", "byte 184",
            "binary STL truncated: the count at byte 80 declares 4294967295 triangles, which "
            "need 214748364834 bytes; the file ends after 184 bytes, inside triangle 3"},
        Bad{"stl_binary_nan.stl", "byte 262",
            "triangle 4, vertex 2: non-finite coordinate (expected a finite float32)"},
        Bad{"stl_binary_zero_count.stl", "byte 80",
            "the binary STL header declares 0 triangles (expected at least one)"},
        Bad{"stl_ascii_nan.stl", "line 6", "non-finite coordinate 'nan' (expected a finite number)"},
        Bad{"stl_ascii_typo.stl", "line 3", "expected 'loop', found 'lop'"},
        Bad{"stl_ascii_truncated.stl", "line 5",
            "expected a vertex coordinate, found the end of the file"},
        Bad{"obj_bad_number.obj", "line 2", "expected a vertex coordinate (a number), found 'abc'"},
        Bad{"obj_binary_garbage.obj", "line 2",
            "byte 8 is a control byte '\\x00' (expected OBJ text): this is not an OBJ file"},
        Bad{"obj_index_out_of_range.obj", "line 5",
            "vertex index 9 out of range: the file defines 3 vertices (expected 1..3)"},
        Bad{"obj_inf.obj", "line 2", "non-finite coordinate 'inf' (expected a finite number)"},
        Bad{"obj_point_cloud.obj", "",
            "3 vertices but no faces (expected 'f' statements: a point cloud is not a surface)"},
        Bad{"obj_relative_before_first.obj", "line 3",
            "relative vertex index -3 reaches before the first vertex (2 vertices defined so far)"},
        Bad{"obj_two_corners.obj", "line 3", "a face with 2 vertices (expected at least 3)"},
        Bad{"ply_bad_type.ply", "line 4",
            "unknown property type 'flot' (expected char, uchar, short, ushort, int, uint, "
            "float, double or their sized names)"},
        Bad{"ply_body_short.ply", "byte 546",
            "PLY body truncated: list 'texcoord' of face 4 of 6 declares 2 items of 4 bytes, the "
            "file has 5 left"},
        Bad{"ply_huge_count.ply", "byte 339",
            "PLY body truncated: element 'vertex' needs 4000000000 x 15 bytes from here, the "
            "file has 281 left"},
        Bad{"ply_index_out_of_range.ply", "line 14",
            "vertex index 3 out of range (expected 0..2: the file has 3 vertices)"},
        Bad{"ply_no_end_header.ply", "line 4", "the header has no 'end_header' line"},
        Bad{"ply_not_ply.ply", "line 1", "expected 'ply' as the first line, found 'plx'"},
        Bad{"off_4d.off", "line 1", "'4OFF' is a 4- or n-dimensional OFF (expected 3D vertices)"},
        Bad{"off_bad_index.off", "line 7",
            "vertex index 4 out of range (expected 0..3: the file has 4 vertices)"},
        Bad{"off_huge_count.off", "line 3",
            "expected vertex 2 of 4000000000, found the end of the file"},
        Bad{"off_short.off", "line 4", "expected vertex 3 of 4, found the end of the file"}),
    [](const auto& param_info) {
      std::string n = param_info.param.file;
      for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return n;
    });

TEST(MeshLoad, UnitsConvertOnceToMetres) {
  LoadOptions mm;
  mm.metres_per_unit = 1e-3;
  mm.units_name = "mm";
  mm.units_given = true;
  MeshLoadError err;
  const auto m = load_mesh(data("cube_30mm_binary.stl"), mm, &err);
  ASSERT_TRUE(m) << err.text();
  EXPECT_NEAR((m->report.bbox_max - m->report.bbox_min).maxCoeff(), 0.030, 1e-9);
  ASSERT_TRUE(m->report.volume);
  EXPECT_NEAR(*m->report.volume, 2.7e-5, 1e-12);
  EXPECT_NEAR(m->report.area, 6 * 9e-4, 1e-12);
  EXPECT_FALSE(m->report.units_assumed);
  EXPECT_TRUE(m->report.warnings.empty());
  for (const auto& v : m->mesh.vertices) EXPECT_LE(v.maxCoeff(), 0.030 + 1e-12);
}

TEST(MeshLoad, AMillimetreFileReadAsMetresGetsAWarning) {
  const auto m = load_mesh(data("cube_30mm_binary.stl"), {}, nullptr);
  ASSERT_TRUE(m);
  ASSERT_EQ(m->report.warnings.size(), 1u);
  EXPECT_EQ(m->report.warnings[0],
            "the mesh is 30 m across in metres: if the file is in millimetres, give its unit "
            "(units mm)");
}

TEST(MeshLoad, TrailingBytesAfterABinaryStlAreAWarning) {
  const auto m = load_mesh(data("stl_binary_trailing_bytes.stl"), {}, nullptr);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->format, "stl-binary");
  ASSERT_EQ(m->report.warnings.size(), 1u);
  EXPECT_EQ(m->report.warnings[0], "7 bytes after the last of the 12 triangles (byte 684 on) ignored");
}

TEST(MeshLoad, AnOpenCubeLoadsWithAWarning) {
  const auto m = load_mesh(data("cube_open.off"), {}, nullptr);
  ASSERT_TRUE(m);
  EXPECT_FALSE(m->report.closed);
  EXPECT_EQ(m->report.boundary_edges, 4u);
  EXPECT_FALSE(m->report.volume);
  ASSERT_EQ(m->report.warnings.size(), 1u);
  EXPECT_EQ(m->report.warnings[0].rfind("open: 4 boundary edges", 0), 0u) << m->report.warnings[0];
}

TEST(MeshLoad, UnknownExtensionAndMissingFileAreRefused) {
  MeshLoadError err;
  EXPECT_FALSE(load_mesh("model.step", {}, &err));
  EXPECT_EQ(err.text(), "model.step: unknown extension '.step' (expected .stl, .obj, .ply or .off)");
  EXPECT_FALSE(load_mesh(data("does_not_exist.stl"), {}, &err));
  EXPECT_EQ(err.message, "cannot open: No such file or directory");
  EXPECT_FALSE(load_mesh(VFIX_MESH_DATA_DIR, {}, &err)) << "a directory without extension";
}

TEST(MeshLoad, FromMemoryRecognisesTheFormatWithoutAHint) {
  const std::string off = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const std::string stl =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid t\n";
  for (const auto& [bytes, fmt] : {std::pair{off, "off"}, std::pair{ply, "ply-ascii"},
                                   std::pair{obj, "obj"}, std::pair{stl, "stl-ascii"}}) {
    MeshLoadError err;
    const auto m = load_mesh_from_memory(bytes, "mem", "", {}, &err);
    ASSERT_TRUE(m) << fmt << ": " << err.text();
    EXPECT_EQ(m->format, fmt);
    EXPECT_EQ(m->report.triangles, 1u);
    EXPECT_EQ(m->report.boundary_edges, 3u);
  }
  MeshLoadError err;
  EXPECT_FALSE(load_mesh_from_memory(obj, "mem", ".3ds", {}, &err));
  EXPECT_EQ(err.text(), "mem: unknown mesh format '3ds' (expected stl, obj, ply or off)");
}

TEST(MeshLoad, AllDegenerateTrianglesAreRefused) {
  MeshLoadError err;
  const auto m = load_mesh_from_memory("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n", "line.obj",
                                       "obj", {}, &err);
  ASSERT_FALSE(m);
  EXPECT_EQ(err.text(),
            "line.obj: all 2 triangles are degenerate or repeated (expected a surface with area)");
}

TEST(MeshLoad, ANonPositiveUnitIsRefused) {
  LoadOptions o;
  o.metres_per_unit = 0;
  MeshLoadError err;
  EXPECT_FALSE(load_mesh_from_memory("v 0 0 0\n", "u.obj", "obj", o, &err));
  EXPECT_EQ(err.message, "the unit must be a positive length (got 0 m per file unit)");
}

TEST(MeshLoad, CoordinatesThatOverflowInMetresAreRefused) {
  LoadOptions km;
  km.metres_per_unit = 1e3;
  MeshLoadError err;
  EXPECT_FALSE(load_mesh_from_memory("v 0 0 0\nv 1e306 0 0\nv 0 1 0\nf 1 2 3\n", "big.obj", "obj",
                                     km, &err));
  EXPECT_EQ(err.message,
            "vertex 2 overflows when converted to metres (expected a coordinate below 1e308 m)");
}

TEST(MeshLoad, AsciiStlWithoutEndsolidAndWithSeveralSolids) {
  const std::string two =
      "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid a\nsolid b\nfacet normal 0 0 1\nouter loop\nvertex 5 0 0\n"
      "vertex 6 0 0\nvertex 5 1 0\nendloop\nendfacet\n";
  MeshLoadError err;
  const auto m = load_mesh_from_memory(two, "two.stl", "stl", {}, &err);
  ASSERT_TRUE(m) << err.text();
  EXPECT_EQ(m->report.triangles, 2u);
  EXPECT_EQ(m->report.components, 2u);
  ASSERT_FALSE(m->report.warnings.empty());
  EXPECT_EQ(m->report.warnings[0], "no 'endsolid' at the end of the file (it may be truncated)");
}

TEST(MeshLoad, PlyFacesDeclaredAsFloatsAreRefused) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar float vertex_indices\nend_header\n";
  MeshLoadError err;
  EXPECT_FALSE(load_mesh_from_memory(ply, "f.ply", "ply", {}, &err));
  EXPECT_EQ(err.where, "line 8");
  EXPECT_EQ(err.message,
            "the face indices are declared as floating point (expected an integer type: int, uint, ...)");
}

TEST(MeshLoad, ObjForwardReferencesAndUnknownStatements) {
  // A face may name vertices defined after it; an unknown statement is
  // skipped with one warning.
  MeshLoadError err;
  const auto m = load_mesh_from_memory("f 1 2 3\nv 0 0 0\nv 1 0 0\nfoo bar\nv 0 1 0\n", "fwd.obj",
                                       "obj", {}, &err);
  ASSERT_TRUE(m) << err.text();
  EXPECT_EQ(m->report.triangles, 1u);
  ASSERT_FALSE(m->report.warnings.empty());
  EXPECT_EQ(m->report.warnings[0], "1 unknown statement(s) ignored, the first 'foo' at line 4");
}

TEST(MeshLoad, AnElementWithoutPropertiesCostsNothingHoweverManyItCounts) {
  // Four billion records of zero bytes: must not loop over them.
  const std::string header =
      "element nothing 4000000000\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string ascii = "ply\nformat ascii 1.0\n" + header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  std::string binary = "ply\nformat binary_little_endian 1.0\n" + header;
  for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f})
    binary.append(reinterpret_cast<const char*>(&f), 4);
  binary += '\3';
  for (int32_t i : {0, 1, 2}) binary.append(reinterpret_cast<const char*>(&i), 4);
  for (const std::string& bytes : {ascii, binary}) {
    MeshLoadError err;
    const auto m = load_mesh_from_memory(bytes, "nothing.ply", "ply", {}, &err);
    ASSERT_TRUE(m) << err.text();
    EXPECT_EQ(m->report.triangles, 1u);
  }
}

TEST(MeshLoad, AUtf8ByteOrderMarkBeforeTextIsSkipped) {
  const std::string bom = "\xEF\xBB\xBF";
  const std::string obj = bom + "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const std::string off = bom + "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string stl = bom +
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid t\n";
  for (const auto& [bytes, fmt] : {std::pair{obj, "obj"}, std::pair{off, "off"}, std::pair{stl, "stl"}}) {
    MeshLoadError err;
    const auto m = load_mesh_from_memory(bytes, "bom", fmt, {}, &err);
    ASSERT_TRUE(m) << fmt << ": " << err.text();
    EXPECT_EQ(m->report.triangles, 1u);
  }
}

}  // namespace
