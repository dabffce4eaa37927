// The per-render ray bounds tables: see ray_bounds_build.h.
#include "render/ray_bounds_build.h"

#include <cmath>

#include "arena/engine.h"
#include "arena/job_system.h"
#include "render/render_plan.h"
#include "setup/camera.h"
#include "setup/render_setup.h"

namespace hso {
namespace {

// Pixels per block side, at least: smaller blocks bound tighter and cost more to fill.
constexpr uint32_t kMinBoundBlock = 4;

// Float tables rounded outward, so a stored bound never moves inward.
float round_down(double v) {
    float f = float(v);
    return double(f) > v ? std::nextafter(f, -INFINITY) : f;
}
float round_up(double v) {
    float f = float(v);
    return double(f) < v ? std::nextafter(f, INFINITY) : f;
}

// The coarse level whose octants are projected: the finest from 2 up with at most
// kBoundOctants octants and one per 8 pixels (finer levels give tighter bounds and cost more per
// render; a small image needs fewer, larger octants to pay for their projection).
uint32_t bound_level(const RenderSetup &rs, uint64_t pixels) {
    const uint64_t most = pixels / 8 < kBoundOctants ? pixels / 8 : kBoundOctants;
    for (uint32_t l = 2; l < rs.top; ++l) {
        const OctreeLevel &lv = rs.conventional[l];
        if (uint64_t(lv.n[0]) * lv.n[1] * lv.n[2] <= most) return l;
    }
    return rs.top;
}

// Depth range of the index-space box [lo, hi] seen from the bounds' eye.
void box_depths(const RayBounds &b, const double lo[3], const double hi[3], double *nearest, double *farthest) {
    if (b.orthographic) {
        double n = 0.0, f = 0.0;
        for (int a = 0; a < 3; ++a) {
            const double u = b.axis[a], d0 = (lo[a] - b.eye[a]) * u, d1 = (hi[a] - b.eye[a]) * u;
            n += d0 < d1 ? d0 : d1;
            f += d0 < d1 ? d1 : d0;
        }
        *nearest = n;
        *farthest = f;
        return;
    }
    double n2 = 0.0, f2 = 0.0;
    for (int a = 0; a < 3; ++a) {
        const double e = b.eye[a];
        const double gap = e < lo[a] ? lo[a] - e : (e > hi[a] ? e - hi[a] : 0.0);
        const double far = std::fmax(std::fabs(e - lo[a]), std::fabs(hi[a] - e));
        n2 += gap * gap;
        f2 += far * far;
    }
    *nearest = std::sqrt(n2);
    *farthest = std::sqrt(f2);
}

// One render's projection of the visible octants, shared by the workers: each projects whole
// z slices of the level into its own pair of tables (no two workers write one cell), and the
// caller merges them once every slice is done.
struct BoundsJob {
    const RenderSetup *rs;
    const RaySpace *space;
    const ScreenProjection *screen;
    const RayBounds *b;
    uint32_t width, height;
    float *tables;                       // worker w's near and far tables at tables + w * kTableFloats
    bool started[HSO_MAX_WORKERS];       // worker w has filled its tables with "none" (only w writes it)
    static constexpr size_t kTableFloats = kBoundTableBytes / sizeof(float);
};

void fill_none(float *near_depth, float *far_depth, uint32_t cells) {
    for (uint32_t i = 0; i < cells; ++i) {
        near_depth[i] = INFINITY;
        far_depth[i] = -INFINITY;
    }
}

// The visible octants of slice z of the level, into the worker's tables.
void project_slice(void *context, uint32_t z, uint32_t worker) {
    BoundsJob &job = *static_cast<BoundsJob *>(context);
    const RayBounds &b = *job.b;
    const RaySpace &space = *job.space;
    const uint32_t cells = b.columns * b.rows;
    float *near_depth = job.tables + worker * BoundsJob::kTableFloats, *far_depth = near_depth + cells;
    if (!job.started[worker]) {
        fill_none(near_depth, far_depth, cells);
        job.started[worker] = true;
    }
    const OctreeLevel &lv = job.rs->conventional[b.level];
    const double w = double(octant_width(b.level));
    for (uint32_t y = 0; y < lv.n[1]; ++y)
        for (uint32_t x = 0; x < lv.n[0]; ++x) {
            if (job.rs->transparent.empty(lv.nodes[octant_linear(lv.n, x, y, z)])) continue;
            // The octant's cells widened by one on every side (index space).
            const uint32_t i[3] = {x, y, z};
            double lo[3], hi[3];
            for (int a = 0; a < 3; ++a) {
                lo[a] = double(i[a]) * w - 1.0;
                hi[a] = double(i[a] + 1) * w + 1.0;
            }
            double nearest, farthest;
            box_depths(b, lo, hi, &nearest, &farthest);
            // Its footprint: the corners' pixels, widened by a pixel; the whole image when a
            // corner is at or behind a perspective eye.
            double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
            bool whole = false;
            for (int corner = 0; corner < 8 && !whole; ++corner) {
                double p[3], px, py;
                for (int a = 0; a < 3; ++a)
                    p[a] = ((corner >> a & 1) ? hi[a] : lo[a]) + space.offset[a], p[a] *= space.spacing[a];
                if (!job.screen->to_pixel(p, &px, &py)) whole = true;
                x_lo = std::fmin(x_lo, px), x_hi = std::fmax(x_hi, px);
                y_lo = std::fmin(y_lo, py), y_hi = std::fmax(y_hi, py);
            }
            uint32_t bx0 = 0, by0 = 0, bx1 = b.columns, by1 = b.rows;   // blocks [bx0, bx1)
            if (!whole) {
                const double px0 = std::floor(x_lo) - 1.0, px1 = std::ceil(x_hi) + 1.0;
                const double py0 = std::floor(y_lo) - 1.0, py1 = std::ceil(y_hi) + 1.0;
                if (px1 < 0.0 || py1 < 0.0 || px0 >= double(job.width) || py0 >= double(job.height)) continue;
                bx0 = px0 > 0.0 ? uint32_t(px0) / b.block : 0;
                by0 = py0 > 0.0 ? uint32_t(py0) / b.block : 0;
                bx1 = px1 < double(job.width - 1) ? uint32_t(px1) / b.block + 1 : b.columns;
                by1 = py1 < double(job.height - 1) ? uint32_t(py1) / b.block + 1 : b.rows;
            }
            const float n = round_down(nearest - b.base), f = round_up(farthest - b.base);
            for (uint32_t by = by0; by < by1; ++by) {
                float *__restrict near_row = near_depth + by * b.columns, *__restrict far_row = far_depth + by * b.columns;
                for (uint32_t bx = bx0; bx < bx1; ++bx) near_row[bx] = n < near_row[bx] ? n : near_row[bx];
                for (uint32_t bx = bx0; bx < bx1; ++bx) far_row[bx] = f > far_row[bx] ? f : far_row[bx];
            }
        }
}

}  // namespace

void build_ray_bounds(Engine *e, const PreparedRender &pr, const RenderPlan &plan, RayBounds *out) {
    RayBounds b{};
    const RenderOptions &o = pr.options;
    const RenderSetup &rs = pr.setup;
    const bool octree = plan.traversal == Traversal::Octree || plan.traversal == Traversal::HalfSkewed;
    const CameraFrame &cam = pr.camera;
    const RaySpace &space = pr.space;
    double centre[3], frame_centre[3];  // the volume's (the brick's) centre, index space and frame
    for (int a = 0; a < 3; ++a) {
        centre[a] = 0.5 * double(rs.volume.dim[a] - 1);
        frame_centre[a] = (centre[a] + space.offset[a]) * space.spacing[a];
    }
    const ScreenProjection screen = screen_projection(cam, frame_centre);
    *out = b;
    if (!octree || o.projection != Projection::Composite || !screen.valid || rs.top < 1) return;

    // The widened octants absorb up to a cell of the rays' straying from the ideal rays.
    if (!rays_near_ideal(cam, space)) return;

    b.orthographic = cam.orthographic;
    const uint32_t longest = cam.width > cam.height ? cam.width : cam.height;
    b.block = (longest + kBoundBlocks - 1) / kBoundBlocks;
    b.block = b.block > kMinBoundBlock ? b.block : kMinBoundBlock;
    b.columns = (cam.width + b.block - 1) / b.block;
    b.rows = (cam.height + b.block - 1) / b.block;
    double axis2 = 0.0;
    for (int a = 0; a < 3; ++a) {
        b.eye[a] = cam.eye[a] / space.spacing[a] - space.offset[a];
        b.axis[a] = cam.forward[a] / space.spacing[a];
        axis2 += b.axis[a] * b.axis[a];
    }
    for (int a = 0; a < 3; ++a) b.axis[a] /= std::sqrt(axis2);
    if (b.orthographic) {  // depths are relative: move the eye along the view to the centre's plane
        double along = 0.0;
        for (int a = 0; a < 3; ++a) along += (centre[a] - b.eye[a]) * b.axis[a];
        for (int a = 0; a < 3; ++a) b.eye[a] += b.axis[a] * along;
    }
    box_depths(b, centre, centre, &b.base, &b.base);
    if (!std::isfinite(b.base)) return;

    b.level = bound_level(rs, uint64_t(cam.width) * cam.height);
    BoundsJob job{&rs, &space, &screen, &b, cam.width, cam.height, e->at<float>(e->layout.ray_bounds), {}};
    jobs_run(&e->jobs, project_slice, &job, rs.conventional[b.level].n[2]);

    // Worker 0's tables become the render's, with every other worker's merged in.
    const uint32_t cells = b.columns * b.rows;
    b.near_depth = job.tables;
    b.far_depth = b.near_depth + cells;
    if (!job.started[0]) fill_none(b.near_depth, b.far_depth, cells);
    for (uint32_t w = 1; w < e->config.workers; ++w) {
        if (!job.started[w]) continue;
        const float *near_w = job.tables + w * BoundsJob::kTableFloats, *far_w = near_w + cells;
        for (uint32_t i = 0; i < cells; ++i) {
            b.near_depth[i] = near_w[i] < b.near_depth[i] ? near_w[i] : b.near_depth[i];
            b.far_depth[i] = far_w[i] > b.far_depth[i] ? far_w[i] : b.far_depth[i];
        }
    }
    b.active = true;
    *out = b;
}

}  // namespace hso
