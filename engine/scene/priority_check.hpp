// `vfix check`'s look at a built scene's priorities (issue 21): the models'
// bounds, and render/priority_probe.hpp's probe over them. Independent of
// how the scene was prepared: it takes the composition and the models.
// [main], before the scene's loop runs (see probe_priorities).
#pragma once

#include <vfix/frames.hpp>

#include <vector>

#include "model/model_library.hpp"
#include "render/priority_probe.hpp"

namespace vfix {

// The axis-aligned bounds in W (m) of every surface's vertices and every
// curve's polyline; false (lo, hi untouched) when there are none.
bool model_bounds(const model::ModelLibrary& models, Vec3& lo, Vec3& hi);

// probe_priorities over the models' bounds (a box around the origin when
// the scene has no models), with room for `max_elements` per child (the
// scene's SceneGeneration::max_elements()).
std::vector<render::PriorityProbeFinding> probe_scene_priorities(
    render::Composition& fixtures, const model::ModelLibrary& models, uint32_t max_elements);

}  // namespace vfix
