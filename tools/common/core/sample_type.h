// Voxel sample types as volume files store them, and their conversion to the types the engine
// renders: integers to uint8, uint16 or int16, exactly or refused (a volume whose values do not
// fit is reported, never clipped or quantised behind the user's back); float32 and float64 to
// float32 (float64 rounded to the nearest float32; a finite value beyond its range refused).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "common/core/volume.h"

namespace hso_tools {

enum class SampleType { UInt8, Int8, UInt16, Int16, UInt32, Int32, Float32, Float64 };

size_t sample_bytes(SampleType type);
bool host_is_big_endian();
const char *sample_type_name(SampleType type);

// value' = slope * value + intercept (NIfTI's scl_slope / scl_inter, MetaImage has none).
struct LinearMap {
    double slope = 1.0, intercept = 0.0;
    bool identity() const { return slope == 1.0 && intercept == 0.0; }
};

// Decodes `count` samples of `type` from `bytes` (big_endian: the file's byte order), maps
// them, and stores them in v->storage with v->type set to the engine type that holds every
// value exactly: uint8 for 8-bit unsigned data that stays in 0..255, otherwise uint16 or int16
// by the value range; float samples as float32 (see above). Returns false (and says why) when
// some integer value is not a whole number or does not fit 16 bits, or a float value does not
// fit float32; v is then unchanged.
bool store_samples(const unsigned char *bytes, uint64_t count, SampleType type, bool big_endian,
                   const LinearMap &map, VolumeFile *v, std::string *why);

}  // namespace hso_tools
