// Running the VolPack peer (hso-volpack-peer, volpack_peer.cpp) as a child process: whether it
// was built, the scene it is told, one run under a timeout, and its image and times read back.
// hso-bench never links VolPack; the driver is built only where libvolpack1-dev is installed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/transfer_function_file.h"
#include "common/core/volume.h"
#include "hso/hso.h"

namespace hso_bench {

// The driver beside the running executable (hso-bench and the driver are built into one
// directory), "" if there is none.
std::string volpack_driver_beside_me();

// "" if `driver` can run here (it exists, timeout is on PATH), else what is missing and how to
// get it.
std::string volpack_unavailable_reason(const std::string &driver);

struct VolpackSettings {
    uint32_t size = 512;                 // image width = height
    double termination = 0.99;           // hso's default early termination
    uint32_t warmup = 1, frames = 5;     // render calls, untimed and timed
    uint32_t classifications = 3;        // vpClassifyVolume calls, each timed
};

// The driver's SCENE file (its format: volpack_peer.cpp) for this volume, hso's table and an
// orthographic hso camera.
std::string volpack_scene_text(const hso_tools::VolumeFile &volume, const hso_tools::TransferTable &table,
                               const hso_camera &camera, const VolpackSettings &settings);

struct VolpackRun {
    std::string version;             // VolPack's VP_VERSION
    std::string principal_axis;      // the axis it sliced along: x, y or z
    double opacity_exponent = 1;     // what hso's opacities were raised to (1 for isotropic data)
    uint64_t classified_bytes = 0;   // its three run-length encoded copies
    double octree_ms = 0;            // the min-max octree, once per volume
    std::vector<double> classify_ms, render_ms;
    // VolPack's 8-bit image as floats, row 0 at the top, premultiplied: `image` is byte / 255,
    // as VolPack wrote it; `midpoint` reads a byte b > 0 as (b + 0.5) / 255, the middle of the
    // values VolPack's truncation to 8 bits maps to b.
    std::vector<float> image, midpoint;
};

// Runs the driver on `scene_text` (volpack_scene_text) at size x size; throws ToolError with the
// child's standard error if it fails, crashes or outlives timeout_s seconds.
VolpackRun run_volpack_peer(const std::string &driver, const std::string &scene_text, uint32_t size,
                            unsigned timeout_s);

}  // namespace hso_bench
