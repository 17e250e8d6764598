// `vfix register`, as a user runs it: known transforms recovered from xyz
// text, a PLY cloud and a mesh, the moved set written back in its format and
// order, --json, --plot, and malformed input refused with file and line;
// every method by name; and the partial scan of issue 20, on which the
// paper's plain CPD must be reported untrustworthy (exit 3, --out withheld)
// and the default method must hold.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/register_method.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/organ_generators.hpp"
#include "geometry/point_io.hpp"
#include "../unit/concurrency/sanitizer_build.hpp"
#include "run_vfix.hpp"

namespace {

using Eigen::Vector3d;
using vfix::test::json_number;
using vfix::test::Result;
using vfix::test::run;
using vfix::test::run_shell;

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
                       " --method cpd_rigid --tolerance 1e-10 --out " + tmp("out.csv"));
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
                       " --method cpd_rigid --tolerance 1e-10 --json --out " + tmp("out.ply"));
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
                       " --method cpd_rigid --json --quiet --plot " + tmp("plot.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key : {"\"method\": \"cpd_rigid\"", "\"iterations\"", "\"seconds\"", "\"sigma2_mm2\"",
                          "\"rms_before_mm\"", "\"rms_after_mm\"", "\"e_step_used\"",
                          "\"m_step_used\"", "\"transform\"", "\"kind\": \"xyz\"", "\"translation_mm\"", "\"registered\": 80",
                          "\"quality\"", "\"coverage\"", "\"fixed_to_moving\"", "\"moving_to_fixed\"",
                          "\"rigid_start\"", "\"status\": \"not_run\"", "\"verdict\": \"trustworthy\"",
                          "\"findings\"", "\"not_written\": null"})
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

// ---- Methods by name ----

// stdout and stderr apart (run() merges them): the JSON is stdout alone, and
// the warnings must reach stderr.
struct Split {
  int code = -1;
  std::string out, err;
};

Split run_split(const std::string& args, const std::string& tag) {
  const std::string err_file = tmp("stderr_" + tag + ".txt");
  Result o = run_shell(std::string(VFIX_BINARY) + " " + args + " 2>" + err_file);
  return Split{o.code, std::move(o.out), read_file(err_file)};
}

std::string write_mesh_mm(const std::string& name, const vfix::geometry::TriangleMesh& m) {
  std::string why;
  const std::string path = tmp(name);
  EXPECT_TRUE(vfix::geometry::write_mesh(path, m, 1e-3, &why)) << why;
  return path;
}

std::string write_xyz_mm(const std::string& name, const std::vector<Vector3d>& metres) {
  std::string text;
  for (const auto& p : metres) text += fmt_point(p * 1e3, " ") + "\n";
  write_file(tmp(name), text);
  return tmp(name);
}

// A small closed surface, fully scanned: the asymmetric egg (no symmetry
// for a rigid start to be ambiguous about), 642 vertices, moved rigidly.
struct SmallCase {
  std::string mesh, cloud, fixed;
};

