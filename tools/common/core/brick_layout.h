// How sort-last rendering cuts a volume into bricks, one per process, and in which order their
// images composite for a camera. The bricks come from recursive bisection (a k-d tree): each cut
// halves the process count and splits the current box's longest axis in proportion, so every
// brick is a box and any camera has a front-to-back order — at each cut the side holding the eye
// (perspective) or the side the rays enter first (orthographic) comes first.
#pragma once

#include <cstdint>
#include <vector>

#include "hso/hso.h"
#include "common/core/volume.h"

namespace hso_tools {

struct Brick {
    VoxelBox owned;   // the voxels this brick renders (hso_volume_desc owned_first / owned_end)
    VoxelBox stored;  // what it holds: owned plus the ghost layers, cut at the volume's faces
};

struct BrickLayout {
    uint32_t dims[3] = {0, 0, 0};
    std::vector<Brick> bricks;  // brick i belongs to process (MPI rank) i
    // The k-d tree: a cut of `axis` at global voxel `at` (voxels below it go to `low`); a child
    // >= 0 is another cut, < 0 is brick ~child.
    struct Cut {
        int axis;
        uint32_t at;
        int low, high;
    };
    std::vector<Cut> cuts;
    int root = -1;  // ~0 (brick 0) for a single brick
};

// Expected rendering work per cell of a coarse grid over the volume (work_grid.h makes one):
// cell (cx, cy, cz) owns voxels c * cell .. (c + 1) * cell - 1 per axis, the last cell up to the
// volume's end; its work is spread evenly over them.
struct WorkMap {
    uint32_t dims[3] = {0, 0, 0};
    uint32_t cell = 1;
    uint32_t cells[3] = {0, 0, 0};
    std::vector<double> weight;  // x fastest
    VoxelBox cell_box(uint32_t cx, uint32_t cy, uint32_t cz) const;
    // The work in `box`: each cell's weight times the share of it inside (the cell's work at
    // positions [c * cell, (c + 1) * cell), the box's [first - 0.5, end - 0.5)).
    double box_work(const VoxelBox &box) const;
};

// Cuts a volume of `dims` into `count` bricks, each with `ghosts` layers of ghost voxels (the
// engine needs 1, 2 with shading). Each cut splits the longest axis of its box so that the two
// sides hold voxels — or, given `work` (of the same dims), expected work — in proportion to
// their brick counts; a box without work is cut by voxels. Throws ToolError when a brick would
// own no voxel.
BrickLayout split_volume(const uint32_t dims[3], uint32_t count, uint32_t ghosts, const WorkMap *work = nullptr);

// The bricks front to back as the camera sees them: `volume` gives the volume's spacing and
// orientation (its dims are the layout's).
std::vector<int> visibility_order(const BrickLayout &layout, const hso_camera &camera, const VolumeFile &volume);

}  // namespace hso_tools
