// Where the rendering work of a volume lies, known before any brick is read: one pass over the
// volume in z-slabs gathers each cell's value range (a coarse level of the engine's min/max
// octree) and the whole volume's range (what the transfer function is fitted to); under a
// transfer function and a camera the ranges give each cell's expected samples, by which the
// bricks are cut (brick_layout.h) so that they take equal work rather than equal voxels.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "common/core/brick_layout.h"
#include "hso/hso.h"
#include "common/core/volume.h"

namespace hso_tools {

struct WorkGrid {
    uint32_t dims[3] = {0, 0, 0};
    uint32_t cell = 0;  // edge in voxels (a power of two)
    uint32_t cells[3] = {0, 0, 0};
    // Per cell (x fastest): the finite values of voxels c * cell .. (c + 1) * cell per axis,
    // both ends included (a sample inside the cell blends voxels up to the next cell's first),
    // clamped to the volume; lo > hi when it has none.
    std::vector<float> lo, hi;

    // At most 2^21 cells (16 MiB): the cell is the smallest power of two from 2 (the octree's
    // leaf) up that gives that.
    explicit WorkGrid(const uint32_t volume_dims[3]);
    uint64_t bytes() const { return (lo.size() + hi.size()) * sizeof(float); }

    // Folds whole x-y slices z_first .. z_first + count - 1 (voxels of `type`, host byte order,
    // x fastest, as load_volume holds them) into the cells. Slices may come in any order, in
    // any number of calls, and from several processes whose grids are then merged (lo by
    // minimum, hi by maximum).
    void add_slices(const void *voxels, hso_voxel_type type, uint32_t z_first, uint32_t count);
    // The finite voxels' range, as the engine finds it (hso_engine_info.value_min / value_max
    // of the whole volume); 0 and 0 when there is no finite voxel.
    void value_range(float *value_min, float *value_max) const;
};

// The samples each cell is expected to take under the transfer function and the render, from a
// proxy render on the grid: rays through every pixel (or, above 256 x 256, through a grid of
// them standing for their neighbours), lattice points as the engine lays them (no jitter)
// through the volume box, the crop box and the clip planes, counted in the cell they fall in
// when its range holds a value of non-zero opacity (the octree samples such a cell, skips any
// other). Given `bricks` (a previous cut), early termination is foreseen per brick: each ray's
// opacity, foreseen from the cells' ranges through the transfer function, starts again in
// every brick.
WorkMap estimate_work(const WorkGrid &grid, const hso_transfer_function_desc &tf, const VolumeFile &volume,
                      const hso_render_desc &render, uint32_t width, uint32_t height,
                      const BrickLayout *bricks = nullptr);

// Bricks cut by estimated work: `cut` makes a layout from a work map (split_volume, or a search
// for the fewest bricks that fit a memory limit); it is called on the work without
// termination, then twice more on the work the previous cut's bricks would do, each ending its
// rays on its own (the second cut hardly moves). *work (may be null) gets the last estimate.
BrickLayout cut_by_work(const WorkGrid &grid, const hso_transfer_function_desc &tf, const VolumeFile &volume,
                        const hso_render_desc &render, uint32_t width, uint32_t height,
                        const std::function<BrickLayout(const WorkMap &)> &cut, WorkMap *work = nullptr);

}  // namespace hso_tools
