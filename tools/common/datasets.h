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
    float up_sign;               // -1 flips the orbit camera's up (cthead: z runs skull to neck)
    const char *translucent;     // preset names
    const char *opaque;
};

struct Preset {
    const char *name;
    const char *description;
    const char *points;          // "scalar r g b a" lines
};

const DatasetInfo *find_dataset(const std::string &name);
const Preset *find_preset(const std::string &name);
const std::vector<Preset> &presets();

}  // namespace hso_tools