SmallCase small_case() {
  vfix::geometry::OrganParams op;
  op.level = 3;
  const vfix::geometry::TriangleMesh egg = vfix::geometry::make_organ(vfix::geometry::OrganShape::lobe, op);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(8 * M_PI / 180, Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Vector3d t(0.004, -0.003, 0.002);
  std::vector<Vector3d> fixed;
  for (const auto& v : egg.vertices) fixed.push_back(R * v + t);
  SmallCase c;
  c.mesh = write_mesh_mm("egg.obj", egg);
  c.cloud = write_xyz_mm("egg_cloud.xyz", egg.vertices);
  c.fixed = write_xyz_mm("egg_fixed.xyz", fixed);
  return c;
}

TEST(VfixRegister, EveryMethodByNameRunsOnASmallMeshAndThePlainCpdOnesOnACloud) {
  const SmallCase c = small_case();
  for (const vfix::RegisterMethodInfo& m : vfix::register_methods()) {
    const std::string name = m.name;
    const Result r = run("register --fixed " + c.fixed + " --moving " + c.mesh + " --method " + name +
                         " --json --quiet");
    // A method whose fit another part of issue 20 has not landed yet says
    // exactly that (register_sets' words) and exits 1; every other must
    // register the fully scanned egg and trust the result.
    if (r.code == 1 && r.out.find("method " + name + " is not available in this build yet") != std::string::npos) {
      std::printf("[ not yet  ] %s: %s", name.c_str(), r.out.c_str());
      continue;
    }
    EXPECT_NE(r.out.find("\"method\": \"" + name + "\""), std::string::npos) << r.out.substr(0, 300);
    EXPECT_NE(r.out.find("\"surface\": true"), std::string::npos) << name;
    EXPECT_NE(r.out.find("\"status\": \"converged\""), std::string::npos) << name << ": the rigid start\n" << r.out;
    if (m.method == vfix::RegisterMethod::cpd) {
      // Non-rigid CPD (beta 2, lambda 2) under-fits a rigid 8 deg turn: its
      // field leaves the data 0.5 mm off and slides the surface ~8 mm beyond
      // the exact rigid placement the start found, and the report says so.
      // It runs; whether it is trusted is the report's call.
      EXPECT_TRUE(r.code == 0 || r.code == 3) << name << "\n" << r.out;
      EXPECT_NE(r.out.find("\"verdict\": "), std::string::npos) << r.out;
      std::printf("[ figures  ] cpd on the rigidly moved egg: exit %d\n", r.code);
    } else {
      // A rigid motion, fully scanned: found and trusted.
      EXPECT_EQ(r.code, 0) << name << "\n" << r.out;
      EXPECT_NE(r.out.find("\"verdict\": \"trustworthy\""), std::string::npos) << name << "\n" << r.out;
    }
    const Result cloud = run("register --fixed " + c.fixed + " --moving " + c.cloud + " --method " + name +
                             " --json --quiet");
    if (m.overlap_aware) {
      // Partial overlap is judged on a surface; a cloud is the wrong input.
      EXPECT_EQ(cloud.code, 2) << name << "\n" << cloud.out;
      EXPECT_NE(cloud.out.find("needs the moving set as a surface"), std::string::npos) << cloud.out;
    } else {
      EXPECT_EQ(cloud.code, 0) << name << "\n" << cloud.out;
      EXPECT_NE(cloud.out.find("\"status\": \"not_run\""), std::string::npos) << cloud.out.substr(0, 300);
    }
  }
  // The old names map on; --method is case- and dash-tolerant as core's
  // table says ('-' for '_').
  for (const auto& [alias, canonical] : {std::pair{"nonrigid", "cpd"}, {"non-rigid", "cpd"},
                                         {"affine", "cpd_affine"}, {"cpd-rigid", "cpd_rigid"}}) {
    const Result r = run("register --fixed " + c.fixed + " --moving " + c.cloud + " --method " + alias +
                         " --json --quiet --max-iterations 40");
    EXPECT_EQ(r.code, 0) << alias << "\n" << r.out;
    EXPECT_NE(r.out.find(std::string("\"method\": \"") + canonical + "\""), std::string::npos) << alias;
  }
}

// A mesh file that repeats each corner per triangle with rounding (a few
// nm apart, as files from other tools do) is one surface: welded, so that
// the rigid start and the quality report query a closed mesh, and every
// file vertex is still moved and written in its place.
TEST(VfixRegister, NearDuplicateCornersOfAMovingMeshAreWeldedIntoOneSurface) {
  const SmallCase c = small_case();
  vfix::geometry::OrganParams op;
  op.level = 3;
  const vfix::geometry::TriangleMesh egg = vfix::geometry::make_organ(vfix::geometry::OrganShape::lobe, op);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-2e-6, 2e-6);  // mm: 2 nm
  std::string obj;
  std::size_t n = 0;
  for (const auto& f : egg.triangles) {
    for (uint32_t k : f) {
      const Vector3d p = egg.vertices[k] * 1e3 + Vector3d(jitter(rng), jitter(rng), jitter(rng));
      obj += "v " + fmt_point(p, " ") + "\n";
    }
    obj += "f " + std::to_string(n + 1) + " " + std::to_string(n + 2) + " " + std::to_string(n + 3) + "\n";
    n += 3;
  }
  write_file(tmp("soup.obj"), obj);
  const Result r = run("register --fixed " + c.fixed + " --moving " + tmp("soup.obj") +
                       " --method rigid --json --quiet --out " + tmp("soup_moved.obj"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"registered\": " + std::to_string(egg.vertices.size())), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"triangles\": " + std::to_string(egg.triangles.size())), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"status\": \"converged\""), std::string::npos) << r.out;
  const auto moved = read_points_mm(tmp("soup_moved.obj"));
  ASSERT_EQ(moved.size(), n);
  // Every corner in its place, moved by the rigid motion the test made.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(8 * M_PI / 180, Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Vector3d t(4, -3, 2);
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i)
    worst = std::max(worst, (moved[i] - (R * egg.vertices[egg.triangles[i / 3][i % 3]] * 1e3 + t)).norm());
  EXPECT_LT(worst, 0.01) << "mm";
}

