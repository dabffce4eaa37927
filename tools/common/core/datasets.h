// What the tools know about the datasets in ../shared/data (see its MANIFEST.md): voxel spacing,
// which way is up, and the transfer-function presets that show each one. Presets are control
// points in the transfer-function file format (see transfer_function_file.h).
#pragma once

#include <string>
#include <vector>

namespace hso_tools {

struct DatasetInfo {
    const char *name;            // file-name prefix, e.g. "engine"
    float spacing[3];
    // How the dataset is shown upright: the orbit's base in its index axes (raw files carry no
    // orientation), up the object's up (bonsai +y, teapot -y, cthead -z: z runs skull to neck)
    // and eye the side that faces the viewer at azimuth 0.
    double eye[3], up[3];
    // hso-bench's scenes keep the orbit of earlier versions, so runs stay comparable: eye +x and
    // up +z for every dataset, the image's up flipped by up_sign (-1: cthead).
    float up_sign;
    const char *translucent;     // preset names: hso-render's default (cthead: cthead-bone, not the
    const char *opaque;          // washed-out "cthead") and --opaque's
};

struct Preset {
    const char *name;
    const char *suits;           // the data it is made for: "CT in HU (int16)", "any uint8 scan"
    const char *description;
    const char *points;          // "scalar r g b a" lines
};

const DatasetInfo *find_dataset(const std::string &name);
const Preset *find_preset(const std::string &name);
const std::vector<Preset> &presets();

}  // namespace hso_tools
