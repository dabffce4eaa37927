// Monotonic wall clock for the timings the engine reports (never for decisions: results must
// not depend on time).
#pragma once

#include <cstdint>

namespace hso::platform {

// Nanoseconds since an arbitrary fixed point; never goes backwards.
uint64_t clock_ns();

}  // namespace hso::platform
