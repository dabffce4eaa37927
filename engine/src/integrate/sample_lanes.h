// The trilinear filter of volume.h, W lattice points at a time (at W = 1, sample_trilinear
// itself). Each lane does what sample_trilinear does, operation for operation, so it gets the
// same bits.
//
// The voxels a sample blends on the x axis, c0 and c1 = min(c0 + 1, dim - 1), are adjacent in
// memory, so one load fetches the pair: four loads a sample instead of eight. In the last column
// (c1 == c0) the pair starting one voxel earlier is loaded and its second voxel used twice, so no
// load reaches past the row's last voxel. Each row of pairs comes by one 32-bit gather.
#pragma once

#include <cstdint>

#include "base/volume.h"

namespace hso {

// One axis of the filter for W lanes: first cell, whether the second voxel is clamped onto the
// first (the last cell), and the blend weight.
template <class L>
struct AxisLanes {
    typename L::I c0, step_up;   // step_up: 1 where c1 = c0 + 1, else 0
    typename L::F f;
};

template <class L>
HSO_INLINE AxisLanes<L> axis_lanes(typename L::F p, int32_t dim) {
    using I = typename L::I;
    AxisLanes<L> a;
    // cell_of(): truncation, clamped into [0, dim - 1].
    a.c0 = min(max(truncate(p), L::seti(0)), L::seti(dim - 1));
    const I c1 = min(a.c0 + L::seti(1), L::seti(dim - 1));
    a.step_up = c1 - a.c0;
    a.f = max(p - to_float(a.c0), L::set(0.0f));   // f > 0 ? f : 0
    return a;
}

// The pair's two voxels as int32, from the packed pair (first voxel in the low bits).
template <class L, class T>
HSO_INLINE void unpack_pair(typename L::I pair, typename L::I *first, typename L::I *second) {
    if (sizeof(T) == 1) {
        *first = pair & L::seti(0xff);
        *second = shift_right_logical(pair, 8);
    } else if (T(-1) > T(0)) {  // uint16
        *first = pair & L::seti(0xffff);
        *second = shift_right_logical(pair, 16);
    } else {                    // int16: sign-extend both halves
        *first = shift_right_arithmetic(shift_left(pair, 16), 16);
        *second = shift_right_arithmetic(pair, 16);
    }
}

// The pair of voxels at p: 16 bits for uint8 (loading 32 could read past the volume's end),
// 32 for 16-bit types.
template <class T>
HSO_INLINE uint32_t load_pair(const unsigned char *p) {
    if (sizeof(T) == 1) {
        uint16_t v;
        __builtin_memcpy(&v, p, 2);
        return v;
    }
    uint32_t v;
    __builtin_memcpy(&v, p, 4);
    return v;
}

template <class L>
HSO_INLINE typename L::F lerp_lanes(typename L::F a, typename L::F b, typename L::F t) {
    return a + t * (b - a);
}

// The 8 corner voxels of W samples one voxel at a time (64-bit addresses), into out[corner][lane]
// with corner (dx, dy, dz) at dx + 2 dy + 4 dz, each as a Value (int32, or float for float
// voxels). Rolled: a lane at a time in a loop, for the rare volumes of sample_lanes below, whose
// unrolled loads would take room in every integrator of every SIMD kernel.
template <class L, class T, class Value, bool Rolled = false>
HSO_INLINE void load_corners(const VolumeView &v, const AxisLanes<L> &x, const AxisLanes<L> &y, const AxisLanes<L> &z,
                             Value (*out)[L::W]) {
    constexpr int W = L::W;
    alignas(64) int32_t cx[W], cy[W], cz[W], ux[W], uy[W], uz[W];
    L::storei(cx, x.c0);
    L::storei(cy, y.c0);
    L::storei(cz, z.c0);
    L::storei(ux, x.step_up);
    L::storei(uy, y.step_up);
    L::storei(uz, z.step_up);
    const auto lane = [&](int j) {
        for (int corner = 0; corner < 8; ++corner) {
            const int32_t xi = cx[j] + (corner & 1 ? ux[j] : 0);
            const int32_t yi = cy[j] + (corner & 2 ? uy[j] : 0);
            const int32_t zi = cz[j] + (corner & 4 ? uz[j] : 0);
            out[corner][j] = Value(v.row_at<T>(yi, zi)[xi]);
        }
    };
    if constexpr (Rolled) {  // the rare volumes' way: a loop, not 8 W unrolled loads in every integrator
#pragma GCC unroll 1
        for (int j = 0; j < W; ++j) lane(j);
    } else {
        for (int j = 0; j < W; ++j) lane(j);
    }
}

// The trilinear sample at W index-space positions.
template <class L, class T>
HSO_INLINE typename L::F sample_lanes(const VolumeView &v, const VoxelFetch &fetch, typename L::F px,
                                      typename L::F py, typename L::F pz) {
    using F = typename L::F;
    using I = typename L::I;
    constexpr int W = L::W;
    if constexpr (W == 1) {  // one lane: the filter itself (its eight loads need no pairing)
        float p[3];
        L::store(&p[0], px);
        L::store(&p[1], py);
        L::store(&p[2], pz);
        return L::set(sample_trilinear<T>(v, p));
    }
    const AxisLanes<L> x = axis_lanes<L>(px, v.dim[0]);
    const AxisLanes<L> y = axis_lanes<L>(py, v.dim[1]);
    const AxisLanes<L> z = axis_lanes<L>(pz, v.dim[2]);
    alignas(64) int32_t value[8][W];   // corner (dx, dy, dz) at [dx + 2 dy + 4 dz]
    alignas(64) float fvalue[8][W];    // the same for float voxels, taken as they are
    constexpr bool kFloat = __is_same(T, float);
    if constexpr (kFloat) {
        // Float voxels: one at a time (voxel_fetch never pairs them), the value itself, NaN and
        // inf included (converting those to int32 would be undefined).
        load_corners<L, T>(v, x, y, z, fvalue);
    } else if (fetch.pairs) {
        // Byte offsets of the four pairs; they fit in int32 (VoxelFetch). In the last column the
        // pair starts one voxel earlier.
        const int32_t vb = int32_t(sizeof(T));
        const I last = L::seti(1) - x.step_up;
        const I base = (x.c0 - last) * L::seti(vb) + y.c0 * L::seti(int32_t(v.row)) + z.c0 * L::seti(int32_t(v.slice));
        const I dy = y.step_up * L::seti(int32_t(v.row)), dz = z.step_up * L::seti(int32_t(v.slice));
        const I offsets[4] = {base, base + dy, base + dz, base + dy + dz};
        // One 32-bit gather per row of pairs. A uint8 pair is 16 bits, so its gather reads two
        // bytes past it: where that could leave the volume (its last two bytes), the pairs are
        // loaded one lane at a time instead.
        I pairs[4];
        if (sizeof(T) == 2 || bits(offsets[3] > L::seti(int32_t(fetch.span) - 4)) == 0) {
            for (int r = 0; r < 4; ++r) {
                pairs[r] = L::gather(v.voxels, offsets[r]);
                if (sizeof(T) == 1) pairs[r] = pairs[r] & L::seti(0xffff);
            }
        } else {
            alignas(64) int32_t offset[4][W], pair[4][W];
            for (int r = 0; r < 4; ++r) L::storei(offset[r], offsets[r]);
#pragma GCC unroll 1  // rare: a loop, as load_corners' Rolled
            for (int r = 0; r < 4; ++r)
                for (int j = 0; j < W; ++j) pair[r][j] = int32_t(load_pair<T>(v.voxels + offset[r][j]));
            for (int r = 0; r < 4; ++r) pairs[r] = L::loadi(pair[r]);
        }
        const typename L::M in_last = last == L::seti(1);
        for (int r = 0; r < 4; ++r) {
            I first, second;
            unpack_pair<L, T>(pairs[r], &first, &second);
            L::storei(value[2 * r], select(in_last, second, first));
            L::storei(value[2 * r + 1], second);
        }
    } else {
        // One voxel at a time with 64-bit addresses: rows of one voxel, or volumes of 2 GiB and
        // more.
        load_corners<L, T, int32_t, true>(v, x, y, z, value);
    }
    const auto corner = [&](int i) {
        if constexpr (kFloat) return L::load(fvalue[i]);
        else return to_float(L::loadi(value[i]));
    };
    const F a = lerp_lanes<L>(corner(0), corner(1), x.f);
    const F b = lerp_lanes<L>(corner(2), corner(3), x.f);
    const F c = lerp_lanes<L>(corner(4), corner(5), x.f);
    const F d = lerp_lanes<L>(corner(6), corner(7), x.f);
    return lerp_lanes<L>(lerp_lanes<L>(a, b, y.f), lerp_lanes<L>(c, d, y.f), z.f);
}

// The central-difference gradient of gradient_lanes one sample at a time: sample_lanes at each
// offset position.
template <class L, class T>
HSO_INLINE void gradient_each(const VolumeView &v, const VoxelFetch &fetch, const typename L::F p[3],
                              const float scale[3], typename L::F g[3]) {
    for (int a = 0; a < 3; ++a) {
        typename L::F q0[3] = {p[0], p[1], p[2]}, q1[3] = {p[0], p[1], p[2]};
        q0[a] = q0[a] - L::set(1.0f);
        q1[a] = q1[a] + L::set(1.0f);
        g[a] = (sample_lanes<L, T>(v, fetch, q1[0], q1[1], q1[2]) - sample_lanes<L, T>(v, fetch, q0[0], q0[1], q0[2])) *
               L::set(scale[a]);
    }
}

// The central-difference gradient at W points p, g[a] = (sample at p + e_a - sample at p - e_a)
// * scale[a] (each position computed as p[a] -+ 1), with sample_lanes' bits. For uint8 voxels in
// pair mode, where every lane in `live` lies a voxel inside the volume on every axis (and each
// offset position's cell is the lane's cell -1 or +1, as rounding nearly always leaves it), the
// six samples take their 48 corners from 12 rows: the four rows around the point as one 32-bit
// gather each (voxels cx - 1 .. cx + 2, which hold both x samples' pairs and the pairs the y and
// z samples share there), and the eight outer rows of the y and z samples as pairs. 12 gathers
// instead of 24. The lanes not in `live` read voxel (1, 1, 1), which such a volume has.
// Elsewhere (and at W = 1, the scalar reference), sample_lanes at each position.
template <class L, class T>
HSO_INLINE void gradient_lanes(const VolumeView &v, const VoxelFetch &fetch, const typename L::F p[3],
                               const float scale[3], uint32_t live, typename L::F g[3]) {
    using F = typename L::F;
    using I = typename L::I;
    using M = typename L::M;
    if constexpr (L::W == 1) {  // inline: 2% faster at the scalar level than through `each`
        (void)live;
        gradient_each<L, T>(v, fetch, p, scale, g);
        return;
    }
    // One copy of the six samples per shading loop, which GCC keeps out of the loop (11 KB less
    // of the SIMD kernels than inline).
    const auto each = [&] { gradient_each<L, T>(v, fetch, p, scale, g); };
    if constexpr (sizeof(T) != 1) {
        (void)live;
        each();
    } else {
        if (!fetch.pairs) return each();
        AxisLanes<L> at[3], lo[3], hi[3];
        const M need = L::mask_of(live);
        M inside = need;
        for (int a = 0; a < 3; ++a) {
            at[a] = axis_lanes<L>(p[a], v.dim[a]);
            lo[a] = axis_lanes<L>(p[a] - L::set(1.0f), v.dim[a]);
            hi[a] = axis_lanes<L>(p[a] + L::set(1.0f), v.dim[a]);
            // Cells c - 1, c, c + 1 and c + 2 all exist and are the ones each sample blends.
            inside = inside & (lo[a].c0 == at[a].c0 - L::seti(1)) & (hi[a].c0 == at[a].c0 + L::seti(1)) &
                     (hi[a].step_up == L::seti(1));
        }
        if (bits(need) == 0 || bits(inside) != bits(need)) return each();
        const I row = L::seti(int32_t(v.row)), slice = L::seti(int32_t(v.slice));
        const I centre = select(need, at[0].c0 + at[1].c0 * row + at[2].c0 * slice,   // voxel (cx, cy, cz)
                                L::seti(1) + row + slice);
        // The outer rows' pairs come by 32-bit gathers too: near the volume's last bytes, where
        // those could read past it, the samples are taken one by one (as sample_lanes does).
        const I last = L::seti(int32_t(fetch.span) - 4);
        if (bits((centre + L::seti(2) * row + slice > last) | (centre + row + L::seti(2) * slice > last))) return each();
        // The four central rows, voxels cx - 1 .. cx + 2, at [dy + 2 dz].
        I quad[4];
        for (int r = 0; r < 4; ++r)
            quad[r] = L::gather(v.voxels, centre - L::seti(1) + ((r & 1) ? row : L::seti(0)) + ((r & 2) ? slice : L::seti(0)));
        const auto byte = [](I word, int i) { return shift_right_logical(word, 8 * i) & L::seti(0xff); };
        const auto pair_at = [&](I offset, I *first, I *second) {
            const I word = L::gather(v.voxels, offset);
            *first = byte(word, 0);
            *second = byte(word, 1);
        };
        F minus[3], plus[3];
        // A sample from its 8 corners, corner (dx, dy, dz) at [dx + 2 dy + 4 dz], as sample_lanes.
        const auto blend = [](const I c[8], const AxisLanes<L> &x, const AxisLanes<L> &y, const AxisLanes<L> &z) {
            const F a = lerp_lanes<L>(to_float(c[0]), to_float(c[1]), x.f);
            const F b = lerp_lanes<L>(to_float(c[2]), to_float(c[3]), x.f);
            const F cc = lerp_lanes<L>(to_float(c[4]), to_float(c[5]), x.f);
            const F d = lerp_lanes<L>(to_float(c[6]), to_float(c[7]), x.f);
            return lerp_lanes<L>(lerp_lanes<L>(a, b, y.f), lerp_lanes<L>(cc, d, y.f), z.f);
        };
        I c0[8], c1[8];
        // x: both samples from the central rows (voxels cx - 1, cx, and cx + 1, cx + 2).
        for (int r = 0; r < 4; ++r) {
            c0[2 * r] = byte(quad[r], 0), c0[2 * r + 1] = byte(quad[r], 1);
            c1[2 * r] = byte(quad[r], 2), c1[2 * r + 1] = byte(quad[r], 3);
        }
        minus[0] = blend(c0, lo[0], at[1], at[2]);
        plus[0] = blend(c1, hi[0], at[1], at[2]);
        // y: rows cy - 1, cy (minus) and cy + 1, cy + 2 (plus), at cz and cz + 1; the central
        // rows give their pair (cx, cx + 1).
        for (int dz = 0; dz < 2; ++dz) {
            const I z_off = dz ? slice : L::seti(0);
            pair_at(centre - row + z_off, &c0[4 * dz], &c0[4 * dz + 1]);
            c0[4 * dz + 2] = byte(quad[2 * dz], 1), c0[4 * dz + 3] = byte(quad[2 * dz], 2);
            c1[4 * dz] = byte(quad[2 * dz + 1], 1), c1[4 * dz + 1] = byte(quad[2 * dz + 1], 2);
            pair_at(centre + L::seti(2) * row + z_off, &c1[4 * dz + 2], &c1[4 * dz + 3]);
        }
        minus[1] = blend(c0, at[0], lo[1], at[2]);
        plus[1] = blend(c1, at[0], hi[1], at[2]);
        // z: slices cz - 1, cz (minus) and cz + 1, cz + 2 (plus), at cy and cy + 1.
        for (int dy = 0; dy < 2; ++dy) {
            const I y_off = dy ? row : L::seti(0);
            pair_at(centre - slice + y_off, &c0[2 * dy], &c0[2 * dy + 1]);
            c0[4 + 2 * dy] = byte(quad[dy], 1), c0[4 + 2 * dy + 1] = byte(quad[dy], 2);
            c1[2 * dy] = byte(quad[2 + dy], 1), c1[2 * dy + 1] = byte(quad[2 + dy], 2);
            pair_at(centre + L::seti(2) * slice + y_off, &c1[4 + 2 * dy], &c1[4 + 2 * dy + 1]);
        }
        minus[2] = blend(c0, at[0], at[1], lo[2]);
        plus[2] = blend(c1, at[0], at[1], hi[2]);
        for (int a = 0; a < 3; ++a) g[a] = (plus[a] - minus[a]) * L::set(scale[a]);
    }
}

}  // namespace hso
