#include "scene/scene_spec.hpp"

namespace vfix {

std::string SpecOrigin::text() const {
  if (file.empty()) return {};
  std::string out = file;
  if (line > 0) {
    out += ':' + std::to_string(line);
    if (column > 0) out += ':' + std::to_string(column);
  }
  return out;
}

}  // namespace vfix
