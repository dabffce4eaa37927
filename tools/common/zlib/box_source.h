// A volume file opened for box reads (volume_file.h, "Box reads"): the header parsed and the
// payload's fit checked once, then any number of boxes read from it — the bricks of one
// process (hso-render --max-memory) or of one rank. A compressed payload can be decoded once
// into a stored copy (payload_copy.h) that the boxes are then read from, seek by seek.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/volume.h"
#include "common/zlib/payload_box.h"
#include "common/zlib/volume_header.h"

namespace hso_tools {

class BoxSource {
   public:
    // Throws what read_volume_info throws (the refusals of box reads, a payload that does not fit).
    BoxSource(const std::string &path, const VolumeOverrides &overrides);

    // read_volume_info's answer: the whole volume without voxels.
    const VolumeFile &info() const { return info_; }
    bool compressed() const { return region_.compression == Compression::Deflate; }
    uint64_t sample_bytes() const;
    uint64_t payload_bytes() const { return info_.voxel_count() * sample_bytes(); }

    // The voxels of `box` (global indices), as load_volume_box_counted gives them: read into the
    // returned storage directly, so a box costs its own bytes and nothing more. `pages`: a
    // stored payload's runs less than a page apart are read as one (read_payload_box).
    VolumeFile read(const VoxelBox &box, BoxReadStats *stats = nullptr, bool pages = false,
                    void (*progress)(double, void *) = nullptr, void *user = nullptr) const;

    // Decodes the whole compressed payload once, in order, handing its bytes (file byte order)
    // to `sink`, with the whole read's end checks; notes what follows the payload, as a box read
    // holding its last byte would.
    void decode_all(const PayloadSink &sink, BoxReadStats *stats);
    // From now on boxes come from `path`: a stored file holding exactly the decoded payload.
    void read_from_copy(const std::string &path);

    // Payload bytes as read (file byte order) to host-order voxels of info().type, in place.
    void to_host_order(unsigned char *bytes, uint64_t n) const;

   private:
    VolumeFile info_;
    std::vector<std::string> box_notes_;  // what every box read notes (the header's notes)
    PayloadRegion region_;
    bool has_header_ = false;
    uint64_t header_bytes_ = 0;
    VolumeHeader header_;  // has_header_: the samples as the file stores them
    uint64_t max_voxels_;  // --max-voxels: the cap on what one box read holds
};

}  // namespace hso_tools
