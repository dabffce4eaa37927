// What one benchmark scene is: a dataset's transfer function (a file in transfer_functions/)
// and the render desc of a fixed orbit camera, perspective or parallel.
#pragma once

#include <string>

#include "common/core/transfer_function_file.h"
#include "common/core/volume.h"
#include "hso/hso.h"

namespace hso_bench {

// The camera every scene uses: 30 degrees azimuth (no ray runs along an octant face),
// 20 degrees elevation, 1.5 bounding-box diagonals away, 30 degree field of view; a parallel
// view is as high as the diagonal.
constexpr double kAzimuth = 30, kElevation = 20, kDistance = 1.5, kFov = 30;

// The render desc of a scene: camera, step, early termination at the engine's default
// (0.99), transparent background, Blinn-Phong for the opaque (isosurface-like) transfer
// function and none for the translucent one. The accelerator is left for the method to set.
hso_render_desc scene_desc(const hso_tools::VolumeFile &volume, bool parallel, bool shade, double step);

// Opaque transfer functions are shaded (they show surfaces); translucent ones are not.
inline bool shade_for(const std::string &tf_kind) { return tf_kind == "opaque"; }

// Reads a transfer-function file and samples it into a 4096-entry table. Throws ToolError.
hso_tools::TransferTable load_table(const std::string &path);

}  // namespace hso_bench
