// plan_layout(): where each part of the engine goes in the caller's block (the map is drawn in
// layout.h). Apart from layout.h because it sizes the engine object itself (engine.h), which
// holds the Layout.
#pragma once

#include "arena/layout.h"
#include "base/config.h"

namespace hso {

// Fills *out for cfg. Returns HSO_ERROR_SIZE_OVERFLOW if any size exceeds size_t.
hso_status plan_layout(const EngineConfig &cfg, Layout *out);

}  // namespace hso
