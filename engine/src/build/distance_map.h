// The Euclidean distance map (the paper's method A), rebuilt on all workers whenever the
// transfer function changes. Each cell holds min(255, floor(D)), where D is the exact Euclidean
// distance from its centre to the centre of the nearest non-transparent cell, or 0 if the cell
// itself is non-transparent (its samples may be visible). Exact squared distances come from the
// separable linear-time transform of Felzenszwalb and Huttenlocher (2012): one pass per axis.
#pragma once

#include "arena/engine.h"

namespace hso {

// For what a render with (segments) or without pre-integration may skip (segment_table.h).
void build_distance_map(Engine *e, bool segments);

}  // namespace hso
