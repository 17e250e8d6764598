// The static vfix_model_api table: the C entry points a plugin calls, each a
// check of the handle and a call into Model.
#pragma once

#include <vfix/abi.h>

namespace vfix::model {

// [thread-safe] The table vfix_host.model_api points at.
const vfix_model_api* model_api() noexcept;

}  // namespace vfix::model
