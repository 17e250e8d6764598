#include "core/register_method.hpp"

#include <array>

namespace vfix {

namespace {

constexpr std::array<RegisterMethodInfo, 7> kMethods{{
    {RegisterMethod::cpd_rigid, "cpd_rigid", false, false,
     "rigid coherent point drift (Myronenko), every point of both sets matched"},
    {RegisterMethod::cpd_affine, "cpd_affine", false, false,
     "affine coherent point drift, every point of both sets matched"},
    {RegisterMethod::cpd, "cpd", false, true,
     "non-rigid coherent point drift, the paper's DReg: assumes the scan covers the whole model"},
    {RegisterMethod::rigid, "rigid", true, true,
     "robust rigid start (global search) and trimmed point-to-plane ICP, no scale"},
    {RegisterMethod::surface, "surface", true, true,
     "rigid start, then a smooth displacement along the model's normals near the data"},
    {RegisterMethod::partial_cpd, "partial_cpd", true, true,
     "rigid start, then CPD whose centroids without data lose their mixture weight"},
    {RegisterMethod::nicp, "nicp", true, true,
     "rigid start, then trimmed non-rigid ICP with a compact 3-d displacement field"},
}};

}  // namespace

std::span<const RegisterMethodInfo> register_methods() noexcept { return kMethods; }

const RegisterMethodInfo& info(RegisterMethod m) noexcept {
  for (const RegisterMethodInfo& i : kMethods)
    if (i.method == m) return i;
  return kMethods[0];
}

std::optional<RegisterMethod> parse_register_method(std::string_view name) noexcept {
  if (name.empty() || name.size() > 32) return std::nullopt;
  std::array<char, 33> buf{};
  for (std::size_t i = 0; i < name.size(); ++i) buf[i] = name[i] == '-' ? '_' : name[i];
  const std::string_view n(buf.data(), name.size());
  if (n == "nonrigid" || n == "non_rigid") return RegisterMethod::cpd;
  if (n == "affine") return RegisterMethod::cpd_affine;
  for (const RegisterMethodInfo& i : kMethods)
    if (n == i.name) return i.method;
  return std::nullopt;
}

}  // namespace vfix