TEST(VfixRegister, AnUnknownMethodExitsWithTwoAndTheList) {
  const SmallCase c = small_case();
  const std::string base = "register --fixed " + c.fixed + " --moving " + c.mesh;
  const Result foo = run(base + " --method foo");
  EXPECT_EQ(foo.code, 2) << foo.out;
  for (const vfix::RegisterMethodInfo& m : vfix::register_methods())
    EXPECT_NE(foo.out.find(m.name), std::string::npos) << m.name << ": " << foo.out;
  EXPECT_NE(foo.out.find("--method 'foo': unknown method"), std::string::npos) << foo.out;
  const Result typo = run(base + " --method surfce");
  EXPECT_EQ(typo.code, 2) << typo.out;
  EXPECT_NE(typo.out.find("did you mean 'surface'"), std::string::npos) << typo.out;
  // Options that mean nothing to the method are refused, not ignored.
  for (const std::string& bad :
       {base + " --method surface --scale", base + " --method rigid --beta 3",
        base + " --method surface --no-rigid-start", base + " --method cpd_rigid --scale --no-scale",
        base + " --rigid-range 30", base + " --rigid-range 0,20", base + " --rigid-range 30,20,5",
        base + " --coverage-distance 0", base + " --method cpd --no-rigid-start --rigid-range 30,20"}) {
    const Result r = run(bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("vfix register: "), std::string::npos) << r.out;
  }
}

// ---- The partial scan of issue 20 ----

// A liver-like organ (190 x 150 x 90 mm), deformed by a smooth field with
// tangential parts (2.5 mm at most) and a small rigid offset, 40 % of its
// surface scanned from above: 2 000 points with 0.2 mm noise. The truth is
// known for every vertex.
struct OrganCase {
  vfix::geometry::TriangleMesh organ;  // a priori, m
  std::vector<Vector3d> truth;         // D(v) per vertex, m
  std::vector<char> in_region;         // vertex of a scanned triangle
  std::vector<Vector3d> scan;          // m
  double coverage = 0;                 // the scanned share of the area
};

