#include "brick_layout.h"

#include <algorithm>
#include <string>

#include "tool_error.h"

namespace hso_tools {

namespace {

// Cuts `box` among bricks first .. first + count - 1; returns the node (a cut, or ~brick).
int split_box(BrickLayout *layout, const VoxelBox &box, uint32_t first, uint32_t count) {
    if (count == 1) {
        layout->bricks[first].owned = box;
        return ~int(first);
    }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
        if (box.end[a] - box.first[a] > box.end[axis] - box.first[axis]) axis = a;
    const uint32_t length = box.end[axis] - box.first[axis];
    const uint32_t low_count = count / 2;
    // In proportion to the process counts, so an odd count still gives bricks of equal work.
    const uint32_t low_length = uint32_t((uint64_t(length) * low_count + count / 2) / count);
    if (low_length == 0 || low_length == length)
        throw ToolError("cannot cut " + std::to_string(length) + " voxels along " + "xyz"[axis] + " among " +
                        std::to_string(count) + " bricks (too many processes for this volume)");
    VoxelBox low = box, high = box;
    low.end[axis] = high.first[axis] = box.first[axis] + low_length;
    const size_t at = layout->cuts.size();
    layout->cuts.push_back({axis, low.end[axis], 0, 0});
    const int l = split_box(layout, low, first, low_count);
    const int h = split_box(layout, high, first + low_count, count - low_count);
    layout->cuts[at].low = l;
    layout->cuts[at].high = h;
    return int(at);
}

}  // namespace

BrickLayout split_volume(const uint32_t dims[3], uint32_t count, uint32_t ghosts) {
    if (count == 0) throw ToolError("no bricks asked for");
    BrickLayout layout;
    VoxelBox whole{};
    for (int a = 0; a < 3; ++a) {
        layout.dims[a] = dims[a];
        whole.end[a] = dims[a];
    }
    layout.bricks.resize(count);
    layout.root = split_box(&layout, whole, 0, count);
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
