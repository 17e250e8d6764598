// vfix register --fixed A --moving B [--method M] [--out C] [--json]
//               [--plot out.png] [--units U] [options]
//
// Registration from the command line, through reg::register_sets (the
// entry the live update and `vfix bench registration` share): moves the
// moving set onto the fixed one by a method named in core/register_method.hpp,
// reports how far it moved and how well it fits, judges whether the result
// can be trusted (register/quality.hpp), and writes the moved set back in
// its own format and order (--out, withheld when the result is not
// trustworthy) and a before/after picture (--plot).
//
// Why the report is what it is: the old figure, the RMS from every moving
// point to its nearest fixed point, falls when a method pulls a whole organ
// onto a scan of part of it (issue 20), so it is kept under a label that
// says what it measures, and the verdict comes from the quality report.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_set>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/nearest_points.hpp"
#include "cli/register_plot.hpp"
#include "core/json_writer.hpp"
#include "core/register_method.hpp"
#include "core/regular_file.hpp"
#include "core/units.hpp"
#include "geometry/mesh_clean.hpp"
#include "geometry/point_io.hpp"
#include "plugin/suggest.hpp"
#include "register/cpd.hpp"
#include "register/quality.hpp"
#include "register/registration.hpp"

namespace vfix::cli {

// Named, not only anonymous: unity builds merge this file with the other
// commands, whose anonymous helpers have the same names.
namespace register_cmd {
namespace {

using geometry::PointFile;
using geometry::Vec3;

constexpr std::size_t kMinPoints = 3;  // fewer fixes no rigid transform
constexpr double kProgressPeriod = 0.5;  // s between progress lines on stderr
// Corners of a mesh file closer than this are one vertex of the surface the
// methods query (m). Files written with rounding (float STL from another
// tool, a fixed number of decimals) repeat a corner a few nm apart, which
// would leave a crack and wrong pseudonormals; 1 um is far below any
// feature of an organ mesh (the same default as `vfix mesh --weld`).
constexpr double kWeldTolerance = 1e-6;
constexpr double kPi = 3.14159265358979323846;

bool uses_cpd(RegisterMethod m) {
  return m == RegisterMethod::cpd_rigid || m == RegisterMethod::cpd_affine || m == RegisterMethod::cpd ||
         m == RegisterMethod::partial_cpd;
}

bool plain_cpd(RegisterMethod m) {
  return m == RegisterMethod::cpd_rigid || m == RegisterMethod::cpd_affine || m == RegisterMethod::cpd;
}

std::string method_list() {
  std::string s;
  for (const RegisterMethodInfo& i : register_methods()) s += (s.empty() ? "" : ", ") + std::string(i.name);
  return s;
}

// The help's table of methods, from core's table (so that it cannot go
// stale when a method is added).
std::string method_help() {
  std::string s = "Methods (--method; default " + std::string(name(kDefaultCliMethod)) + "):\n";
  for (const RegisterMethodInfo& i : register_methods()) {
    std::string left = std::string("  ") + i.name;
    if (left.size() < 15) left.resize(15, ' ');
    // The plain CPD methods are marked, unless their summary says it.
    const bool say = !i.overlap_aware && std::string_view(i.summary).find("assume") == std::string_view::npos;
    s += left + i.summary + (say ? " (assumes full overlap)\n" : "\n");
  }
  s += "  Also: affine = cpd_affine, nonrigid = non-rigid = cpd; '-' may stand for '_'.\n"
       "  `rigid` is the robust rigid start (global search, no scale); the rigid CPD\n"
       "  that `rigid` named before is cpd_rigid. The overlap-aware methods (all but\n"
       "  cpd_*) need the moving set as a surface (a mesh); a point cloud registers\n"
       "  with cpd_rigid, cpd_affine or cpd.\n";
  return s;
}

constexpr const char* kHelpTail =
    "\n"
    "Files: x y z text (.xyz .txt .csv .pts: blank- or comma-separated, '#'\n"
    "comments, an optional first line of column names), PLY point clouds (a\n"
    "vertex element; ASCII or binary), meshes (.stl .obj .off, .ply with faces:\n"
    "their vertices are the points; corners within 1 um are one vertex). Files\n"
    "carry no unit: --units (default mm). Option values in mm are mm whatever\n"
    "--units says.\n"
    "\n"
    "--out writes the moved set in the moving file's format and order: the same\n"
    "text with the numbers replaced, a PLY cloud, the mesh with its triangles.\n"
    "It is not written when the result is not trustworthy, unless\n"
    "--accept-untrustworthy.\n"
    "\n"
    "The quality report (docs/register-cli.md says more):\n"
    "  coverage      share of the moving model (by vertex area) within the\n"
    "                coverage distance of the data, judged on the rigidly placed\n"
    "                a-priori model, not on the result;\n"
    "  residual      data -> model and model -> data, point to plane, over the\n"
    "                overlap only (RMS, p95, the share of the data within reach);\n"
    "  displacement  the largest applied; beyond the rigid placement, where there\n"
    "                are data and where there are none (farther than 10 mm);\n"
    "  rigid start   its status (converged, ambiguous, on_bound, poor_fit,\n"
    "                not_run), the angle and offset it found;\n"
    "  verdict       trustworthy, or UNTRUSTWORTHY, with a `warning:` for each\n"
    "                finding (also on stderr).\n"
    "RMS (the old figure): from every moving point to its nearest fixed point, all\n"
    "points, before and after. A model pulled onto a partial scan lowers it: it is\n"
    "no measure of success.\n"
    "\n"
    "Exit status: 0 registered, and the result is trustworthy; 1 a file was\n"
    "refused (the message names the file and the line or byte offset) or the\n"
    "registration failed; 2 bad usage (also: an overlap-aware method on a point\n"
    "cloud); 3 registered, but the result is not trustworthy.\n";

const char* kind_key(geometry::PointFileKind k) {
  switch (k) {
    case geometry::PointFileKind::xyz: return "xyz";
    case geometry::PointFileKind::ply_cloud: return "ply-cloud";
    case geometry::PointFileKind::mesh: return "mesh";
  }
  return "?";
}

const char* kind_name(geometry::PointFileKind k) {
  switch (k) {
    case geometry::PointFileKind::xyz: return "points";
    case geometry::PointFileKind::ply_cloud: return "point cloud";
    case geometry::PointFileKind::mesh: return "mesh vertices";
  }
  return "?";
}

struct KeyHash {
  std::size_t operator()(const Vec3& p) const noexcept {
    const std::hash<double> h;
    return h(p.x()) ^ (h(p.y()) * 0x9E3779B97F4A7C15ULL) ^ (h(p.z()) * 0xC2B2AE3D27D4EB4FULL);
  }
};
struct KeyEq {
  bool operator()(const Vec3& a, const Vec3& b) const noexcept { return a == b; }
};

// What the registration gets of a file: its distinct points (an STL repeats each vertex
// for every triangle around it), at most `max` of them, evenly through the
// file. The transform then moves all of them, repeats included.
std::vector<Vec3> registration_points(const std::vector<Vec3>& pts, std::size_t max,
                                      std::size_t* distinct) {
  std::unordered_set<Vec3, KeyHash, KeyEq> seen;
  seen.reserve(pts.size());
  std::vector<Vec3> unique;
  unique.reserve(pts.size());
  for (const Vec3& p : pts)
    if (seen.insert(p).second) unique.push_back(p);
  *distinct = unique.size();
  if (max == 0 || unique.size() <= max) return unique;
  std::vector<Vec3> sampled;
  sampled.reserve(max);
  for (std::size_t i = 0; i < max; ++i) sampled.push_back(unique[i * unique.size() / max]);
  return sampled;
}

reg::Points to_matrix(const std::vector<Vec3>& v) {
  reg::Points m(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return m;
}

std::vector<Vec3> to_vector(const reg::Points& m) {
  std::vector<Vec3> v(static_cast<std::size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) v[static_cast<std::size_t>(i)] = m.row(i).transpose();
  return v;
}

// Myronenko's normalisation scale (RMS radius about the mean), to show the
// normalised sigma of the progress callback in millimetres.
double rms_radius(const std::vector<Vec3>& v) {
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : v) mean += p;
  mean /= static_cast<double>(v.size());
  double s = 0;
  for (const Vec3& p : v) s += (p - mean).squaredNorm();
  return std::sqrt(s / static_cast<double>(v.size()));
}

// Extensions that hold the same format: --out must be one of the moving
// file's, as it is written in the moving file's format.
bool same_format(const std::string& out_ext, const PointFile& moving) {
  if (geometry::is_xyz_extension(out_ext) && moving.kind == geometry::PointFileKind::xyz) return true;
  return out_ext == moving.extension;
}

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  if (!e.empty()) e.erase(0, 1);
  for (char& c : e)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return e;
}

struct Loaded {
  std::string file;
  PointFile pf;
  std::vector<Vec3> used;  // what the registration gets: distinct points, or the welded vertices
  std::size_t distinct = 0;
  // The moving set registered as a surface: `used` are the welded vertices
  // of the file's mesh and these its triangles (indices into `used`).
  bool surface = false;
  std::vector<geometry::Triangle> triangles;
};

void set_json(JsonWriter& w, const char* key, const Loaded& l) {
  w.key(key).begin_object();
  w.field("file", l.file).field("format", l.pf.format).field("kind", kind_key(l.pf.kind));
  w.field("points", static_cast<uint64_t>(l.pf.points.size()));
  w.field("distinct", static_cast<uint64_t>(l.distinct));
  w.field("registered", static_cast<uint64_t>(l.used.size()));
  w.field("surface", l.surface);
  if (l.surface) w.field("triangles", static_cast<uint64_t>(l.triangles.size()));
  w.end_object();
}

void matrix_json(JsonWriter& w, const char* key, const reg::Mat3& m) {
  w.key(key).begin_array();
  for (int r = 0; r < 3; ++r) {
    w.begin_array();
    for (int c = 0; c < 3; ++c) w.value(m(r, c));
    w.end_array();
  }
  w.end_array();
}

std::string fmt(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

// A length in metres as the report prints it.
std::string mm(double metres) {
  const double v = metres * 1e3;
  return fmt(std::abs(v) < 10 ? "%.2f mm" : "%.1f mm", v);
}

std::string pct(double share) { return fmt("%.0f %%", share * 100); }

int usage_error(const std::string& m) {
  std::fprintf(stderr, "vfix register: %s\n", m.c_str());
  return 2;
}

// What the command line asks for.
struct Request {
  std::string fixed_file, moving_file;
  RegisterMethod method = kDefaultCliMethod;
  reg::CpdOptions cpd;
  double max_points = 0;  // 0: all
  std::optional<double> coverage_distance;       // m
  std::optional<std::pair<double, double>> rigid_range;  // rad, m
  bool rigid_start = true;
  bool accept_untrustworthy = false;
  std::string units_name = "mm";
  double metres_per_unit = 1e-3;
  bool json = false, quiet = false;
  std::optional<std::string> out_file, plot_file;
};

// --method: a name of core's table, or the exit status of a usage error
// that lists them and suggests the nearest.
std::optional<int> parse_method(const Args& args, Request& q) {
  const auto m = args.value("method");
  if (!m) return std::nullopt;
  if (const auto r = parse_register_method(*m)) {
    q.method = *r;
    return std::nullopt;
  }
  std::vector<std::string_view> names;
  for (const RegisterMethodInfo& i : register_methods()) names.push_back(i.name);
  for (std::string_view alias : {"affine", "nonrigid", "non-rigid"}) names.push_back(alias);
  const std::vector<std::string> near =
      m->size() <= 64 ? plugin::suggest_names(*m, names) : std::vector<std::string>{};
  return usage_error("--method '" + *m + "': unknown method" + plugin::did_you_mean(near) +
                     "; expected one of " + method_list() +
                     " (also affine = cpd_affine, nonrigid = cpd)");
}

// The request, or the exit status of a usage error.
std::optional<int> parse_request(const Args& args, Request& q) {
  if (!args.positional().empty())
    return usage_error("unexpected argument '" + args.positional().front() +
                       "' (the files are given with --fixed and --moving)");
  const auto fixed_file = args.value("fixed"), moving_file = args.value("moving");
  if (!fixed_file || !moving_file)
    return usage_error(std::string("expected --fixed FILE and --moving FILE (missing ") +
                       (!fixed_file ? "--fixed" : "--moving") + "); see `vfix register --help`");
  q.fixed_file = *fixed_file;
  q.moving_file = *moving_file;
  if (const auto status = parse_method(args, q)) return *status;
  const char* method = name(q.method);

  // CPD's own options mean nothing to a method without a CPD stage: refused
  // rather than silently ignored.
  if (!uses_cpd(q.method))
    for (const char* o : {"w", "beta", "lambda", "max-iterations", "tolerance"})
      if (args.value(o))
        return usage_error(std::string("--") + o + " is an option of CPD (cpd_rigid, cpd_affine, cpd, " +
                           "partial_cpd); method " + method + " has no CPD stage");
  reg::CpdOptions& o = q.cpd;
  std::string why;
  const auto number = [&](const char* opt, double lo, double hi, double& out) {
    if (auto x = args.number(opt, lo, hi, &why)) out = *x;
    return why.empty();
  };
  double iters = o.max_iterations;
  if (!number("w", 0, 0.99, o.w) || !number("beta", 1e-6, 1e6, o.beta) ||
      !number("lambda", 1e-9, 1e9, o.lambda) || !number("max-iterations", 1, 1e6, iters) ||
      !number("tolerance", 0, 1, o.tolerance) || !number("max-points", 0, 1e9, q.max_points))
    return usage_error(why);
  if (iters != std::floor(iters)) return usage_error("option '--max-iterations': expected a whole number");
  o.max_iterations = static_cast<int>(iters);

  // Scale: only the CPD methods that fit a linear map can estimate one. On a
  // partial scan size is not observable, and the overlap-aware methods keep
  // the model's (an organ does not change size when it moves).
  if (args.flag("scale") && args.flag("no-scale")) return usage_error("--scale and --no-scale contradict each other");
  if (args.flag("scale") && q.method != RegisterMethod::cpd_rigid && q.method != RegisterMethod::cpd_affine)
    return usage_error(std::string("--scale: only cpd_rigid and cpd_affine estimate a scale; method ") +
                       method + " keeps the model's size");
  o.scale = !args.flag("no-scale");

  q.rigid_start = !args.flag("no-rigid-start");
  if (!q.rigid_start && info(q.method).overlap_aware)
    return usage_error(std::string("--no-rigid-start: method ") + method +
                       " starts from the rigid start; only cpd_rigid, cpd_affine and cpd run without it");
  if (auto v = args.value("rigid-range")) {
    if (!q.rigid_start) return usage_error("--rigid-range and --no-rigid-start contradict each other");
    double deg = 0, mm_ = 0;
    char tail = 0;
    if (std::sscanf(v->c_str(), "%lf,%lf%c", &deg, &mm_, &tail) != 2 || !(deg > 0 && deg <= 170) ||
        !(mm_ > 0 && mm_ <= 1e4))
      return usage_error("--rigid-range '" + *v +
                         "': expected DEG,MM: the largest misalignment the rigid start searches, an "
                         "angle in (0, 170] degrees and an offset in (0, 10000] mm (default 30,20)");
    q.rigid_range = std::pair{deg * kPi / 180, mm_ * 1e-3};
  }
  double dc = 0;
  if (!number("coverage-distance", 1e-3, 1e4, dc)) return usage_error(why);
  if (args.value("coverage-distance")) q.coverage_distance = dc * 1e-3;
  q.accept_untrustworthy = args.flag("accept-untrustworthy");

  if (auto u = args.value("units")) {
    const auto unit = units::parse(*u, &why);
    if (!unit) return usage_error("--units '" + *u + "': " + why);
    if (unit->dim != units::Dimension{1, 0, 0, 0} || !(unit->scale > 0))
      return usage_error("--units '" + *u + "' is " + units::describe(unit->dim) +
                         " (expected a length: m, cm, mm, ...)");
    q.units_name = *u;
    q.metres_per_unit = unit->scale;
  }
  q.json = args.flag("json");
  q.quiet = args.flag("quiet");
  q.out_file = args.value("out");
  q.plot_file = args.value("plot");
  if (q.plot_file && lower_extension(*q.plot_file) != "png")
    return usage_error("--plot '" + *q.plot_file + "': expected a .png file");
  // Outputs that exist must be regular files, said before the registration
  // runs (a FIFO would block the write; /dev/null would be replaced).
  for (const auto& [flag, file] : {std::pair{"out", q.out_file}, {"plot", q.plot_file}})
    if (file)
      if (const std::optional<FileError> bad = check_output_file(*file))
        return usage_error(std::string("--") + flag + " '" + *file + "': " + bad->message);
  return std::nullopt;
}

// The moving mesh as the surface the methods query: the file's corners
// welded (exactly, and within kWeldTolerance), degenerate and repeated
// triangles dropped, oriented. False when nothing of a surface is left.
bool weld_surface(Loaded& l) {
  geometry::TriangleMesh mesh = l.pf.mesh;
  geometry::MeshReport report;
  geometry::CleanOptions co;
  co.weld_tolerance = kWeldTolerance;
  geometry::clean(mesh, report, co);
  if (mesh.triangles.empty() || mesh.vertices.size() < kMinPoints) return false;
  l.used = std::move(mesh.vertices);
  l.triangles = std::move(mesh.triangles);
  l.surface = true;
  return true;
}

// Both files, read before any work so that a bad one is refused at once;
// the exit status when one is.
std::optional<int> load_sets(const Request& q, Loaded& fixed, Loaded& moving) {
  geometry::PointLoadOptions lo;
  lo.metres_per_unit = q.metres_per_unit;
  lo.min_points = kMinPoints;
  fixed = Loaded{q.fixed_file, {}, {}, 0, false, {}};
  moving = Loaded{q.moving_file, {}, {}, 0, false, {}};
  for (Loaded* l : {&fixed, &moving}) {
    geometry::MeshLoadError e;
    auto pf = geometry::load_points(l->file, lo, &e);
    if (!pf) {
      if (q.json) {
        // As `vfix mesh info --json` refuses: a script reads why from stdout.
        JsonWriter w;
        w.begin_object().key("error").begin_object();
        w.field("file", e.file).field("where", e.where).field("message", e.message);
        w.field("text", e.text()).end_object().end_object();
        std::printf("%s\n", w.str().c_str());
      }
      std::fprintf(stderr, "vfix register: %s\n", e.text().c_str());
      return 1;
    }
    for (const auto& wmsg : pf->warnings)
      std::fprintf(stderr, "vfix register: warning: %s: %s\n", l->file.c_str(), wmsg.c_str());
    l->pf = std::move(*pf);
    l->used = registration_points(l->pf.points, static_cast<std::size_t>(q.max_points), &l->distinct);
    if (l->distinct < kMinPoints) {
      std::fprintf(stderr, "vfix register: %s: %zu distinct points (expected at least %zu)\n",
                   l->file.c_str(), l->distinct, kMinPoints);
      return 1;
    }
  }
  // A moving mesh is registered as a surface, whole: the overlap-aware
  // methods need it (and thin it themselves), and the plain CPD methods use
  // it for the rigid start that places the quality report's judgement of
  // coverage. Only CPD with --max-points below the vertex count registers
  // a subsample of the vertices, as a cloud.
  if (moving.pf.kind == geometry::PointFileKind::mesh) {
    const auto cap = static_cast<std::size_t>(q.max_points);
    const bool subsampled = plain_cpd(q.method) && cap != 0 && moving.used.size() < moving.distinct;
    if (!subsampled) {
      std::vector<Vec3> points = moving.used;
      if (!weld_surface(moving)) moving.used = std::move(points);
    }
  }
  if (q.out_file && !same_format(lower_extension(*q.out_file), moving.pf))
    return usage_error("--out '" + *q.out_file + "': expected the moving set's format (." +
                       moving.pf.extension + "), in which it is written");
  return std::nullopt;
}

// Why the rigid start did not run, when it did not (register_sets runs it
// whenever the moving set is a surface and it is not turned off).
std::string start_not_run(const Request& q, const Loaded& moving, const reg::RigidStartResult& s) {
  if (s.status != reg::StartStatus::not_run) return {};
  if (!s.detail.empty()) return s.detail;
  if (!q.rigid_start) return "turned off (--no-rigid-start)";
  if (moving.pf.kind == geometry::PointFileKind::mesh && !moving.surface)
    return "the moving mesh was subsampled to --max-points vertices, which are no surface";
  return "the moving set is a point cloud (the start needs a surface)";
}

// Registers through reg::register_sets, with progress on stderr (stdout may
// be the JSON): a line at most every kProgressPeriod, and none for a run
// shorter than that. The exit status when it failed (the reason on stderr).
std::optional<int> run_registration(const Request& q, const Loaded& fixed, const Loaded& moving,
                                    reg::RegisterOutcome& out) {
  reg::RegisterInput in;
  in.fixed = to_matrix(fixed.used);
  in.moving = to_matrix(moving.used);
  if (moving.surface) in.triangles = moving.triangles;

  reg::RegisterOptions o;
  o.method = q.method;
  o.cpd = q.cpd;
  o.rigid_start = q.rigid_start;
  if (q.rigid_range) {
    o.start.max_angle = q.rigid_range->first;
    o.start.max_offset = q.rigid_range->second;
  }
  if (q.coverage_distance) o.quality.coverage_distance = *q.coverage_distance;

  const double x_scale = rms_radius(fixed.used);
  const auto start = std::chrono::steady_clock::now();
  double next_report = kProgressPeriod;
  const auto due = [&](double* t) {
    *t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (*t < next_report) return false;
    next_report = *t + kProgressPeriod;
    return true;
  };
  if (!q.quiet) {
    // The plain CPD methods run on separately normalised sets, whose scale
    // turns the normalised sigma into millimetres.
    if (plain_cpd(q.method))
      o.cpd.on_iteration = [&](const reg::CpdProgress& p) {
        double t = 0;
        if (due(&t))
          std::fprintf(stderr, "vfix register: iteration %d, sigma %.4g mm, change %.3g (%.1f s)\n",
                       p.iteration, std::sqrt(p.sigma2) * x_scale * 1e3, p.change, t);
      };
    o.on_progress = [&](const reg::RegisterProgress& p) {
      double t = 0;
      if (!due(&t)) return;
      if (p.iteration > 0)
        std::fprintf(stderr, "vfix register: %s, iteration %d (%.1f s)\n", p.stage, p.iteration, t);
      else
        std::fprintf(stderr, "vfix register: %s (%.1f s)\n", p.stage, t);
    };
  }
  out = reg::register_sets(in, o);
  if (out.ok) return std::nullopt;
  // A method that needs a surface, given a cloud: the combination is the
  // usage error, said in register_sets' words.
  const bool needs_surface = info(q.method).overlap_aware && !moving.surface;
  std::fprintf(stderr, "vfix register: %s%s\n", needs_surface ? "" : "registration failed: ", out.error.c_str());
  return needs_surface ? 2 : 1;
}

// The fit's figures, as the report gives them.
struct Fit {
  double rms_before_mm = 0, rms_after_mm = 0;
};

// What became of --out.
struct Written {
  bool written = false;
  std::string not_written;  // why not, when --out was given
};

void transform_json(JsonWriter& w, const reg::RegisterOutcome& r) {
  w.key("transform").begin_object();
  if (r.cpd && (r.method == RegisterMethod::cpd_affine || r.method == RegisterMethod::cpd)) {
    // The plain affine and non-rigid CPD: the transform is CPD's own.
    const reg::CpdTransform& T = r.cpd->transform;
    switch (T.kind()) {
      case reg::CpdTransform::Kind::identity: w.field("kind", "identity"); break;
      case reg::CpdTransform::Kind::rigid:
        w.field("kind", "rigid").field("scale", T.scale());
        matrix_json(w, "rotation", T.rotation());
        break;
      case reg::CpdTransform::Kind::affine:
        w.field("kind", "affine");
        matrix_json(w, "linear", T.linear());
        break;
      case reg::CpdTransform::Kind::nonrigid:
        w.field("kind", "nonrigid").field("centres", static_cast<int64_t>(T.centre_count()));
        break;
    }
    if (T.kind() == reg::CpdTransform::Kind::rigid || T.kind() == reg::CpdTransform::Kind::affine) {
      w.key("translation_mm").begin_array();
      for (int k = 0; k < 3; ++k) w.value(T.translation()[k] * 1e3);
      w.end_array();
    }
  } else {
    // T(y) = g + b(g) (L(g) - g), g = s R y + t: the global part, and the
    // local field's kind and reach.
    const reg::RegistrationTransform& T = r.transform;
    w.field("kind", T.local() ? T.local_kind() : "rigid").field("scale", T.scale());
    matrix_json(w, "rotation", T.rotation());
    w.key("translation_mm").begin_array();
    for (int k = 0; k < 3; ++k) w.value(T.translation()[k] * 1e3);
    w.end_array();
    if (T.blend().active()) {
      w.key("blend").begin_object();
      w.field("inner_mm", T.blend().inner() * 1e3).field("outer_mm", T.blend().outer() * 1e3);
      w.end_object();
    }
  }
  w.end_object();
}

void start_json(JsonWriter& w, const std::string& not_run, const reg::RigidStartResult& s) {
  w.key("rigid_start").begin_object();
  w.field("status", reg::name(s.status));
  if (s.status == reg::StartStatus::not_run) {
    w.key("angle_deg").null().key("offset_mm").null().key("evaluations").null().key("seconds").null();
    w.field("detail", not_run);
  } else {
    w.field("angle_deg", s.angle * 180 / kPi).field("offset_mm", s.t.norm() * 1e3);
    w.field("evaluations", s.evaluations).field("seconds", s.seconds).field("detail", s.detail);
  }
  w.end_object();
}

void print_json(const Request& q, const Loaded& fixed, const Loaded& moving, const reg::RegisterOutcome& r,
                const Fit& fit, const Written& out) {
  JsonWriter w;
  w.begin_object();
  w.field("method", name(r.method)).field("units", q.units_name);
  set_json(w, "fixed", fixed);
  set_json(w, "moving", moving);
  w.field("iterations", r.iterations).field("converged", r.converged);
  w.field("seconds", r.seconds);
  // CPD's own figures: null for a method without a CPD stage.
  if (r.cpd) w.field("sigma2_mm2", r.cpd->sigma2 * 1e6);
  else w.key("sigma2_mm2").null();
  w.field("rms_before_mm", fit.rms_before_mm).field("rms_after_mm", fit.rms_after_mm);
  if (r.cpd) w.field("e_step_used", r.cpd->e_step_used).field("m_step_used", r.cpd->m_step_used);
  else w.key("e_step_used").null().key("m_step_used").null();
  transform_json(w, r);
  start_json(w, start_not_run(q, moving, r.start), r.start);
  reg::write_quality_json(w, "quality", r.quality);
  w.field("verdict", r.quality.trustworthy ? "trustworthy" : "untrustworthy");
  w.key("findings").begin_array();
  for (const reg::Finding& f : r.quality.findings) {
    w.begin_object();
    w.field("code", f.code).field("untrustworthy", f.untrustworthy).field("message", f.text);
    w.end_object();
  }
  w.end_array();
  if (out.written) w.field("out", *q.out_file);
  else w.key("out").null();
  if (!out.not_written.empty()) w.field("not_written", out.not_written);
  else w.key("not_written").null();
  if (q.plot_file) w.field("plot", *q.plot_file);
  else w.key("plot").null();
  w.end_object();
  std::printf("%s\n", w.str().c_str());
}

std::string rotation_text(const reg::Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  char b[128];
  std::snprintf(b, sizeof b, "rotation %.4g deg about (%.3f, %.3f, %.3f)", aa.angle() * 180.0 / kPi,
                aa.axis().x(), aa.axis().y(), aa.axis().z());
  return b;
}

std::string translation_text(const Vec3& t) {
  char b[96];
  std::snprintf(b, sizeof b, "translation (%.4g, %.4g, %.4g) mm", t.x() * 1e3, t.y() * 1e3, t.z() * 1e3);
  return b;
}

void print_transform(const reg::RegisterOutcome& r) {
  if (r.cpd && (r.method == RegisterMethod::cpd_affine || r.method == RegisterMethod::cpd)) {
    const reg::CpdTransform& T = r.cpd->transform;
    if (T.kind() == reg::CpdTransform::Kind::affine) {
      const reg::Mat3& B = T.linear();
      std::printf("  transform   B = [%.5g %.5g %.5g; %.5g %.5g %.5g; %.5g %.5g %.5g], "
                  "t = (%.4g, %.4g, %.4g) mm\n",
                  B(0, 0), B(0, 1), B(0, 2), B(1, 0), B(1, 1), B(1, 2), B(2, 0), B(2, 1), B(2, 2),
                  T.translation().x() * 1e3, T.translation().y() * 1e3, T.translation().z() * 1e3);
    } else if (T.kind() == reg::CpdTransform::Kind::nonrigid) {
      std::printf("  transform   non-rigid, %lld kernel centres\n", static_cast<long long>(T.centre_count()));
    }
    return;
  }
  const reg::RegistrationTransform& T = r.transform;
  std::string s = "scale " + fmt("%.6g", T.scale()) + ", " + rotation_text(T.rotation()) + ", " +
                  translation_text(T.translation());
  if (T.local()) {
    s += "; then the local part (" + std::string(T.local_kind()) + ")";
    if (T.blend().active())
      s += ", in full within " + mm(T.blend().inner()) + " of the data, none beyond " + mm(T.blend().outer());
  }
  std::printf("  transform   %s\n", s.c_str());
}

std::string residual_text(const reg::ResidualStats& s) {
  if (s.count == 0) return "none (no point within reach)";
  return mm(s.rms) + " RMS (p95 " + mm(s.p95) + ", over " + std::to_string(s.count) + " points, " +
         pct(s.inlier_share) + " of them within reach)";
}

void print_quality(const Request& q, const Loaded& moving, const reg::RegisterOutcome& r) {
  const reg::QualityReport& Q = r.quality;
  std::printf("  coverage    %s of the moving %s within %s of the data (judged on the rigidly placed "
              "model; on the result %s)\n",
              pct(Q.coverage).c_str(), moving.surface ? "surface (by area)" : "points",
              mm(Q.coverage_distance).c_str(), pct(Q.moved_coverage).c_str());
  std::printf("  residual    data -> model %s; before %s\n", residual_text(Q.fixed_to_moving).c_str(),
              Q.fixed_to_moving_before.count > 0 ? mm(Q.fixed_to_moving_before.rms).c_str() : "none");
  std::printf("              model -> data %s\n", residual_text(Q.moving_to_fixed).c_str());
  std::printf("  displacement max %s; beyond the rigid placement %s where there are data, %s without "
              "data (%zu vertices farther than %s)\n",
              mm(Q.max_displacement).c_str(), mm(Q.max_nonrigid_displacement).c_str(),
              mm(Q.nodata_displacement_max).c_str(), Q.unsupported, mm(Q.nodata_distance).c_str());
  const reg::RigidStartResult& s = r.start;
  if (s.status == reg::StartStatus::not_run)
    std::printf("  rigid start not run: %s\n", start_not_run(q, moving, s).c_str());
  else
    std::printf("  rigid start %s: %.3g deg, %s, %d evaluations, %.3f s%s%s\n", reg::name(s.status),
                s.angle * 180 / kPi, mm(s.t.norm()).c_str(), s.evaluations, s.seconds,
                s.detail.empty() ? "" : "; ", s.detail.c_str());
  std::printf("  verdict     %s\n", Q.trustworthy ? "trustworthy" : "UNTRUSTWORTHY");
  for (const reg::Finding& f : Q.findings) std::printf("  warning: %s: %s\n", f.code.c_str(), f.text.c_str());
}

void print_text(const Request& q, const Loaded& fixed, const Loaded& moving, const reg::RegisterOutcome& r,
                const Fit& fit, const Written& out) {
  const auto describe = [](const Loaded& l) {
    std::string s = l.file + " (" + l.pf.format + ", " + std::to_string(l.pf.points.size()) + " " +
                    kind_name(l.pf.kind);
    if (l.distinct != l.pf.points.size()) s += ", " + std::to_string(l.distinct) + " distinct";
    if (l.surface)
      s += ", a surface of " + std::to_string(l.used.size()) + " vertices and " +
           std::to_string(l.triangles.size()) + " triangles";
    else if (l.used.size() != l.distinct)
      s += ", " + std::to_string(l.used.size()) + " registered";
    return s + ")";
  };
  std::printf("vfix register: %s, units %s\n", name(r.method), q.units_name.c_str());
  std::printf("  fixed       %s\n", describe(fixed).c_str());
  std::printf("  moving      %s\n", describe(moving).c_str());
  std::printf("  iterations  %d (%s)\n", r.iterations,
              r.converged ? "converged" : "stopped at the iteration limit");
  std::printf("  time        %.3f s (rigid start %.3f s, fit %.3f s, quality %.3f s)\n", r.seconds,
              r.seconds_start, r.seconds_fit, r.seconds_quality);
  if (r.cpd) std::printf("  sigma^2     %s mm^2\n", fmt("%.4g", r.cpd->sigma2 * 1e6).c_str());
  std::printf("  RMS         %s mm before, %s mm after (moving points to nearest fixed point, all points)\n",
              fmt("%.4g", fit.rms_before_mm).c_str(), fmt("%.4g", fit.rms_after_mm).c_str());
  if (r.cpd) {
    std::printf("  E-step      %s\n", r.cpd->e_step_used.c_str());
    std::printf("  M-step      %s\n", r.cpd->m_step_used.c_str());
  }
  print_transform(r);
  print_quality(q, moving, r);
  if (out.written) std::printf("  wrote       %s\n", q.out_file->c_str());
  else if (!out.not_written.empty()) std::printf("  not written: %s\n", out.not_written.c_str());
  if (q.plot_file) std::printf("  plot        %s\n", q.plot_file->c_str());
}

int run(const Args& args) {
  Request q;
  if (const auto status = parse_request(args, q)) return *status;
  Loaded fixed, moving;
  if (const auto status = load_sets(q, fixed, moving)) return *status;

  reg::RegisterOutcome r;
  if (const auto status = run_registration(q, fixed, moving, r)) return *status;
  // T is defined everywhere: every point of the file is moved by it (an
  // STL's repeated corners, a subsample's other points, vertices no
  // triangle uses), exactly as the registered vertices were. The plain
  // affine and non-rigid CPD, whose transform is CPD's own, in one batch:
  // its call for one point allocates (23 760 of them, an STL's corners,
  // took 90 s under ASan).
  const reg::Points file_points = to_matrix(moving.pf.points);
  const bool cpd_own = r.cpd && (r.method == RegisterMethod::cpd_affine || r.method == RegisterMethod::cpd);
  const std::vector<Vec3> moved =
      to_vector(cpd_own ? r.cpd->transform.apply(file_points) : r.transform.apply(file_points));
  for (const Vec3& p : moved)
    if (!p.allFinite()) {
      // A diverged fit would otherwise be written out as "nan" coordinates.
      std::fprintf(stderr, "vfix register: registration failed: the transform moves points to "
                           "non-finite coordinates (try --method cpd_rigid or rigid, or a larger --lambda)\n");
      return 1;
    }

  const reg::KdTree nearest(to_matrix(fixed.pf.points));
  const Fit fit{rms_to_nearest(moving.pf.points, nearest) * 1e3, rms_to_nearest(moved, nearest) * 1e3};
  const bool trustworthy = r.quality.trustworthy;

  std::string why;
  Written out;
  if (q.out_file) {
    if (trustworthy || q.accept_untrustworthy) {
      if (!geometry::write_points(*q.out_file, moving.pf, moved, q.metres_per_unit, &why)) {
        std::fprintf(stderr, "vfix register: %s\n", why.c_str());
        return 1;
      }
      out.written = true;
    } else {
      out.not_written = *q.out_file +
                        " (the result is not trustworthy; --accept-untrustworthy writes it anyway)";
    }
  }
  // The picture is drawn whatever the verdict: it helps to see why.
  if (q.plot_file) {
    const RgbImage img = plot_registration(fixed.pf.points, moving.pf.points, moved);
    if (!write_png(*q.plot_file, img, &why)) {
      std::fprintf(stderr, "vfix register: %s\n", why.c_str());
      return 1;
    }
  }
  if (q.json) print_json(q, fixed, moving, r, fit, out);
  else print_text(q, fixed, moving, r, fit, out);
  std::fflush(stdout);
  // The findings on stderr too, so that a script reading only the JSON, or
  // a user piping the report away, still sees them.
  for (const reg::Finding& f : r.quality.findings)
    std::fprintf(stderr, "vfix register: warning: %s: %s\n", f.code.c_str(), f.text.c_str());
  if (trustworthy) return 0;
  std::fprintf(stderr, "vfix register: the result is not trustworthy (exit status 3)%s\n",
               out.not_written.empty() ? "" : ("; not written: " + *q.out_file).c_str());
  return 3;
}

}  // namespace
}  // namespace register_cmd

int cmd_register(int argc, char** argv) {
  const std::string method_option = std::string("the registration method (default ") + name(kDefaultCliMethod) +
                                  "): " + register_cmd::method_list() + "; below";
  const std::vector<OptionSpec> specs = {
      {"fixed", true, false, "the fixed set (points or a mesh): the target, e.g. a scan"},
      {"moving", true, false, "the moving set, moved onto the fixed one, e.g. the model"},
      {"method", true, false, method_option},
      {"out", true, false, "write the moved set here, in the moving file's format and order"},
      {"json", false, false, "print the result as one JSON object"},
      {"plot", true, false, "draw the sets before and after into this PNG"},
      {"units", true, false, "the files' length unit (m, cm, mm, ...); default mm"},
      {"coverage-distance", true, false,
       "mm: a moving vertex this near the data counts as covered; default max(2, 2 x scan spacing)"},
      {"rigid-range", true, false, "DEG,MM: the largest misalignment the rigid start searches; default 30,20"},
      {"no-rigid-start", false, false, "cpd_*: no rigid start (CPD as before; the report judges the unplaced model)"},
      {"accept-untrustworthy", false, false, "write --out even when the result is not trustworthy (exit 3 stays)"},
      {"w", true, false, "CPD: outlier weight in [0, 0.99]; default 0"},
      {"beta", true, false, "cpd, partial_cpd: kernel width, normalised units; default 2"},
      {"lambda", true, false, "cpd, partial_cpd: smoothness weight; default 2"},
      {"max-iterations", true, false, "CPD: stop after this many iterations; default 150"},
      {"tolerance", true, false, "CPD: stop when the relative change of the NLL is below; default 1e-5"},
      {"scale", false, false, "cpd_rigid, cpd_affine: estimate a scale (cpd_rigid's default)"},
      {"no-scale", false, false, "cpd_rigid: keep the scale at 1"},
      {"max-points", true, false,
       "register at most this many fixed points (0: all); CPD: of the moving points too"},
      {"quiet", false, false, "no progress lines on stderr"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 2, specs, &error);
  if (!args) {
    std::fprintf(stderr, "vfix register: %s\n", error.c_str());
    return 2;
  }
  if (args->flag("help")) {
    std::printf("%s\n%s%s",
                usage("register", "--fixed FILE --moving FILE [--method M] [--out FILE] [options]", specs)
                    .c_str(),
                register_cmd::method_help().c_str(), register_cmd::kHelpTail);
    return 0;
  }
  return register_cmd::run(*args);
}

}  // namespace vfix::cli
