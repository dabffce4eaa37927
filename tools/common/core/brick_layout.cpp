#include "common/core/brick_layout.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/core/tool_error.h"

namespace hso_tools {

namespace {

// The work of each voxel slice of `box` across `axis` (each cell's work spread evenly over its
// voxels along the axis).
std::vector<double> slice_work(const WorkMap &w, const VoxelBox &box, int axis) {
    const int b = (axis + 1) % 3, c = (axis + 2) % 3;
    const auto overlap = [&](int a, uint32_t cell) {
        const VoxelBox cb = w.cell_box(a == 0 ? cell : 0, a == 1 ? cell : 0, a == 2 ? cell : 0);
        const uint32_t lo = std::max(cb.first[a], box.first[a]), hi = std::min(cb.end[a], box.end[a]);
        return hi > lo ? double(hi - lo) / double(cb.end[a] - cb.first[a]) : 0.0;
    };
    std::vector<double> along(w.cells[axis], 0.0);
    uint32_t at[3];
    for (at[b] = std::min(box.first[b] / w.cell, w.cells[b] - 1); at[b] < w.cells[b] && at[b] * w.cell < box.end[b]; ++at[b]) {
        const double fb = overlap(b, at[b]);
        for (at[c] = std::min(box.first[c] / w.cell, w.cells[c] - 1); at[c] < w.cells[c] && at[c] * w.cell < box.end[c]; ++at[c]) {
            const double fc = fb * overlap(c, at[c]);
            if (fc == 0) continue;
            for (at[axis] = 0; at[axis] < w.cells[axis]; ++at[axis])
                along[at[axis]] += fc * w.weight[(size_t(at[2]) * w.cells[1] + at[1]) * w.cells[0] + at[0]];
        }
    }
    // A cell's work lies at positions [c * cell, (c + 1) * cell) (estimate_work: a point at x
    // is in the cell of floor(x)), while voxel v owns the positions [v - 0.5, v + 0.5) (the
    // bricks' half-open boxes): half of each unit of positions goes to each voxel it touches.
    std::vector<double> at_position, slices;
    for (uint32_t v = box.first[axis]; v < box.end[axis]; ++v) {
        const uint32_t cell = std::min(v / w.cell, w.cells[axis] - 1);
        const VoxelBox cb = w.cell_box(axis == 0 ? cell : 0, axis == 1 ? cell : 0, axis == 2 ? cell : 0);
        at_position.push_back(along[cell] / double(cb.end[axis] - cb.first[axis]));
        slices.push_back(0.5 * (at_position.back() + at_position[at_position.size() > 1 ? at_position.size() - 2 : 0]));
    }
    return slices;
}

// The cut (the low side's length, 1 .. slices - 1) whose running sum of `slices` is nearest
// `share` of their total, preferably on an even voxel (global index): a brick's octree leaves
// are two voxels wide from its first stored voxel, two ghosts before its first owned one, so
// they then fall on the whole volume's, and the bricks sample exactly the points the whole
// volume's octree samples. An odd voxel is taken only when it comes nearer by more than 1% of
// the total (a small box, work in a thin slab).
uint32_t nearest_cut(const std::vector<double> &slices, uint32_t first, double share) {
    double total = 0;
    for (double x : slices) total += x;
    const double target = share * total;
    uint32_t best[2] = {0, 0};  // even, odd
    double miss[2] = {HUGE_VAL, HUGE_VAL}, sum = 0;
    for (uint32_t k = 1; k < slices.size(); ++k) {
        sum += slices[k - 1];
        const int odd = (first + k) % 2;
        if (std::fabs(sum - target) < miss[odd]) best[odd] = k, miss[odd] = std::fabs(sum - target);
    }
    return miss[0] <= miss[1] + 0.01 * total ? best[0] : best[1];
}

// Cuts `box` among bricks first .. first + count - 1; returns the node (a cut, or ~brick).
int split_box(BrickLayout *layout, const VoxelBox &box, uint32_t first, uint32_t count, const WorkMap *work) {
    if (count == 1) {
        layout->bricks[first].owned = box;
        return ~int(first);
    }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
        if (box.end[a] - box.first[a] > box.end[axis] - box.first[axis]) axis = a;
    const uint32_t length = box.end[axis] - box.first[axis];
    const uint32_t low_count = count / 2;
    // In proportion to the brick counts, so an odd count still gives bricks of equal work:
    // the voxels, or the work where the box holds some.
    std::vector<double> slices;
    if (work) slices = slice_work(*work, box, axis);
    double held = 0;
    for (double x : slices) held += x;
    if (!(held > 0)) slices.assign(length, 1.0);
    const uint32_t low_length = nearest_cut(slices, box.first[axis], double(low_count) / double(count));
    if (low_length == 0 || low_length == length)
        throw ToolError("cannot cut " + std::to_string(length) + " voxels along " + "xyz"[axis] + " among " +
                        std::to_string(count) + " bricks (too many processes for this volume)");
    VoxelBox low = box, high = box;
    low.end[axis] = high.first[axis] = box.first[axis] + low_length;
    const size_t at = layout->cuts.size();
    layout->cuts.push_back({axis, low.end[axis], 0, 0});
    const int l = split_box(layout, low, first, low_count, work);
    const int h = split_box(layout, high, first + low_count, count - low_count, work);
    layout->cuts[at].low = l;
    layout->cuts[at].high = h;
    return int(at);
}

}  // namespace

VoxelBox WorkMap::cell_box(uint32_t cx, uint32_t cy, uint32_t cz) const {
    const uint32_t c[3] = {cx, cy, cz};
    VoxelBox b{};
    for (int a = 0; a < 3; ++a) {
        b.first[a] = c[a] * cell;
        b.end[a] = c[a] + 1 == cells[a] ? dims[a] : (c[a] + 1) * cell;
    }
    return b;
}

double WorkMap::box_work(const VoxelBox &box) const {
    // The box's faces as plain values, read once.
    uint32_t first[3], end[3], lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        first[a] = box.first[a];
        end[a] = box.end[a];
    }
    for (int a = 0; a < 3; ++a) {
        const uint32_t below = first[a] > 0 ? (first[a] - 1) / cell : 0, top = cells[a] - 1;
        const uint32_t above = (end[a] + cell - 1) / cell;
        lo[a] = below < top ? below : top;
        hi[a] = above < cells[a] ? above : cells[a];
    }
    double sum = 0;
    for (uint32_t z = lo[2]; z < hi[2]; ++z)
        for (uint32_t y = lo[1]; y < hi[1]; ++y)
            for (uint32_t x = lo[0]; x < hi[0]; ++x) {
                const double w = weight[(size_t(z) * cells[1] + y) * cells[0] + x];
                if (w == 0) continue;
                // The box owns positions [first - 0.5, end - 0.5) (the volume's faces closed),
                // the cell's work lies at [c * cell, (c + 1) * cell): see slice_work.
                const VoxelBox cb = cell_box(x, y, z);
                double f = w;
                for (int a = 0; a < 3; ++a) {
                    const double from = first[a] ? first[a] - 0.5 : 0.0;
                    const double to = end[a] < dims[a] ? end[a] - 0.5 : double(dims[a]);
                    const double s = std::max(double(cb.first[a]), from), e = std::min(double(cb.end[a]), to);
                    f *= e > s ? (e - s) / double(cb.end[a] - cb.first[a]) : 0.0;
                }
                sum += f;
            }
    return sum;
}

