// Hard cases for numerical stability (issue 5): what the hard-case files share (volumes, cameras,
// scene lists, tables). Every scene goes through check_scene (hard_case_check.h): every
// accelerator x leap mode x resume policy equals HSO_ACCEL_NONE bit for bit on RGBA32F, no
// NaN/Inf, every ray's work bounded. The categories, a file each: ray directions
// (directions_test.cpp), geometry (geometry_test.cpp), volume sizes (sizes_test.cpp), data
// (data_test.cpp), projections and clipping, orientation, transfer functions and steps; the
// tally last (tally_test.cpp). Images are small (8 .. 48 pixels a side) so the suite stays cheap
// under the sanitizers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hard_case_check.h"

namespace hso_hard {

constexpr float kDenormal = 1e-40f;

std::string fmt(double v);

// ------------------------------------------------------------------------------------------
// Volumes
// ------------------------------------------------------------------------------------------

// Features placed exactly where space leaping is fragile: one-voxel planes on octant faces
// (x = 32 is a level-5 face, y = 16 a level-4 face, z = 24 a half-skewed level-4 face), a line
// along an octant edge (y = z = 32), lone voxels on node corners (including the volume's own
// corners) and a small ball. 56 x 48 x 40 voxels.
Volume face_volume(hso_voxel_type type = HSO_VOXEL_UINT8, int32_t high = 200);

// Smooth ball plus sparse noise, scaled to [0, high] (or [low, high] for signed data).
Volume mixed_volume(hso_voxel_type type, uint32_t nx, uint32_t ny, uint32_t nz, int32_t low, int32_t high,
                    uint32_t seed = 1);

// ------------------------------------------------------------------------------------------
// Cameras
// ------------------------------------------------------------------------------------------

hso_render_desc desc_for(const hso_camera &c, float step = 0.0f, bool shade = false);

// Orthographic view along sign * axis. The image (n x n, n a power of two, pitch a power of
// two) is centred at index coordinates (cu, cw) on the other two axes, so pixel x of the row
// axis starts at cu + (x + 0.5 - n / 2) * pitch exactly: with cu = 7.25 and pitch 0.5 the ray
// origins run -0.5, 0, 0.5, ..., 15 (the box face, every cell face, every voxel centre).
hso_camera axis_view(const Volume &v, int axis, int sign, double cu, double cw, double pitch, uint32_t n);

double box_diagonal(const Volume &v);

void centre_of(const Volume &v, double c[3]);

// A handful of ordinary views of any volume: default, oblique perspective and orthographic,
// the three axes (pixel centres on integers), from inside.
struct Scene {
    std::string what;
    hso_render_desc rd;
    uint32_t w, h;
};

std::vector<Scene> standard_scenes(const Volume &v, float step = 0.0f, uint32_t n = 24);

// Runs a group of scenes; x.visible asks that at least one of them shows something.
void run_scenes(const Rig &rig, const std::string &category, const std::string &prefix,
                const std::vector<Scene> &scenes, const Expect &x = {});

// ------------------------------------------------------------------------------------------
// Transfer functions
// ------------------------------------------------------------------------------------------

Table table_from(float lo, float hi, const std::vector<float> &alphas);

Table single_entry(float lo, float hi, uint32_t entries, uint32_t which, float alpha);

}  // namespace hso_hard
