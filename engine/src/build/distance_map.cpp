// Distance-map construction: see distance_map.h.
//
// Squared distances between passes are clamped to 65535 and stored in 16 bits. Clamping is
// exact below the clamp: a lower envelope minimum under 65535 never uses a clamped input (any
// term with one is >= 65535), so the final value is exact whenever D^2 < 65535 and >= 65535
// (D > 255.99, stored as 255) otherwise.
#include "build/distance_map.h"

#include <cmath>

#include "arena/job_system.h"
#include "base/volume.h"
#include "build/transfer_function.h"
#include "octree/float_range.h"

namespace hso {
namespace {

constexpr uint32_t kFar = 65535;

uint32_t clamp_far(uint64_t v) { return v < kFar ? uint32_t(v) : kFar; }

// One line of the 1-D squared distance transform of sampled function f (n entries) into d:
// d[q] = min over p of (q - p)^2 + f[p]. Boundaries are doubles: their integer-valued
// parabolas tie only where an error of 1e-11 cannot move an integer across, while float
// rounding (1e-2 at these sizes) could pick a parabola that is larger by more than 1.
void transform_line(const EdtBuffers &b, uint32_t n) {
    auto meet = [&](int32_t q, int32_t v) {  // where the parabolas rooted at q and v cross
        return ((double(b.f[q]) + double(q) * q) - (double(b.f[v]) + double(v) * v)) /
               (2.0 * (q - v));
    };
    int32_t k = 0;
    b.v[0] = 0;
    b.z[0] = -INFINITY;
    b.z[1] = INFINITY;
    for (int32_t q = 1; q < int32_t(n); ++q) {
        double s = meet(q, b.v[k]);
        while (s <= b.z[k]) s = meet(q, b.v[--k]);  // z[0] = -inf stops this at k = 0
        ++k;
        b.v[k] = q;
        b.z[k] = s;
        b.z[k + 1] = INFINITY;
    }
    k = 0;
    for (int32_t q = 0; q < int32_t(n); ++q) {
        while (b.z[k + 1] < q) ++k;
        const int64_t dq = q - b.v[k];
        b.d[q] = clamp_far(uint64_t(dq * dq) + b.f[b.v[k]]);
    }
}

// Binary input: two sweeps give the distance to the nearest feature along the row.
void row_distances(const EdtBuffers &b, int32_t nx, uint16_t *row) {
    uint32_t run = kFar;
    for (int32_t x = 0; x < nx; ++x) {
        run = b.f[x] == 0 ? 0 : (run == kFar ? kFar : run + 1);
        b.d[x] = run;
    }
    run = kFar;
    for (int32_t x = nx - 1; x >= 0; --x) {
        run = b.f[x] == 0 ? 0 : (run == kFar ? kFar : run + 1);
        const uint32_t dist = run < b.d[x] ? run : b.d[x];
        row[x] = uint16_t(dist == kFar ? kFar : clamp_far(uint64_t(dist) * dist));
    }
}

// Pass 1, one z slice per item: classify cells (a cell reads voxels c .. c + 1 on each axis)
// and take the squared distance along x to the nearest non-transparent cell of the row. Float
// voxels go through float_node (float_range.h), the rule the octree leaves follow, so NaN and
// inf cells are classified as the octrees classify them.
template <class T>
void pass_x(void *raw, uint32_t z, uint32_t worker) {
    Engine *e = static_cast<Engine *>(raw);
    const VolumeView vol(e->config.volume);
    const int32_t nx = vol.dim[0], ny = vol.dim[1];
    const int32_t z1 = int32_t(z) + 1 < vol.dim[2] ? int32_t(z) + 1 : int32_t(z);
    const TransparencyBits empty{
        e->at<const uint64_t>(e->dm_building_segments ? e->layout.seg_dm_bits : e->layout.tf_range_bits)};
    const Quantizer qz = e->quantizer;
    const BinDivider bin(qz);
    const EdtBuffers b = e->edt_buffers(worker);
    uint16_t *out = e->at<uint16_t>(e->layout.dm_scratch) + size_t(z) * nx * ny;
    for (int32_t y = 0; y < ny; ++y) {
        const int32_t y1 = y + 1 < ny ? y + 1 : y;
        const T *r[4] = {vol.row_at<T>(y, int32_t(z)), vol.row_at<T>(y1, int32_t(z)),
                         vol.row_at<T>(y, z1), vol.row_at<T>(y1, z1)};
        if constexpr (__is_same(T, float)) {
            for (int32_t x = 0; x < nx; ++x) {
                const int32_t x1 = x + 1 < nx ? x + 1 : x;
                FloatRange range;
                for (int i = 0; i < 4; ++i) {
                    range.add(r[i][x]);
                    range.add(r[i][x1]);
                }
                b.f[x] = empty.empty(float_node(qz, range)) ? kFar : 0;
            }
        } else {
            // Column (x) ranges over the cell's four rows, then cells = adjacent column pairs.
            int32_t prev_lo = 0, prev_hi = 0;
            for (int32_t x = nx - 1; x >= 0; --x) {
                int32_t lo = int32_t(r[0][x]), hi = lo;
                for (int i = 1; i < 4; ++i) {
                    const int32_t v = int32_t(r[i][x]);
                    lo = v < lo ? v : lo;
                    hi = v > hi ? v : hi;
                }
                int32_t cell_lo = lo, cell_hi = hi;
                if (x + 1 < nx) {
                    cell_lo = prev_lo < lo ? prev_lo : lo;
                    cell_hi = prev_hi > hi ? prev_hi : hi;
                }
                prev_lo = lo;
                prev_hi = hi;
                b.f[x] = empty.empty(RangeNode{bin(cell_lo), bin(cell_hi)}) ? kFar : 0;
            }
        }
        row_distances(b, nx, out + size_t(y) * nx);
    }
}

// Pass 2, one z slice per item: transform every column along y.
void pass_y(void *raw, uint32_t z, uint32_t worker) {
    Engine *e = static_cast<Engine *>(raw);
    const uint32_t nx = e->config.volume.dims[0], ny = e->config.volume.dims[1];
    const EdtBuffers b = e->edt_buffers(worker);
    uint16_t *slice = e->at<uint16_t>(e->layout.dm_scratch) + size_t(z) * nx * ny;
    for (uint32_t x = 0; x < nx; ++x) {
        for (uint32_t y = 0; y < ny; ++y) b.f[y] = slice[x + size_t(y) * nx];
        transform_line(b, ny);
        for (uint32_t y = 0; y < ny; ++y) slice[x + size_t(y) * nx] = uint16_t(b.d[y]);
    }
}

uint8_t stored_distance(uint32_t squared) {
    if (squared >= kFar) return 255;
    uint32_t r = uint32_t(std::sqrt(double(squared)));
    while (r * r > squared) --r;
    while ((r + 1) * (r + 1) <= squared) ++r;
    return uint8_t(r);  // 0 exactly for a non-transparent cell (squared 0)
}

// Pass 3, one y row per item: transform along z and store the 8-bit map.
void pass_z(void *raw, uint32_t y, uint32_t worker) {
    Engine *e = static_cast<Engine *>(raw);
    const uint32_t nx = e->config.volume.dims[0], ny = e->config.volume.dims[1],
                   nz = e->config.volume.dims[2];
    const EdtBuffers b = e->edt_buffers(worker);
    const size_t slice = size_t(nx) * ny;
    const uint16_t *in = e->at<uint16_t>(e->layout.dm_scratch) + size_t(y) * nx;
    uint8_t *map = e->at<uint8_t>(e->dm_building_segments ? e->layout.dm_seg_map : e->layout.dm_map) + size_t(y) * nx;
    for (uint32_t x = 0; x < nx; ++x) {
        for (uint32_t z = 0; z < nz; ++z) b.f[z] = in[x + z * slice];
        transform_line(b, nz);
        for (uint32_t z = 0; z < nz; ++z) map[x + z * slice] = stored_distance(b.d[z]);
    }
}

void build_distance_map(Engine *e, bool segments) {
    e->dm_building_segments = segments;
    const uint32_t *dims = e->config.volume.dims;
    switch (e->config.volume.type) {
        case HSO_VOXEL_UINT16: jobs_run(&e->jobs, pass_x<uint16_t>, e, dims[2]); break;
        case HSO_VOXEL_INT16: jobs_run(&e->jobs, pass_x<int16_t>, e, dims[2]); break;
        case HSO_VOXEL_FLOAT32: jobs_run(&e->jobs, pass_x<float>, e, dims[2]); break;
        default: jobs_run(&e->jobs, pass_x<uint8_t>, e, dims[2]); break;
    }
    jobs_run(&e->jobs, pass_y, e, dims[2]);
    jobs_run(&e->jobs, pass_z, e, dims[1]);
}

}  // namespace

void build_distance_maps(Engine *e) {
    build_distance_map(e, false);
    // Label tables are never pre-integrated (hso_render refuses): no segment grid to map.
    if (e->config.preintegration && !e->tf.labels) build_distance_map(e, true);
}

}  // namespace hso
