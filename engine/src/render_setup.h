// Everything a traversal reads during one render, gathered once per hso_render call: views of
// the volume, the octree levels, templates, transfer-function tables and the distance map.
#pragma once

#include <cstdint>

#include "engine.h"
#include "transfer_function.h"
#include "volume.h"

namespace hso {

struct OctreeLevel {
    const RangeNode *nodes;
    uint32_t n[3];
    const uint16_t *distance_template;   // chamfer units, indexed by cell within the octant
};

struct RenderSetup {
    VolumeView volume;
    Classifier classifier;
    TransparencyBits transparent;
    float step;
    float termination;          // early ray termination opacity
    float gradient_scale[3];    // reference / spacing: turns index-space differences into world
    hso_resume resume;

    uint32_t top;               // top octree level
    OctreeLevel conventional[HSO_MAX_OCTREE_LEVELS + 1];
    OctreeLevel skewed[HSO_MAX_OCTREE_LEVELS + 1];
    const uint8_t *distance_map;

    // Margin (index units) by which a leap stops short of an octant face, so float rounding of
    // later lattice positions can never carry a skipped sample across it. Bounded by the
    // rounding of entry + dir * (k * step) at the volume's size (see leap.h).
    float margin;
};

}  // namespace hso
