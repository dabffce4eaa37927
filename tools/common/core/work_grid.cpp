#include "common/core/work_grid.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>

namespace hso_tools {

namespace {

uint32_t cells_along(uint32_t dim, uint32_t cell) { return dim > 1 ? (dim - 1 + cell - 1) / cell : 1; }

// The cells whose (inclusive) voxel range holds voxel v: *a and, on a shared face, *b (= *a else).
void cells_of(uint32_t v, uint32_t cell, uint32_t n, uint32_t *a, uint32_t *b) {
    *a = std::min(v / cell, n - 1);
    *b = (v % cell == 0 && v > 0) ? v / cell - 1 : *a;
    if (*b >= n) *b = *a;
}

// The range of n values (integers in their own type, so the loop vectorises, as the engine's
// scan_slice does); false when there is no finite one (float32: NaN and inf have no place).
template <class T>
bool range_of(const T *p, uint32_t n, float *lo, float *hi) {
    T a = p[0], b = p[0];
    for (uint32_t i = 1; i < n; ++i) {
        a = p[i] < a ? p[i] : a;
        b = p[i] > b ? p[i] : b;
    }
    *lo = float(a), *hi = float(b);
    return true;
}

template <>
bool range_of<float>(const float *p, uint32_t n, float *lo, float *hi) {
    float a = FLT_MAX, b = -FLT_MAX;
    for (uint32_t i = 0; i < n; ++i) {
        if (!(std::fabs(p[i]) <= FLT_MAX)) continue;
        a = p[i] < a ? p[i] : a;
        b = p[i] > b ? p[i] : b;
    }
    *lo = a, *hi = b;
    return a <= b;
}

// One slice folded into per-slice cell ranges (cells[0] x cells[1]).
template <class T>
void fold_slice(const T *slice, const WorkGrid &g, float *slo, float *shi) {
    const uint32_t nx = g.dims[0], ny = g.dims[1], c = g.cell;
    for (uint32_t y = 0; y < ny; ++y) {
        const T *row = slice + size_t(y) * nx;
        uint32_t cy0, cy1;
        cells_of(y, c, g.cells[1], &cy0, &cy1);
        for (uint32_t cx = 0; cx < g.cells[0]; ++cx) {
            const uint32_t x0 = cx * c, x1 = cx + 1 == g.cells[0] ? nx - 1 : std::min((cx + 1) * c, nx - 1);
            float lo, hi;
            if (!range_of(row + x0, x1 - x0 + 1, &lo, &hi)) continue;
            for (uint32_t cy : {cy0, cy1}) {
                const size_t i = size_t(cy) * g.cells[0] + cx;
                slo[i] = std::min(slo[i], lo);
                shi[i] = std::max(shi[i], hi);
            }
        }
    }
}

}  // namespace

WorkGrid::WorkGrid(const uint32_t volume_dims[3]) {
    std::memcpy(dims, volume_dims, sizeof dims);
    for (cell = 2;; cell *= 2) {
        uint64_t n = 1;
        for (int a = 0; a < 3; ++a) n *= cells_along(dims[a], cell);
        if (n <= (uint64_t(1) << 21)) break;
    }
    for (int a = 0; a < 3; ++a) cells[a] = cells_along(dims[a], cell);
    const size_t n = size_t(cells[0]) * cells[1] * cells[2];
    lo.assign(n, FLT_MAX);
    hi.assign(n, -FLT_MAX);
}

void WorkGrid::add_slices(const void *voxels, hso_voxel_type type, uint32_t z_first, uint32_t count) {
    const size_t plane = size_t(cells[0]) * cells[1];
    std::vector<float> slo(plane), shi(plane);
    const size_t slice_voxels = size_t(dims[0]) * dims[1];
    for (uint32_t s = 0; s < count; ++s) {
        std::fill(slo.begin(), slo.end(), FLT_MAX);
        std::fill(shi.begin(), shi.end(), -FLT_MAX);
        const size_t at = s * slice_voxels;
        switch (type) {
            case HSO_VOXEL_UINT16: fold_slice(static_cast<const uint16_t *>(voxels) + at, *this, slo.data(), shi.data()); break;
            case HSO_VOXEL_INT16: fold_slice(static_cast<const int16_t *>(voxels) + at, *this, slo.data(), shi.data()); break;
            case HSO_VOXEL_FLOAT32: fold_slice(static_cast<const float *>(voxels) + at, *this, slo.data(), shi.data()); break;
            default: fold_slice(static_cast<const uint8_t *>(voxels) + at, *this, slo.data(), shi.data()); break;
        }
        const uint32_t z = z_first + s;
        uint32_t cz0, cz1;
        cells_of(z, cell, cells[2], &cz0, &cz1);
        for (uint32_t cz : {cz0, cz1})
            for (size_t i = 0; i < plane; ++i) {
                lo[cz * plane + i] = std::min(lo[cz * plane + i], slo[i]);
                hi[cz * plane + i] = std::max(hi[cz * plane + i], shi[i]);
            }
    }
}

void WorkGrid::value_range(float *value_min, float *value_max) const {
    float a = FLT_MAX, b = -FLT_MAX;
    for (size_t i = 0; i < lo.size(); ++i) {
        a = std::min(a, lo[i]);
        b = std::max(b, hi[i]);
    }
    if (a > b) a = b = 0.0f;
    *value_min = a;
    *value_max = b;
}

}  // namespace hso_tools
