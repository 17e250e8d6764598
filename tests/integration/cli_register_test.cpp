// `vfix register`, as a user runs it: known transforms recovered from xyz
// text, a PLY cloud and a mesh, the moved set written back in its format and
// order, --json, --plot, and malformed input refused with file and line.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/mesh_io.hpp"
#include "geometry/point_io.hpp"
#include "run_vfix.hpp"

namespace {

using Eigen::Vector3d;
using vfix::test::json_number;
using vfix::test::Result;
using vfix::test::run;

const std::string kAssets = VFIX_ASSETS;

std::string tmp(const std::string& name) { return ::testing::TempDir() + "/vfix_register_" + name; }

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// An irregular cloud (no symmetry for a rigid fit to fall into), in mm.
std::vector<Vector3d> cloud(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vector3d> p;
  for (std::size_t i = 0; i < n; ++i)
    p.emplace_back(40 * u(rng) + 10 * u(rng) * u(rng), 25 * u(rng), 10 * u(rng) * std::abs(u(rng)));
  return p;
}

struct Rigid {
  Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Vector3d(0.2, 0.5, 1).normalized()).toRotationMatrix();
  Vector3d t{6, -4, 3};  // mm
  Vector3d operator()(const Vector3d& y) const { return R * y + t; }
};

std::string fmt_point(const Vector3d& p, const char* sep) {
  char b[128];
  std::snprintf(b, sizeof b, "%.9g%s%.9g%s%.9g", p.x(), sep, p.y(), sep, p.z());
  return b;
}

std::vector<Vector3d> read_points_mm(const std::string& path) {
  vfix::geometry::PointLoadOptions o;
  o.metres_per_unit = 1e-3;
  vfix::geometry::MeshLoadError e;
  const auto pf = vfix::geometry::load_points(path, o, &e);
  EXPECT_TRUE(pf.has_value()) << e.text();
  std::vector<Vector3d> v;
  if (pf)
    for (const auto& p : pf->points) v.push_back(p * 1e3);
  return v;
}

TEST(VfixRegister, RecoversARigidTransformOfXyzTextAndWritesItBackInTheSameLayout) {
  const auto Y = cloud(150, 1);
  const Rigid T;
  std::string fixed = "# fixed: the moving set moved\n", moving = "x,y,z\n# a comment kept\n";
  for (const auto& y : Y) {
    fixed += fmt_point(T(y), " ") + "\n";
    moving += fmt_point(y, ", ") + "\n";
  }
  write_file(tmp("fixed.xyz"), fixed);
  write_file(tmp("moving.csv"), moving);
  const Result r = run("register --fixed " + tmp("fixed.xyz") + " --moving " + tmp("moving.csv") +
                       " --method rigid --tolerance 1e-10 --out " + tmp("out.csv"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("RMS"), std::string::npos) << r.out;
  const std::string out = read_file(tmp("out.csv"));
  // The same layout: header, comment, ", " separators, one line a point.
  EXPECT_EQ(out.rfind("x,y,z\n# a comment kept\n", 0), 0U) << out.substr(0, 80);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), std::count(moving.begin(), moving.end(), '\n'));
  EXPECT_EQ(std::count(out.begin(), out.end(), ','), std::count(moving.begin(), moving.end(), ','));
  const auto moved = read_points_mm(tmp("out.csv"));
  ASSERT_EQ(moved.size(), Y.size());
  double worst = 0;
  for (std::size_t i = 0; i < Y.size(); ++i) worst = std::max(worst, (moved[i] - T(Y[i])).norm());
  EXPECT_LT(worst, 1e-3) << "mm, in the file's order";
}

std::string ply_cloud_binary_le(const std::vector<Vector3d>& p) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(p.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nend_header\n";
  for (const auto& v : p) {
    for (int k = 0; k < 3; ++k) {
      const auto f = static_cast<float>(v[k]);
      s.append(reinterpret_cast<const char*>(&f), 4);
    }
    s.push_back('\x7f');
  }
  return s;
}

