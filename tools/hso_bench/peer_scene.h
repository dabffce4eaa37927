// The scene a peer renderer (VTK, through vtk_peer.py) is given: hso's camera, volume, control
// points and render settings turned into VTK's terms, written as the JSON the driver reads.
// Pure functions, so a unit test can check the translation without VTK.
#pragma once

#include <string>
#include <vector>

#include "common/core/transfer_function_file.h"
#include "common/core/volume.h"
#include "hso/hso.h"

namespace hso_bench {

// vtkCamera's parameters for an hso camera: position, focal point and view up copied (VTK, like
// hso, takes right = forward x up), the vertical view angle (hso's fov_y, 0 = 30), and for an
// orthographic camera the parallel scale, which is half the image height (hso's view_height,
// 0 = the volume box's diagonal).
struct VtkCamera {
    double position[3], focal_point[3], view_up[3];
    double view_angle;
    bool parallel;
    double parallel_scale;
};
VtkCamera vtk_camera(const hso_camera &camera, const hso_tools::VolumeFile &volume);

// hso's opacity is per reference voxel (the smallest spacing), corrected as 1 - (1 - a)^step;
// VTK's ScalarOpacityUnitDistance is the same correction in world units.
double opacity_unit_distance(const hso_tools::VolumeFile &volume);

struct PeerScene {
    std::string mapper;                       // "fixed-point" or "gpu"
    std::vector<double> steps;                // in reference voxels (the driver scales them)
    unsigned warmup = 1, frames = 3, threads = 2, size = 256;
    bool shade = false;
};

// The driver's SCENE.json (see vtk_peer.py) for this volume, control points and camera.
// Shading, when on, carries hso's Blinn-Phong constants (engine/src/integrate/integrate.h).
std::string peer_scene_json(const hso_tools::VolumeFile &volume, const std::vector<hso_tools::ControlPoint> &points,
                            const hso_camera &camera, const PeerScene &scene);

}  // namespace hso_bench
