// Reading a volume's voxel bytes from a region of a file, stored as they are or deflate-
// compressed (gzip or zlib wrapper, as NRRD, MetaImage and .nii.gz use). Sizes come from
// headers, and headers can lie, so the reader checks each claim against the file before it
// allocates: a raw payload must fit in the file, a compressed one must be reachable at
// deflate's best ratio, and the buffer grows only as decoded data actually arrives.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hso_tools {

enum class Compression { None, Deflate };

struct PayloadRegion {
    std::string path;
    uint64_t offset = 0;        // file bytes before the payload (before decompression)
    Compression compression = Compression::None;
    uint64_t skip = 0;          // decoded bytes to drop before the voxels (after decompression)
    bool from_end = false;      // uncompressed only: the voxels are the file's last bytes
    bool exact = false;         // the voxels must be all the data: refuse more, or trailing bytes
};

// Deflate never compresses better than about 1032:1; a claim beyond that is a lie.
constexpr uint64_t kMaxDeflateRatio = 1032;

// What follows the voxels of a region that is not `exact`: header formats allow it, but it
// usually means the header's sizes or type are wrong, so the readers report it.
struct PayloadTail {
    bool more = false;     // the file holds data after the voxels
    uint64_t bytes = 0;    // how much, for a stored payload (a compressed one is not decoded further)
};

// Exactly `bytes` payload bytes. Throws ToolError naming the file for a missing, unreadable,
// short, corrupt or implausible payload, for a path that is not a regular file, and for more
// bytes than a volume may take (check_volume_bytes, regular_file.h). `progress` and `tail` may be null.
std::vector<unsigned char> read_payload(const PayloadRegion &region, uint64_t bytes,
                                        void (*progress)(double, void *) = nullptr,
                                        void *user = nullptr, PayloadTail *tail = nullptr);

// Throws the ToolError read_payload would for a payload of `bytes` the file cannot hold (stored:
// not in the file; compressed: beyond deflate's ratio), without reading it.
void check_payload_claim(const PayloadRegion &region, uint64_t bytes);

// True if the file's first two bytes are the gzip magic number (false if it cannot be read).
// Only for names that say nothing: an explicit name (.raw, .gz, .nii) is never overridden.
bool starts_with_gzip_magic(const std::string &path);

}  // namespace hso_tools