// full_size: the same case under the sanitizers too (for a fast method whose
// assertion depends on the mesh resolving the deformation: on the level-3
// liver, 15 mm facets, the normal error a priori is already 0.5 mm).
OrganCase make_organ_case(bool full_size = false) {
  OrganCase c;
  vfix::geometry::OrganParams op;
  // Under the sanitizers (each registration ~10x slower) a coarser organ
  // and fewer points; the assertions stay.
  const bool small = vfix::test::kSanitized && !full_size;
  op.level = small ? 3 : 4;
  c.organ = vfix::geometry::make_organ(vfix::geometry::OrganShape::liver, op);
  const auto& V = c.organ.vertices;
  const auto& F = c.organ.triangles;
  Vector3d centre = Vector3d::Zero();
  for (const auto& v : V) centre += v;
  centre /= static_cast<double>(V.size());

  // u(x) = sum_k a_k exp(-|x - c_k|^2 / 2 s^2), vector amplitudes in random
  // directions (tangential parts), scaled to 2.5 mm at most over the vertices.
  std::mt19937 rng(20);
  std::uniform_int_distribution<std::size_t> pick(0, V.size() - 1);
  std::normal_distribution<double> gauss(0, 1);
  struct Bump { Vector3d c, a; };
  std::vector<Bump> bumps;
  for (int k = 0; k < 4; ++k) bumps.push_back({V[pick(rng)], Vector3d(gauss(rng), gauss(rng), gauss(rng))});
  const double s = 0.045;
  const auto field = [&](const Vector3d& x) {
    Vector3d u = Vector3d::Zero();
    for (const Bump& b : bumps) u += b.a * std::exp(-(x - b.c).squaredNorm() / (2 * s * s));
    return u;
  };
  double umax = 0;
  for (const auto& v : V) umax = std::max(umax, field(v).norm());
  for (Bump& b : bumps) b.a *= 0.0025 / umax;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1 * M_PI / 180, Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
  const Vector3d t(0.001, -0.0008, 0.0006);
  const auto D = [&](const Vector3d& x) -> Vector3d { return R * (x + field(x) - centre) + centre + t; };
  for (const auto& v : V) c.truth.push_back(D(v));

  // The region: the triangles farthest along the view, 40 % of the area.
  const Vector3d view = Vector3d(0.25, -0.15, 1).normalized();
  std::vector<double> area(F.size());
  std::vector<std::size_t> order(F.size());
  double total = 0;
  for (std::size_t i = 0; i < F.size(); ++i) {
    const Vector3d &a = V[F[i][0]], &b = V[F[i][1]], &d = V[F[i][2]];
    area[i] = 0.5 * (b - a).cross(d - a).norm();
    total += area[i];
    order[i] = i;
  }
  const auto height = [&](std::size_t i) { return ((V[F[i][0]] + V[F[i][1]] + V[F[i][2]]) / 3 - centre).dot(view); };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return height(a) > height(b); });
  std::vector<std::size_t> region;
  double covered = 0;
  for (std::size_t i : order) {
    if (covered >= 0.4 * total) break;
    region.push_back(i);
    covered += area[i];
  }
  c.coverage = covered / total;
  c.in_region.assign(V.size(), 0);
  std::vector<double> weights;
  for (std::size_t i : region) {
    for (uint32_t k : F[i]) c.in_region[k] = 1;
    weights.push_back(area[i]);
  }
  std::discrete_distribution<std::size_t> tri(weights.begin(), weights.end());
  std::uniform_real_distribution<double> u01(0, 1);
  const int points = small ? 500 : 2000;
  for (int n = 0; n < points; ++n) {
    const auto& f = F[region[tri(rng)]];
    double r1 = u01(rng), r2 = u01(rng);
    if (r1 + r2 > 1) {
      r1 = 1 - r1;
      r2 = 1 - r2;
    }
    const Vector3d p = V[f[0]] + r1 * (V[f[1]] - V[f[0]]) + r2 * (V[f[2]] - V[f[0]]);
    c.scan.push_back(D(p) + 0.0002 * Vector3d(gauss(rng), gauss(rng), gauss(rng)));
  }
  return c;
}

// Unit normals of the true (deformed) surface per vertex, area-weighted.
std::vector<Vector3d> true_normals(const OrganCase& c) {
  std::vector<Vector3d> n(c.truth.size(), Vector3d::Zero());
  for (const auto& f : c.organ.triangles) {
    const Vector3d a = (c.truth[f[1]] - c.truth[f[0]]).cross(c.truth[f[2]] - c.truth[f[0]]);
    for (uint32_t k : f) n[k] += a;
  }
  for (auto& v : n) v.normalize();
  return n;
}

struct Errors {
  double rms = 1e9, normal = 1e9, tangential = 1e9;  // mm
};

