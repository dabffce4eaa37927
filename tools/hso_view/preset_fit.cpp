#include "preset_fit.h"

#include <cmath>

namespace hso_view {

using namespace hso_tools;

namespace {

double lowest(const VolumeStatistics &s) { return s.is_float ? s.float_min : s.min; }
double highest(const VolumeStatistics &s) { return s.is_float ? s.float_max : s.max; }

// At least 1% of the voxels below 0 (float volumes: any, as they have no percentiles here).
bool mostly_signed(const VolumeStatistics &s) { return s.is_float ? s.float_min < 0 : s.p1 < 0; }

}  // namespace

PresetFit preset_fit(const Preset &preset, const std::vector<ControlPoint> &points, const VolumeFile &volume,
                     const VolumeStatistics &stats, const DatasetInfo *known) {
    if (known) {
        const std::string own = known->translucent;
        const std::string name = preset.name;
        if (name == own || name == known->opaque || name.rfind(own + "-", 0) == 0) return PresetFit::own;
    }
    if (points.empty()) return PresetFit::other;
    const double first = points.front().scalar, last = points.back().scalar;
    double type_lo = -INFINITY, type_hi = INFINITY;
    if (volume.type == HSO_VOXEL_UINT8) type_lo = 0, type_hi = 255;
    else if (volume.type == HSO_VOXEL_UINT16) type_lo = 0, type_hi = 65535;
    else if (volume.type == HSO_VOXEL_INT16) type_lo = -32768, type_hi = 32767;
    if (first < type_lo || last > type_hi) return PresetFit::other;
    if ((first < 0) != mostly_signed(stats)) return PresetFit::other;
    if (volume.type != HSO_VOXEL_UINT8) {
        const double range = highest(stats) - lowest(stats), span = last - first;
        if (!(range > 0) || span < range / 4 || span > range * 4) return PresetFit::other;
    }
    return PresetFit::fits;
}

std::string value_kind(const VolumeFile &volume, const VolumeStatistics &stats) {
    char text[160];
    if (volume.type == HSO_VOXEL_UINT8) return "uint8 values";
    if (mostly_signed(stats))
        std::snprintf(text, sizeof text, "%s values from %g: CT in Hounsfield units, or other signed data",
                      voxel_type_name(volume.type), lowest(stats));
    else
        std::snprintf(text, sizeof text, "%s values %g .. %g: MR, CT in scanner units, or other", voxel_type_name(volume.type),
                      lowest(stats), highest(stats));
    return text;
}

}  // namespace hso_view
