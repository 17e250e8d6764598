// The `surface` method's local fit (register/registration.hpp): the moving
// vertices the data support (within the crop radius of a scan point at the
// pose the fit starts from), then the surface field
// (register/surface_field.hpp) fitted point to plane. Its normal
// displacements are the local field, which the support blend fades out
// away from the data.
//
// Which pose the field starts from, measured on `vfix bench registration`
// (docs/registration.md, "The surface method at organ scale"): a rigid fit
// on a deformed patch is not the organ's motion. The data pin down the
// normal part of a deformation and barely its tangential part, so a rigid
// start (or the field's own rigid phase) fitted to a bent or swollen patch
// slides and tilts to absorb it; composed into the global part it moves the
// far side by the lever arm. So register_sets fits two candidates, each with
// the field: from the start's pose and from the a-priori pose (the start
// undone). The a-priori pose is kept unless the start's fit costs (the
// field's own cost, SurfaceFieldResult::cost) less than 1 / prior_preference
// of it: a real misplacement (the 30 deg / 20 mm offsets) leaves the
// a-priori candidate with most contacts unpaired and costs it 10-200 times
// more; a deformation read as a motion, 1-3 times.
// The rigid refinement (the field's rigid phase, composed into the global
// part) is off by default for the same reason; with it on, the crop is
// iterated: the rigid phase alone, a new crop at the refined pose, then
// rigid and field together.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>
#include <stdexcept>
#include <vector>

#include "explore/point_grid.hpp"
#include "register/registration.hpp"

namespace vfix::reg {

namespace {

// d of the surface field, in the frame of g' = R y + t: L(g') = g' + R d(y),
// y = R^T (g' - t).
class SurfaceLocal final : public LocalField {
 public:
  explicit SurfaceLocal(SurfaceField f) : f_(std::move(f)) {}
  Vec3 apply(const Vec3& g) const override {
    const Vec3 y = f_.rotation().transpose() * (g - f_.translation());
    return g + f_.rotation() * f_.displacement(y);
  }
  const char* kind() const noexcept override { return "surface field"; }

 private:
  SurfaceField f_;
};

struct Cropped {
  Points model, normals;
};

// The placed vertices within the crop radius of a scan point once moved by
// (R, t), thinned; in the placed frame.
Cropped crop_model(const LocalFitInput& in, const explore::PointGrid& near, const Mat3& R, const Vec3& t) {
  std::vector<Vec3> cropped, cropped_normals;
  for (Eigen::Index i = 0; i < in.placed.rows(); ++i) {
    const Vec3 p = in.placed.row(i).transpose();
    if (!near.any_within(R * p + t)) continue;
    cropped.push_back(p);
    cropped_normals.push_back(in.placed_normals.row(i).transpose());
  }
  std::vector<uint32_t> keep;
  if (in.options.thin_moving > 0) {
    keep = explore::thin_points(cropped, in.options.thin_moving);
  } else {
    keep.reserve(cropped.size());
    for (std::size_t i = 0; i < cropped.size(); ++i) keep.push_back(static_cast<uint32_t>(i));
  }
  const auto n = static_cast<Eigen::Index>(keep.size());
  Cropped c{Points(n, 3), Points(n, 3)};
  for (std::size_t k = 0; k < keep.size(); ++k) {
    c.model.row(static_cast<Eigen::Index>(k)) = cropped[keep[k]].transpose();
    c.normals.row(static_cast<Eigen::Index>(k)) = cropped_normals[keep[k]].transpose();
  }
  return c;
}

struct Candidate {
  std::optional<SurfaceFieldResult> fit;
  std::size_t moving_used = 0;
  int iterations = 0;
  std::string error;
};

// The field fitted from the pose (R, t) of the placed frame.
Candidate fit_from(const LocalFitInput& in, const explore::PointGrid& near, Mat3 R, Vec3 t) {
  Candidate c;
  try {
    const SurfaceFieldOptions& fo = in.options.field;
    Cropped crop = crop_model(in, near, R, t);
    if (crop.model.rows() >= 6 && fo.surface_refine_rigid) {
      // The iterated crop: a start a few mm off crops a region shifted by
      // as much; the rigid phase alone, then the crop again.
      SurfaceFieldOptions ro = fo;
      ro.fit_field = false;
      const SurfaceFieldResult rr = fit_surface_field(crop.model, crop.normals, in.fixed, R, t, ro);
      R = rr.field.rotation();
      t = rr.field.translation();
      c.iterations += rr.iterations;
      Cropped again = crop_model(in, near, R, t);
      if (again.model.rows() >= 6) crop = std::move(again);
    }
    c.moving_used = static_cast<std::size_t>(crop.model.rows());
    if (crop.model.rows() < 6) {
      c.error = "only " + std::to_string(crop.model.rows()) + " moving vertices lie within " +
                std::to_string(in.radii.crop * 1e3) +
                " mm of the data after the rigid start: is the scan of this model, in the same frame?";
      return c;
    }
    SurfaceFieldOptions o = fo;
    o.fit_rigid = fo.surface_refine_rigid;
    c.fit = fit_surface_field(crop.model, crop.normals, in.fixed, R, t, o);
    c.iterations += c.fit->iterations;
  } catch (const std::exception& e) {
    c.error = e.what();
  }
  return c;
}

std::string fixed3(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

}  // namespace

LocalFitResult fit_surface(const LocalFitInput& in) {
  LocalFitResult r;
  std::vector<Vec3> scan(static_cast<std::size_t>(in.fixed.rows()));
  for (Eigen::Index i = 0; i < in.fixed.rows(); ++i) scan[static_cast<std::size_t>(i)] = in.fixed.row(i).transpose();
  const explore::PointGrid near(in.radii.crop, scan);
  const SurfaceFieldOptions& fo = in.options.field;
  Candidate c = fit_from(in, near, Mat3::Identity(), Vec3::Zero());
  if (!c.fit) {
    r.error = c.error;
    return r;
  }
  const SurfaceFieldResult& sf = *c.fit;
  r.R = sf.field.rotation();
  r.t = sf.field.translation();
  r.field = std::make_shared<SurfaceLocal>(sf.field);
  r.iterations = c.iterations;
  r.converged = sf.iterations < (fo.surface_refine_rigid ? 2 : 1) * fo.iterations;
  r.fixed_used = sf.pairs;
  r.moving_used = c.moving_used;
  r.cost = sf.cost;
  r.detail = "surface field: " + std::to_string(sf.field.centres()) + " centres " + fixed3(sf.centre_spacing * 1e3) +
             " mm apart, " + std::to_string(sf.pairs) + " pairs, residual " + fixed3(sf.rms * 1e3) + " mm";
  r.ok = true;
  return r;
}

}  // namespace vfix::reg
