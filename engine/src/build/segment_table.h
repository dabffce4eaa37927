// The pre-integration tables (hso_render_desc.preintegrate; classify_segment.h reads them).
//
// store_segment_grid(), when the transfer function changes: the grid of at most kSegmentNodes
// scalars over the function's window (segment_table.cpp: nodes are points of the function
// plain classification converges to, extinction tau = -ln(1 - alpha) and colour interpolated
// linearly between the caller's entries; the cells between nodes carry that function's exact
// mean extinction and extinction-weighted colour, so a feature narrower than a cell keeps its
// optical depth), and what pre-integration lets the accelerators skip.
//
// What may be skipped: a segment's row is zero when every grid node between its two scalars is
// invisible (no extinction at the node, nor in the cell after it; segment_table.cpp). The
// accelerators test octants at lattice points only, so two consecutive skipped points may lie in different transparent octants with a visible one
// between them; their segment is zero only if no visible value lies between their scalars,
// which holds when both lie in ONE interval of transparent 8-bit bins (consecutive clear bins
// whose node ranges overlap: float32's end bins, which stand for NaN and inf samples, join the
// finite bins next to them only when the table's end is next to those). So the bins' intervals
// are numbered (seg_interval): the octree traversals skip any transparent octant but sample a
// point whose octant lies in another interval than the skipped point before it
// (traverse_octree.h); the distance map, which cannot tell intervals apart, skips only the
// interval holding the most level-2 octants of this volume (seg_dm_bits). The integrator
// composites the segment reaching into each run and the one leaving it (integrate_segments.h),
// so every accelerator still equals `none` bit for bit.
//
// bake_segments_for_step(), per render step (cached): the entries. Entry (i, j) is the
// emission-absorption integral over one step of a scalar running linearly from node i to node
// j: the cells between the nodes, each with its mean extinction over its share of the step,
// composited front to back in double (O(n^3 / 3); 14 ms at n = 256 here, measured as the first
// pre-integrated frame of hso-render minus the next).
// Entry (i, i) is node i with opacity 1 - exp(-tau * step), the plain table's value there.
#pragma once

#include "arena/engine.h"
#include "classify/classify_segment.h"

namespace hso {

void store_segment_grid(Engine *e);
void bake_segments_for_step(Engine *e, float step);
SegmentClassifier make_segment_classifier(const Engine &e);

}  // namespace hso
