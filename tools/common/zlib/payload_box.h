// Reading the voxels of one box of a payload (payload_reader.h) without the rest: a stored
// payload by seeking to each of the box's x-runs (runs that touch in the file are read as one),
// a compressed one by decoding from the start (deflate cannot seek), keeping the bytes that
// fall in the box and stopping after its last byte. Memory is the box plus fixed buffers.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "common/core/volume.h"
#include "common/zlib/payload_reader.h"

namespace hso_tools {

// The x-runs of `box` in a payload of `dims` samples of `sample_bytes` each: run `i` (y fastest,
// then z) starts at payload byte first_byte(i) and is row_bytes long.
struct BoxRuns {
    uint64_t row_bytes = 0, count = 0;
    uint64_t first_byte(uint64_t i) const;
    uint64_t end_byte() const { return count ? first_byte(count - 1) + row_bytes : 0; }
    uint64_t dims[3] = {0, 0, 0}, first[3] = {0, 0, 0}, size[3] = {0, 0, 0}, sample = 0;
};
BoxRuns box_runs(const uint32_t dims[3], uint64_t sample_bytes, const VoxelBox &box);

// Reads the box's samples into `out` (the box's bytes: box voxels times sample_bytes), in file
// byte order and the payload's x-fastest order. The whole payload (dims) must fit the file as
// read_payload requires; the box must lie inside dims. A stored payload is read run by run, or,
// with `pages`, in spans over runs less than a page apart (the bytes between them read and
// dropped: stats->gap_bytes), far fewer reads for a box of short rows. `tail` (may be null) is
// what read_payload reports after the voxels: for a compressed payload only when the box holds
// the payload's last byte, since only then is the stream decoded that far; the `exact` end
// check is likewise made then. `stats` (may be null) gets what was read.
void read_payload_box(const PayloadRegion &region, const uint32_t dims[3], uint64_t sample_bytes, const VoxelBox &box,
                      unsigned char *out, bool pages, void (*progress)(double, void *), void *user, PayloadTail *tail,
                      BoxReadStats *stats);

// Payload bytes [first, first + n) as they are decoded, in order.
using PayloadSink = std::function<void(uint64_t first, const unsigned char *bytes, size_t n)>;
// Decodes the payload bytes [0, end) of a compressed region whose payload is `total` bytes,
// handing them to `sink` in pieces of at most 64 KiB. With end == total it makes the whole
// read's end checks (`exact`: nothing may follow; otherwise `tail` says whether something does).
// Throws ToolError for damaged or short data. `stats` gets the bytes decoded and read.
void inflate_payload(const PayloadRegion &region, uint64_t total, uint64_t end, const PayloadSink &sink,
                     void (*progress)(double, void *), void *user, PayloadTail *tail, BoxReadStats *stats);

}  // namespace hso_tools
