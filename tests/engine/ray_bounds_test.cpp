// The ray bounds' per-ray block lookup (setup/ray_bounds.h): RayBounds::block_of replaces a
// division per ray by a multiply and a shift, which must give v / block exactly for every block
// size the bounds use (4 .. 128, HSO_MAX_IMAGE_DIM / kBoundBlocks) and every pixel coordinate.
#include <doctest/doctest.h>

#include <cstdint>

#include "hso/hso.h"
#include "setup/ray_bounds.h"

TEST_CASE("ray bounds: block_of(v) == v / block for every block size and pixel coordinate") {
    static_assert(HSO_MAX_IMAGE_DIM / hso::kBoundBlocks <= 128, "block_of is exact up to 128 pixels a block");
    uint64_t wrong = 0;
    for (uint32_t block = 1; block <= 128; ++block) {
        hso::RayBounds b{};
        b.set_block(block);
        for (uint32_t v = 0; v < (1u << 16); ++v) wrong += b.block_of(v) != v / block;
    }
    CHECK(wrong == 0);
}
