// POSIX implementation of hso_platform/clock.h.
#include "hso_platform/clock.h"

#include <time.h>

namespace hso::platform {

uint64_t clock_ns() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return uint64_t(ts.tv_sec) * 1000000000u + uint64_t(ts.tv_nsec);
}

}  // namespace hso::platform