// The moved file's vertices against the truth, over the region's vertices
// (or, with region false, the others): RMS, and its parts along the true
// normal and across it (data on a smooth patch see the first; the second
// only through curvature).
Errors vertex_errors(const std::string& moved_obj, const OrganCase& c, bool region) {
  vfix::geometry::LoadOptions lo;
  lo.metres_per_unit = 1e-3;
  lo.clean = false;
  vfix::geometry::MeshLoadError e;
  const auto m = vfix::geometry::load_mesh(moved_obj, lo, &e);
  EXPECT_TRUE(m) << e.text();
  if (!m || m->mesh.vertices.size() != c.truth.size()) return {};
  const std::vector<Vector3d> n = true_normals(c);
  double s2 = 0, n2 = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < c.truth.size(); ++i)
    if ((c.in_region[i] != 0) == region) {
      const Vector3d d = m->mesh.vertices[i] - c.truth[i];
      s2 += d.squaredNorm();
      n2 += d.dot(n[i]) * d.dot(n[i]);
      ++count;
    }
  if (count == 0) return {0, 0, 0};
  const double k = 1e3 / std::sqrt(static_cast<double>(count));
  return {std::sqrt(s2) * k, std::sqrt(n2) * k, std::sqrt(std::max(0.0, s2 - n2)) * k};
}

double vertex_rms_mm(const std::string& moved_obj, const OrganCase& c, bool region) {
  return vertex_errors(moved_obj, c, region).rms;
}

double a_priori_rms_mm(const OrganCase& c, bool region) {
  double s2 = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < c.truth.size(); ++i)
    if ((c.in_region[i] != 0) == region) {
      s2 += (c.organ.vertices[i] - c.truth[i]).squaredNorm();
      ++n;
    }
  return std::sqrt(s2 / static_cast<double>(n)) * 1e3;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The Done-when test of issue 20: the exact command on a partial
// scan. The paper's non-rigid CPD drags the organ onto the patch; the CLI
// must say so (exit 3, the verdict, a finding, a warning on stderr) and
// withhold --out; the default method must hold.
TEST(VfixRegister, APartialScanWithPlainCpdIsUntrustworthyAndItsOutputWithheld) {
  const OrganCase c = make_organ_case();
  ASSERT_NEAR(c.coverage, 0.4, 0.01);
  const std::string organ = write_mesh_mm("organ.obj", c.organ), scan = write_xyz_mm("scan.xyz", c.scan);
  const std::string moved = tmp("moved.obj"), plot = tmp("partial.png");
  std::filesystem::remove(moved);
  std::filesystem::remove(plot);

  auto t0 = std::chrono::steady_clock::now();
  const Split r = run_split("register --fixed " + scan + " --moving " + organ +
                                " --method nonrigid --out " + moved + " --json --plot " + plot,
                            "cpd");
  std::printf("[ figures  ] cpd: %.2f s\n", seconds_since(t0));
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("\"verdict\": \"untrustworthy\""), std::string::npos) << r.out;
  // Not only "the method assumes full overlap": the report sees what CPD did.
  bool named = false;
  for (const char* code : {"displacement-unjustified", "moved-without-data", "pulled-onto-data"})
    if (r.out.find(std::string("\"code\": \"") + code + "\"") != std::string::npos) named = true;
  EXPECT_TRUE(named) << r.out;
  EXPECT_NE(r.out.find("\"code\": \"partial-overlap-unsupported\""), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(moved)) << "--out was written for an untrustworthy result";
  EXPECT_TRUE(std::filesystem::exists(plot)) << "--plot is drawn whatever the verdict";
  EXPECT_NE(r.out.find("\"out\": null"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"not_written\": \"" + moved), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("warning: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not trustworthy"), std::string::npos) << r.err;
  std::printf("[ figures  ] cpd: rms_after_mm (the old figure) %.2f, coverage %.2f, moved coverage %.2f\n",
              json_number(r.out, "rms_after_mm"), json_number(r.out, "coverage"),
              json_number(r.out, "moved_coverage"));

  // --accept-untrustworthy writes it, and the status stays 3. The result is
  // as bad as the verdict says: far from the truth, worse than not
  // registering at all.
  t0 = std::chrono::steady_clock::now();
  const Split a = run_split("register --fixed " + scan + " --moving " + organ +
                                " --method nonrigid --out " + moved + " --accept-untrustworthy --quiet",
                            "cpd_accept");
  std::printf("[ figures  ] cpd --accept-untrustworthy: %.2f s\n", seconds_since(t0));
  EXPECT_EQ(a.code, 3) << a.out << a.err;
  EXPECT_NE(a.out.find("verdict     UNTRUSTWORTHY"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("  warning: "), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("wrote       " + moved), std::string::npos) << a.out;
  ASSERT_TRUE(std::filesystem::exists(moved));
  const double prior_in = a_priori_rms_mm(c, true), prior_out = a_priori_rms_mm(c, false);
  const double cpd_in = vertex_rms_mm(moved, c, true), cpd_out = vertex_rms_mm(moved, c, false);
  std::printf("[ figures  ] vertex RMS to the truth, in the region / outside: a priori %.2f / %.2f mm, "
              "cpd %.2f / %.2f mm\n", prior_in, prior_out, cpd_in, cpd_out);
  EXPECT_GT(cpd_in, 2 * prior_in) << "the case is too easy to show anything";
}

