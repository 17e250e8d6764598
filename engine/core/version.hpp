#pragma once
namespace vfix {
// [any] The engine's semantic version, as built.
const char* version() noexcept;
}  // namespace vfix
