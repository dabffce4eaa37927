// Which transfer-function presets suit a volume, judged by its values (the page lists those
// first and the rest on request): a CT in Hounsfield units gets the HU presets, a uint8 scan
// the 0 .. 255 ones, a 16-bit scan in scanner units those made for such units.
#pragma once

#include <string>
#include <vector>

#include "common/core/datasets.h"
#include "common/core/transfer_function_file.h"
#include "common/core/volume.h"
#include "common/core/volume_statistics.h"

namespace hso_view {

enum class PresetFit {
    own,    // made for this dataset (datasets.h names it, or it is named after that preset)
    fits,   // made for values like these
    other,  // neither: values the voxel type cannot hold, of the other sign, or of another scale
};

// A preset fits when (1) each of its control points is a value the voxel type can hold, (2) it
// has points below 0 exactly when at least 1% of the voxels are below 0 (CT in HU: air), and
// (3) for types wider than uint8, its scalar span is within a factor 4 of the voxels' range.
PresetFit preset_fit(const hso_tools::Preset &preset, const std::vector<hso_tools::ControlPoint> &points,
                     const hso_tools::VolumeFile &volume, const hso_tools::VolumeStatistics &stats,
                     const hso_tools::DatasetInfo *known);

// What the values look like, for the page: "uint8 values", "values from -1024: CT in Hounsfield
// units?", ...
std::string value_kind(const hso_tools::VolumeFile &volume, const hso_tools::VolumeStatistics &stats);

}  // namespace hso_view
