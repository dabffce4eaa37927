// The page's three slice panes: which index axis each one cuts across, how its image is laid
// out on screen, and the slice images themselves (voxels as they are, nearest, no resampling).
//
// With a patient frame in the file the panes are axial, coronal and sagittal, cut across the
// index axis nearest to S-I, P-A and L-R, and drawn as radiologists read them: axial from the
// feet with anterior up (the patient's left on the image's right), coronal from the front and
// sagittal from the patient's left, head up. A file without one is shown the same way with its
// index axes taken as x, y, z (so the "axial" pane is the x-y plane, y down, x right), and the
// panes are named by axis instead.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/core/label_table_file.h"
#include "common/core/volume.h"

namespace hso_view {

struct SlicePane {
    std::string name;      // "axial", "coronal", "sagittal"; "xy", "xz", "yz" without a patient frame
    int normal = 2;        // the index axis the pane cuts across
    int across = 0;        // the index axis along the image's width
    int down = 1;          // the index axis along the image's height
    bool across_flip = false, down_flip = false;  // true: the index falls to the right / downwards
    std::string left, right, top, bottom;         // what lies that way: "R", "L", ... or "-x", "+x", ...
};

std::array<SlicePane, 3> slice_panes(const hso_tools::VolumeFile &volume);

// What a slice shows: a grey window (black at lo, white at hi, clamped), or, for a label map,
// each label's colour in `labels` (black where a label is missing or has opacity 0).
struct SliceLook {
    double lo = 0, hi = 1;
    const hso_tools::LabelTable *labels = nullptr;
};

// The slice at `index` along the pane's normal (0 .. dims[normal] - 1) as RGBA8 pixels, row 0
// at the top: dims[across] x dims[down] of them.
std::vector<uint32_t> slice_pixels(const hso_tools::VolumeFile &volume, const SlicePane &pane, uint32_t index,
                                   const SliceLook &look);

// The voxel's value as a double (integer types exactly; float32 as stored).
double voxel_value(const hso_tools::VolumeFile &volume, uint32_t x, uint32_t y, uint32_t z);

// The world position (LPS millimetres when the file gave a patient frame) of a voxel's centre.
void voxel_world(const hso_tools::VolumeFile &volume, const double voxel[3], double world[3]);

}  // namespace hso_view
