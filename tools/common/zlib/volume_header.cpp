#include "common/zlib/volume_header.h"

#include <cmath>
#include <cstdio>

#include "common/core/header_text.h"
#include "common/core/tool_error.h"

namespace hso_tools {

void VolumeHeader::set_spacing(int axis, double value) {
    const double size = std::fabs(value);
    if (std::isfinite(size) && size > 1e-12 && size < 1e12) {
        spacing[axis] = float(size);
        return;
    }
    char buf[96];
    std::snprintf(buf, sizeof buf, "spacing %g on axis %d is unusable; using 1", value, axis);
    notes.push_back(buf);
}

void VolumeHeader::set_orientation(const double axes[3][3], const double origin[3], const char *source) {
    orientation = make_orientation(axes, origin, source, &notes);
}

void VolumeHeader::check_overrides(const std::string &path, const VolumeOverrides &o) const {
    if (o.has_dims || o.has_type)
        throw UsageError(path + ": --dims and --type are for headerless raw files; this " + format +
                         " file's header gives them");
}

VolumeFile VolumeHeader::describe(const std::string &path, const VolumeOverrides &o) const {
    VolumeFile v;
    v.path = path;
    v.name = volume_stem(path);
    v.format = format;
    v.notes = notes;
    v.orientation = orientation;
    if (orientation.given) v.notes.push_back("orientation " + orientation_text(orientation));
    for (int a = 0; a < 3; ++a) {
        v.dims[a] = dims[a];
        v.spacing[a] = o.has_spacing ? o.spacing[a] : spacing[a];
    }
    return v;
}

VolumeFile VolumeHeader::finish(const std::string &path, const std::vector<unsigned char> &payload,
                                const VolumeOverrides &o) const {
    VolumeFile v = describe(path, o);
    std::string why;
    char scaling[128];
    std::snprintf(scaling, sizeof scaling, "value scaling %g * stored + %g", map.slope, map.intercept);
    bool stored = false;
    if (!map.identity()) {
        stored = store_samples(payload.data(), voxel_count(), sample, big_endian, map, &v, &why);
        v.notes.push_back(std::string(scaling) + (stored ? " applied" : " NOT applied (" + why +
                                                              "); values are the stored ones"));
    }
    if (!stored && !store_samples(payload.data(), voxel_count(), sample, big_endian, LinearMap{}, &v, &why))
        throw ToolError(path + ": " + sample_type_name(sample) + " voxels cannot be rendered: " + why);
    if (sample == SampleType::Float64)
        v.notes.push_back("stored as float64, held as float32 (each value rounded to the nearest float32)");
    else if (sample_bytes(sample) != v.voxel_bytes() || (sample == SampleType::Int8))
        v.notes.push_back(std::string("stored as ") + sample_type_name(sample) + ", held exactly as " +
                          voxel_type_name(v.type));
    return v;
}

VolumeFile VolumeHeader::load(const std::string &path, const PayloadRegion &region, const VolumeOverrides &o,
                              void (*progress)(double, void *), void *user) const {
    check_payload_claim(region, payload_bytes());  // a lying header is told as such, then the cap
    check_voxel_claim(path, dims, o);
    PayloadTail tail;
    VolumeFile v = finish(path, read_payload(region, payload_bytes(), progress, user, &tail), o);
    note_tail(region, tail, &v);
    return v;
}

void note_tail(const PayloadRegion &region, const PayloadTail &tail, VolumeFile *v) {
    if (tail.more)
        v->notes.push_back(region.path + " holds " +
                           (tail.bytes ? std::to_string(tail.bytes) + " bytes" : std::string("more data")) +
                           " after the voxels the header describes; ignored (are its sizes and type right?)");
}

std::string volume_stem(const std::string &path) {
    std::string name = file_name_of(path);
    for (const char *ext : {".nii.gz", ".nrrd", ".nhdr", ".mha", ".mhd", ".nii", ".hdr", ".img.gz", ".img"})
        if (ends_with_ci(name, ext) && name.size() > std::string(ext).size()) {
            name.resize(name.size() - std::string(ext).size());
            break;
        }
    return name;
}

}  // namespace hso_tools
