#include "common/zlib/volume_scan.h"

#include <algorithm>
#include <cstring>
#include <vector>

namespace hso_tools {

namespace {

uint32_t slices_per_slab(const VolumeFile &info, uint64_t sample_bytes, uint64_t slab_bytes) {
    const uint64_t slice = uint64_t(info.dims[0]) * info.dims[1] * sample_bytes;
    return uint32_t(std::max<uint64_t>(1, std::min<uint64_t>(info.dims[2], slab_bytes / slice)));
}

}  // namespace

uint64_t scan_slices(const BoxSource &source, WorkGrid *grid, uint32_t z_first, uint32_t z_end, uint64_t slab_bytes) {
    const VolumeFile &info = source.info();
    const uint32_t per_slab = slices_per_slab(info, source.sample_bytes(), slab_bytes);
    uint64_t read = 0;
    for (uint32_t z = z_first; z < z_end; z += per_slab) {
        const VoxelBox slab{{0, 0, z}, {info.dims[0], info.dims[1], std::min(z_end, z + per_slab)}};
        BoxReadStats stats;
        const VolumeFile v = source.read(slab, &stats, true);
        grid->add_slices(v.voxels(), v.type, z, v.dims[2]);
        read += stats.stored_bytes + stats.compressed_bytes;
    }
    return read;
}

uint64_t decode_to_copy(BoxSource *source, PayloadCopy *copy, WorkGrid *grid, uint64_t slab_bytes) {
    const VolumeFile &info = source->info();
    const uint64_t slice = uint64_t(info.dims[0]) * info.dims[1] * source->sample_bytes();
    const uint32_t per_slab = slices_per_slab(info, source->sample_bytes(), slab_bytes);
    // Whole slices gathered from the decoder's pieces, in host order for the grid: uint16_t
    // storage keeps them aligned for every voxel type.
    std::vector<uint16_t> storage(grid ? size_t((per_slab * slice + 1) / 2) : 0);
    unsigned char *slab = reinterpret_cast<unsigned char *>(storage.data());
    uint64_t held = 0;
    uint32_t next_z = 0;
    const auto flush = [&] {
        const uint32_t slices = uint32_t(held / slice);
        source->to_host_order(slab, held);
        grid->add_slices(slab, info.type, next_z, slices);
        next_z += slices;
        held = 0;
    };
    BoxReadStats stats;
    source->decode_all(
        [&](uint64_t, const unsigned char *bytes, size_t n) {
            copy->append(bytes, n);
            while (grid && n > 0) {
                const size_t take = size_t(std::min<uint64_t>(n, per_slab * slice - held));
                std::memcpy(slab + held, bytes, take);
                held += take;
                bytes += take;
                n -= take;
                if (held == per_slab * slice) flush();
            }
        },
        &stats);
    if (grid && held) flush();
    copy->finish();
    source->read_from_copy(copy->read_path());
    return stats.compressed_bytes;
}

}  // namespace hso_tools
