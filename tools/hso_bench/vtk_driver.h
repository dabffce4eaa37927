// Running the VTK peer (vtk_peer.py) as a child process: is VTK there, where the script is, one
// run under xvfb-run with a timeout, and its images and timings read back.
#pragma once

#include <string>
#include <vector>

#include "peer_scene.h"

namespace hso_bench {

// "" if the peer can run here (the script found, /usr/bin/python3 imports vtk, xvfb-run and
// timeout on PATH), else what is missing and how to install it.
std::string vtk_unavailable_reason();

struct VtkStepResult {
    double step = 0;
    std::vector<double> frame_ms, raycast_ms;   // whole Render() call; mapper start..end events
    std::vector<float> image;                   // RGBA32F premultiplied, row 0 at the top
};

struct VtkRun {
    std::string vtk_version;
    std::vector<VtkStepResult> steps;
};

// Runs the driver for `scene_json` (peer_scene_json) at size x size; throws ToolError with the
// child's standard error if it fails, crashes or outlives timeout_s seconds.
VtkRun run_vtk_peer(const std::string &scene_json, unsigned size, unsigned timeout_s);

}  // namespace hso_bench