BrickLayout split_volume(const uint32_t dims[3], uint32_t count, uint32_t ghosts, const WorkMap *work) {
    if (count == 0) throw ToolError("no bricks asked for");
    if (work)
        for (int a = 0; a < 3; ++a)
            if (work->dims[a] != dims[a] || work->cells[a] == 0)
                throw ToolError("internal error: the work map is not of this volume");
    BrickLayout layout;
    VoxelBox whole{};
    for (int a = 0; a < 3; ++a) {
        layout.dims[a] = dims[a];
        whole.end[a] = dims[a];
    }
    layout.bricks.resize(count);
    layout.root = split_box(&layout, whole, 0, count, work);
    for (Brick &b : layout.bricks)
        for (int a = 0; a < 3; ++a) {
            b.stored.first[a] = b.owned.first[a] > ghosts ? b.owned.first[a] - ghosts : 0;
            b.stored.end[a] = std::min(dims[a], b.owned.end[a] + ghosts);
        }
    return layout;
}

std::vector<int> visibility_order(const BrickLayout &layout, const hso_camera &camera, const VolumeFile &volume) {
    // The eye (perspective) or the view direction (orthographic) in the volume's index space:
    // world -> volume frame with D's transpose (the engine's mapping), then voxels.
    const auto &d = volume.orientation.direction;
    double eye[3], forward[3];
    for (int b = 0; b < 3; ++b) {
        eye[b] = forward[b] = 0;
        for (int a = 0; a < 3; ++a) {
            eye[b] += d[a][b] * (double(camera.position[a]) - volume.orientation.origin[a]);
            forward[b] += d[a][b] * (double(camera.target[a]) - double(camera.position[a]));
        }
        eye[b] /= volume.spacing[b];
        forward[b] /= volume.spacing[b];
    }
    const bool ortho = camera.projection == HSO_PROJECTION_ORTHOGRAPHIC;
    std::vector<int> order;
    std::vector<int> stack{layout.root};  // depth first, the near side popped first
    while (!stack.empty()) {
        const int node = stack.back();
        stack.pop_back();
        if (node < 0) {
            order.push_back(~node);
            continue;
        }
        const BrickLayout::Cut &c = layout.cuts[size_t(node)];
        // The cut is the face between voxel centres at - 1 and at: index coordinate at - 0.5.
        const bool low_first = ortho ? forward[c.axis] >= 0 : eye[c.axis] < double(c.at) - 0.5;
        stack.push_back(low_first ? c.high : c.low);
        stack.push_back(low_first ? c.low : c.high);
    }
    return order;
}

}  // namespace hso_tools
