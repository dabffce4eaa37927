// Test-side reference: the 10/14/17 chamfer distance from every cell of a w^3 octant to its
// boundary cells, by the classic two-pass propagation (forward and backward raster sweeps).
#pragma once

#include <cstdint>
#include <vector>

namespace hso_check {

inline std::vector<uint32_t> chamfer_to_boundary(uint32_t w) {
    const uint32_t far = 1u << 30;
    std::vector<uint32_t> d(size_t(w) * w * w, far);
    auto at = [&](int x, int y, int z) -> uint32_t & { return d[size_t(x) + w * (size_t(y) + w * size_t(z))]; };
    const int n = int(w);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                if (x == 0 || y == 0 || z == 0 || x == n - 1 || y == n - 1 || z == n - 1) at(x, y, z) = 0;
    auto relax = [&](int x, int y, int z, int sign) {
        uint32_t best = at(x, y, z);
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    // Only neighbours already visited in this sweep's raster order.
                    const int order = dz * n * n + dy * n + dx;
                    if (order * sign >= 0) continue;
                    const int nx = x + dx, ny = y + dy, nz = z + dz;
                    if (nx < 0 || ny < 0 || nz < 0 || nx >= n || ny >= n || nz >= n) continue;
                    const int steps = (dx != 0) + (dy != 0) + (dz != 0);
                    const uint32_t cost = steps == 1 ? 10 : (steps == 2 ? 14 : 17);
                    if (at(nx, ny, nz) + cost < best) best = at(nx, ny, nz) + cost;
                }
        at(x, y, z) = best;
    };
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) relax(x, y, z, +1);
    for (int z = n - 1; z >= 0; --z)
        for (int y = n - 1; y >= 0; --y)
            for (int x = n - 1; x >= 0; --x) relax(x, y, z, -1);
    return d;
}

}  // namespace hso_check
