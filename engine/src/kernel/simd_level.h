// Which SIMD level an engine runs: what the desc asks for, checked against the CPU (CPUID and
// the OS's saved state, platform/) and against the kernels this build has.
#pragma once

#include <cstdint>

#include "hso/hso.h"

namespace hso {

// requested: the raw bits of hso_engine_desc.simd. AUTO resolves to the widest level available.
// Returns HSO_ERROR_INVALID_ENUM for an unknown value, HSO_ERROR_SIMD_UNSUPPORTED for a level
// the CPU or the build lacks.
hso_status resolve_simd(uint32_t requested, hso_simd *out);

}  // namespace hso
