// plan_render() and decide_projection_traversals(): see render_plan.h.
#include "render/render_plan.h"

#include "build/transfer_function.h"
#include "classify/projection.h"
#include "render/extreme_setup.h"

namespace hso {
namespace {

Traversal traversal_for(const Engine &e, const RenderOptions &o) {
    // The distance map holds the transfer function's transparency, which projections ignore;
    // a projection that leaves the choice to the engine gets the octree where it pays.
    if (o.projection != Projection::Composite) {
        if (o.accel == HSO_ACCEL_DISTANCE_MAP) return Traversal::None;
        if (o.accel_default) return e.tf.octree_pays[o.projection == Projection::Minimum] ? Traversal::Octree : Traversal::None;
    }
    switch (o.accel) {
        case HSO_ACCEL_NONE: return Traversal::None;
        case HSO_ACCEL_OCTREE: return Traversal::Octree;
        case HSO_ACCEL_DISTANCE_MAP: return Traversal::DistanceMap;
        default: return Traversal::HalfSkewed;
    }
}

LaneTile lanes_for(const Engine &e, Traversal t) {
    switch (t) {
        case Traversal::None: return nullptr;
        case Traversal::DistanceMap: {  // its map is indexed with 32-bit lanes
            const uint32_t *d = e.config.volume.dims;
            return uint64_t(d[0]) * d[1] * d[2] < (uint64_t(1) << 31) ? e.kernel->distance_map : nullptr;
        }
        // Either octree, either leap: the kernel reads them from the render's options.
        default: return e.lane_octree.usable ? e.kernel->octree : nullptr;
    }
}

// The default traversal for a projection: the octree pays only where rays can skip from their
// first point on, i.e. where much of the volume lies on the far side of the window's end (the
// background of an angiogram below a MIP's window); in dense data its traversal costs more than
// the dense sampler, which does no classification (docs/DESIGN.md, "Projections"). Counts the
// level-3 octants (a coarser level when that has more than 2^18) a ray's starting bound already
// skips: where a third or more were, the octree was the faster on each of the nine shared
// datasets measured; where fewer were, none was.
bool octree_pays(const Engine &e, bool maximum) {
    ExtremeSetup x;
    fill_extreme(e, maximum, &x);
    RayAccum start{};
    start_extreme(x, make_classifier(e), maximum, start);
    const uint32_t top = e.layout.levels;
    uint32_t level = top < 3 ? top : 3;
    while (level < top && e.layout.conventional[level].count > (uint64_t(1) << 18)) ++level;
    const RangeNode *nodes = e.conventional(level);
    const uint64_t count = e.layout.conventional[level].count;
    uint64_t skippable = 0;
    for (uint64_t i = 0; i < count; ++i)
        skippable += maximum ? int32_t(nodes[i].hi) <= start.bound : int32_t(nodes[i].lo) >= start.bound;
    return 3 * skippable >= count;
}

}  // namespace

RenderPlan plan_render(const Engine &e, const RenderOptions &o) {
    RenderPlan p{};
    p.traversal = traversal_for(e, o);
    p.exact = o.exact;
    p.lanes = lanes_for(e, p.traversal);
    const Kernel &k = *e.kernel;
    const uint32_t type = uint32_t(voxel_kind(e.config.volume.type));
    const IntegratorKind kind = o.projection != Projection::Composite ? IntegratorKind::Extreme
                                : o.labels                             ? IntegratorKind::Labels
                                : o.preintegrate                       ? IntegratorKind::Segments
                                                                       : IntegratorKind::Points;
    p.integrate = k.integrate[uint32_t(kind)][type];
    // Plain classification and pre-integration have a batch across rays (the SIMD levels; the
    // scalar kernel's entries are nullptr), which the pool tells apart by options.preintegrate.
    if (kind == IntegratorKind::Points) p.across = k.integrate_batch[type][o.shade];
    if (kind == IntegratorKind::Segments) p.across = k.integrate_batch_segments[type];
    return p;
}

void decide_projection_traversals(Engine *e) {
    e->tf.octree_pays[0] = octree_pays(*e, true);
    e->tf.octree_pays[1] = octree_pays(*e, false);
}

}  // namespace hso
