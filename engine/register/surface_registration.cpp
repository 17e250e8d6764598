// The `surface` method's local fit (register/registration.hpp): the moving
// vertices the data support (within the crop radius of a scan point, judged
// after the rigid start, so a misplaced model crops the right region),
// thinned, then the surface field (register/surface_field.hpp) fitted point
// to plane. The field's rigid phase becomes the global refinement; its
// normal displacements are the local field, which the support blend fades
// out away from the data.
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

}  // namespace

LocalFitResult fit_surface(const LocalFitInput& in) {
  LocalFitResult r;
  std::vector<Vec3> scan(static_cast<std::size_t>(in.fixed.rows()));
  for (Eigen::Index i = 0; i < in.fixed.rows(); ++i) scan[static_cast<std::size_t>(i)] = in.fixed.row(i).transpose();
  const explore::PointGrid near(in.radii.crop, scan);
  std::vector<Vec3> cropped, cropped_normals;
  for (Eigen::Index i = 0; i < in.placed.rows(); ++i) {
    const Vec3 p = in.placed.row(i).transpose();
    if (!near.any_within(p)) continue;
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
  r.moving_used = keep.size();
  if (keep.size() < 6) {
    r.error = "only " + std::to_string(keep.size()) + " moving vertices lie within " +
              std::to_string(in.radii.crop * 1e3) +
              " mm of the data after the rigid start: is the scan of this model, in the same frame?";
    return r;
  }
  Points model(static_cast<Eigen::Index>(keep.size()), 3), normals(static_cast<Eigen::Index>(keep.size()), 3);
  for (std::size_t k = 0; k < keep.size(); ++k) {
    model.row(static_cast<Eigen::Index>(k)) = cropped[keep[k]].transpose();
    normals.row(static_cast<Eigen::Index>(k)) = cropped_normals[keep[k]].transpose();
  }
  const SurfaceFieldResult sf =
      fit_surface_field(model, normals, in.fixed, Mat3::Identity(), Vec3::Zero(), in.options.field);
  r.R = sf.field.rotation();
  r.t = sf.field.translation();
  r.field = std::make_shared<SurfaceLocal>(sf.field);
  r.iterations = sf.iterations;
  r.converged = sf.iterations < 2 * in.options.field.iterations;
  r.fixed_used = sf.pairs;
  r.detail = "surface field: " + std::to_string(sf.field.centres()) + " centres, " +
             std::to_string(sf.pairs) + " pairs, residual " + std::to_string(sf.rms * 1e3) + " mm";
  r.ok = true;
  return r;
}

}  // namespace vfix::reg