TEST(VfixRegister, RegistersPlyPointCloudsAndWritesAPly) {
  const auto Y = cloud(120, 2);
  const Rigid T;
  std::vector<Vector3d> X;
  for (const auto& y : Y) X.push_back(T(y));
  write_file(tmp("fixed.ply"), ply_cloud_binary_le(X));
  std::string ascii = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(Y.size()) +
                      "\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
  for (const auto& y : Y) ascii += fmt_point(y, " ") + "\n";
  write_file(tmp("moving.ply"), ascii);
  const Result r = run("register --fixed " + tmp("fixed.ply") + " --moving " + tmp("moving.ply") +
                       " --tolerance 1e-10 --json --out " + tmp("out.ply"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_LT(json_number(r.out, "rms_after_mm"), 0.01) << r.out;
  EXPECT_EQ(read_file(tmp("out.ply")).rfind("ply\n", 0), 0U);
  const auto moved = read_points_mm(tmp("out.ply"));
  ASSERT_EQ(moved.size(), Y.size());
  for (std::size_t i = 0; i < Y.size(); ++i) EXPECT_LT((moved[i] - T(Y[i])).norm(), 0.01) << i;
}

TEST(VfixRegister, RegistersAMeshOntoADeformedCopyAndKeepsItsTriangles) {
  vfix::geometry::LoadOptions lo;
  lo.metres_per_unit = 1e-3;
  lo.clean = false;
  vfix::geometry::MeshLoadError e;
  const auto phantom = vfix::geometry::load_mesh(kAssets + "/phantom.stl", lo, &e);
  ASSERT_TRUE(phantom) << e.text();
  // A smooth bend plus a shift: what a non-rigid fit should undo.
  vfix::geometry::TriangleMesh deformed = phantom->mesh;
  for (auto& v : deformed.vertices)
    v += Vector3d(0.002 * std::sin(v.y() / 0.02), 0.001, 0.0015 * std::cos(v.x() / 0.03));
  std::string why;
  ASSERT_TRUE(vfix::geometry::write_mesh(tmp("deformed.stl"), deformed, 1e-3, &why)) << why;
  const Result r = run("register --fixed " + tmp("deformed.stl") + " --moving " + kAssets +
                       "/phantom.stl --method nonrigid --max-points 300 --max-iterations 30 --json "
                       "--out " + tmp("moved.stl") + " --plot " + tmp("mesh.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  const double before = json_number(r.out, "rms_before_mm"), after = json_number(r.out, "rms_after_mm");
  EXPECT_GT(before, 0.5) << r.out;
  EXPECT_LT(after, 0.5 * before) << r.out;
  vfix::geometry::MeshLoadError e2;
  const auto moved = vfix::geometry::load_mesh(tmp("moved.stl"), lo, &e2);
  ASSERT_TRUE(moved) << e2.text();
  ASSERT_EQ(moved->mesh.triangles.size(), phantom->mesh.triangles.size());
  ASSERT_EQ(moved->mesh.vertices.size(), phantom->mesh.vertices.size());
}

TEST(VfixRegister, JsonCarriesTheReportAndThePlotIsAPng) {
  const auto Y = cloud(80, 3);
  const Rigid T;
  std::string fixed, moving;
  for (const auto& y : Y) {
    fixed += fmt_point(T(y), " ") + "\n";
    moving += fmt_point(y, "\t") + "\n";
  }
  write_file(tmp("jf.xyz"), fixed);
  write_file(tmp("jm.xyz"), moving);
  const Result r = run("register --fixed " + tmp("jf.xyz") + " --moving " + tmp("jm.xyz") +
                       " --json --quiet --plot " + tmp("plot.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key : {"\"method\": \"rigid\"", "\"iterations\"", "\"seconds\"", "\"sigma2_mm2\"",
                          "\"rms_before_mm\"", "\"rms_after_mm\"", "\"e_step_used\"",
                          "\"m_step_used\"", "\"transform\"", "\"kind\": \"xyz\"", "\"translation_mm\"", "\"registered\": 80"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
  EXPECT_GT(json_number(r.out, "iterations"), 0);
  EXPECT_GT(json_number(r.out, "rms_before_mm"), json_number(r.out, "rms_after_mm"));
  const std::string png = read_file(tmp("plot.png"));
  ASSERT_GT(png.size(), 33U);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  const auto be32 = [&](std::size_t at) {
    return (static_cast<uint32_t>(static_cast<uint8_t>(png[at])) << 24) |
           (static_cast<uint32_t>(static_cast<uint8_t>(png[at + 1])) << 16) |
           (static_cast<uint32_t>(static_cast<uint8_t>(png[at + 2])) << 8) |
           static_cast<uint32_t>(static_cast<uint8_t>(png[at + 3]));
  };
  EXPECT_EQ(be32(16), 2U * 360 + 36);  // two panels and three margins
  // Top views, side views as tall as the set is thick (40 px at least).
  EXPECT_GE(be32(20), 12U + 20 + 360 + 8 + 40 + 22 + 12);
  EXPECT_LE(be32(20), 12U + 20 + 360 + 8 + 360 + 22 + 12);
}

struct Bad {
  const char* name;
  std::string content;
  std::string expect_where;  // "" : the whole file
  std::string expect_text;
};

TEST(VfixRegister, MalformedInputIsRefusedNamingFileAndLine) {
  std::string good;
  for (const auto& p : cloud(10, 4)) good += fmt_point(p, " ") + "\n";
  write_file(tmp("good.xyz"), good);
  std::string truncated_ply = ply_cloud_binary_le(cloud(10, 5));
  truncated_ply.resize(truncated_ply.size() - 7);
  const std::vector<Bad> cases = {
      {"empty.xyz", "", "", "empty"},
      {"nan.xyz", "1 2 3\n4 5 6\nnan 1 2\n", ":line 3", "non-finite"},
      {"two.xyz", "1 2 3\n4 5\n", ":line 2", "expected 3 coordinates"},
      {"word.csv", "x,y,z\n1,2,3\n1,two,3\n", ":line 3", "expected a number for y"},
      {"few.xyz", "1 2 3\n4 5 6\n", "", "2 points (expected at least 3)"},
      {"header-only.xyz", "x y z\n", "", "no points"},
      {"binary.xyz", std::string("1 2 3\n\0\0\0", 9), ":byte 6", "control byte"},
      {"cut.ply", truncated_ply, ":byte", "truncated"},
      {"cloud.stl", "solid x\nendsolid x\n", "", "no facets"},
      {"points.foo", good, "", "unknown extension"},
  };
  // Each case as the fixed or the moving set in turn: both roles are read
  // by the same code, and one process a case keeps the test fast.
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Bad& b = cases[i];
    write_file(tmp(b.name), b.content);
    const std::string bad = tmp(b.name), ok = tmp("good.xyz");
    std::string args = "register --fixed ";
    args.append(i % 2 == 0 ? bad : ok).append(" --moving ").append(i % 2 == 0 ? ok : bad);
    const Result r = run(args);
    EXPECT_EQ(r.code, 1) << b.name << ": " << r.out;
    EXPECT_NE(r.out.find(tmp(b.name) + b.expect_where), std::string::npos) << b.name << ": " << r.out;
    EXPECT_NE(r.out.find(b.expect_text), std::string::npos) << b.name << ": " << r.out;
  }
  const Result json = run("register --json --fixed " + tmp("nan.xyz") + " --moving " + tmp("good.xyz"));
  EXPECT_EQ(json.code, 1) << json.out;
  EXPECT_NE(json.out.find("\"where\": \"line 3\""), std::string::npos) << json.out;
  const Result missing = run("register --fixed /nonexistent/f.xyz --moving " + tmp("good.xyz"));
  EXPECT_EQ(missing.code, 1) << missing.out;
  EXPECT_NE(missing.out.find("/nonexistent/f.xyz: cannot open"), std::string::npos) << missing.out;
}

TEST(VfixRegister, BadUsageExitsWithTwo) {
  std::string good;
  for (const auto& p : cloud(10, 6)) good += fmt_point(p, " ") + "\n";
  write_file(tmp("u.xyz"), good);
  const std::string g = tmp("u.xyz");
  for (const std::string& args :
       {"register --fixed " + g, "register --fixed " + g + " --moving " + g + " --method spline",
        "register --fixed " + g + " --moving " + g + " --units N",
        "register --fixed " + g + " --moving " + g + " --w 2",
        "register --fixed " + g + " --moving " + g + " --out x.stl",
        "register --fixed " + g + " --moving " + g + " --plot x.jpg",
        "register --fixed " + g + " --moving " + g + " --metod rigid", "register " + g}) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find("vfix register: "), std::string::npos) << r.out;
  }
  const Result help = run("register --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--moving"), std::string::npos);
  EXPECT_NE(run("help").out.find("register"), std::string::npos);
}

}  // namespace