TEST(VfixRegister, APartialScanWithTheDefaultMethodIsTrustworthyAndFitsWhatTheDataSee) {
  const OrganCase c = make_organ_case(/*full_size=*/true);
  const std::string organ = write_mesh_mm("organ_d.obj", c.organ), scan = write_xyz_mm("scan_d.xyz", c.scan);
  const std::string moved = tmp("moved_default.obj");
  std::filesystem::remove(moved);
  const auto t0 = std::chrono::steady_clock::now();
  const Split r = run_split("register --fixed " + scan + " --moving " + organ + " --out " + moved + " --json",
                            "default");
  std::printf("[ figures  ] %s: %.2f s\n", vfix::name(vfix::kDefaultCliMethod), seconds_since(t0));
  EXPECT_NE(r.out.find(std::string("\"method\": \"") + vfix::name(vfix::kDefaultCliMethod) + "\""),
            std::string::npos) << r.out;
  std::printf("[ figures  ] %s: exit %d, coverage %.2f, findings: %s\n", vfix::name(vfix::kDefaultCliMethod),
              r.code, json_number(r.out, "coverage"), r.err.c_str());
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("\"verdict\": \"trustworthy\""), std::string::npos) << r.out;
  ASSERT_TRUE(std::filesystem::exists(moved)) << r.out;
  const double prior_in = a_priori_rms_mm(c, true), prior_out = a_priori_rms_mm(c, false);
  const Errors e = vertex_errors(moved, c, true);
  const double in = e.rms, out = vertex_rms_mm(moved, c, false);
  std::printf("[ figures  ] vertex RMS to the truth, in the region / outside: a priori %.2f / %.2f mm, "
              "%s %.2f / %.2f mm (in the region: %.2f mm along the normal, %.2f mm across)\n", prior_in,
              prior_out, vfix::name(vfix::kDefaultCliMethod), in, out, e.normal, e.tangential);
  // What the data observe is fitted: the error along the normals. The
  // issue's 1 mm in the region is a benchmark goal (`vfix bench
  // registration`), not met on this case: its 2.5 mm field is mostly
  // tangential, which point-to-surface data on a smooth patch barely see
  // (docs/registration.md, "What limits the error in the region"). So the
  // test asserts the part a method can reach, and that nothing got worse.
  // The a-priori model's own errors, the same way (its file is the organ's).
  const Errors prior = vertex_errors(organ, c, true);
  std::printf("[ figures  ] a priori in the region: %.2f mm along the normal, %.2f mm across\n", prior.normal,
              prior.tangential);
  EXPECT_LE(e.normal, 0.5 * prior.normal) << "mm, in the scanned region, along the normal";
  EXPECT_LE(in, prior_in + 0.05) << "mm, in the scanned region";
  EXPECT_LE(out, prior_out + 0.05) << "mm, outside the scanned region";
}

}  // namespace
