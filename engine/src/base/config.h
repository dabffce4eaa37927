// The engine desc after validation, with every default filled in. Everything downstream (the
// layout, the builders, the renderer) reads this, never the caller's desc.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hso/hso.h"

namespace hso {

struct VolumeConfig {
    const unsigned char *voxels;
    hso_voxel_type type;      // never DEFAULT
    uint32_t voxel_bytes;     // 1, 2 or 4 (float32)
    uint32_t dims[3];
    float spacing[3];         // all > 0
    size_t row_stride;        // bytes
    size_t slice_stride;      // bytes
    // ORIENTATION (hso.h): world = origin + direction * (index * spacing), direction row-major.
    bool oriented;            // false: direction is the identity and origin 0 (world = volume frame)
    double direction[3][3];
    double origin[3];
    // BRICKS (hso.h): global voxel = local voxel + offset; the brick owns [first, end) per axis.
    bool brick;
    uint32_t global_dims[3];  // = dims when not a brick
    uint32_t offset[3], owned_first[3], owned_end[3];
    bool shading_ghosts;      // two ghost layers on every inner side (or not a brick): shading allowed
};

struct EngineConfig {
    VolumeConfig volume;
    uint32_t workers;         // 1 .. HSO_MAX_WORKERS
    uint32_t levels;          // octree levels to build (already capped by useful_levels)
    bool distance_map;
    bool preintegration;      // keep the pre-integration table (segment_table.h)
    hso_simd simd;            // never HSO_SIMD_AUTO
};

// The raw bits of an enum field. C callers may store any 32-bit value there, and loading one
// outside the enum's range as the enum type is undefined in C++, so validation reads bits.
template <class E>
inline uint32_t enum_bits(const E &field) {
    static_assert(sizeof(E) == sizeof(uint32_t), "hso enums are 32 bits");
    uint32_t v;
    std::memcpy(&v, &field, sizeof v);
    return v;
}

// The largest ratio between spacings the engine accepts. Rays are marched in units of the
// smallest spacing, so the ratio bounds the lattice points per ray.
constexpr float kMaxSpacingRatio = 1000.0f;

// Validates desc and fills *out. Returns HSO_OK or the status naming the first problem.
hso_status resolve_engine_desc(const hso_engine_desc *desc, EngineConfig *out);

}  // namespace hso
