// The Euclidean distance map (the paper's method A), rebuilt on all workers whenever the
// transfer function changes. Each cell holds min(255, floor(D)), where D is the exact Euclidean
// distance from its centre to the centre of the nearest non-transparent cell, or 0 if the cell
// itself is non-transparent (its samples may be visible). Exact squared distances come from the
// separable linear-time transform of Felzenszwalb and Huttenlocher (2012): one pass per axis.
#pragma once

#include "arena/engine.h"

namespace hso {

// The map of what a render without pre-integration may skip and, when the engine keeps
// pre-integration, the map of what a pre-integrated render may skip (segment_table.h).
void build_distance_maps(Engine *e);

// The map a render with (segments) or without pre-integration reads.
inline const uint8_t *distance_map_for(const Engine &e, bool segments) {
    return e.at<const uint8_t>(segments ? e.layout.dm_seg_map : e.layout.dm_map);
}

}  // namespace hso
