// Opening an image for reading with the size its header claims checked before anything is
// allocated for it. A header is a few bytes that can claim anything (a 74-byte PNG can claim
// 65535 x 65535 pixels): the claim is checked against a memory cap and against what the file's
// size can hold, so a lying file costs at most a small multiple of its own size. The limits are
// in docs/FORMATS.md ("Image files").
#pragma once

#include <OpenImageIO/imageio.h>

#include <cstdint>
#include <memory>
#include <string>

namespace hso_tools {

// The most sample values (width x height x channels) an image read as floats may claim: the
// largest image hso-render writes, 16384 x 16384 RGBA (4 GiB as floats).
constexpr uint64_t kMaxImageValues = uint64_t(16384) * 16384 * 4;

// The most bytes of samples, at the file's own sample type, that a file of file_bytes may claim
// in the named OpenImageIO format: PNG's only compression is deflate, which expands at most
// 1032 : 1; other formats get 65536 : 1, above their lossless codecs' expansion (deflate, LZW,
// PackBits, zstd's run-length blocks at about 32768 : 1).
uint64_t max_claimable_bytes(const std::string &format_name, uint64_t file_bytes);

// Opens path for reading (a regular file only: a FIFO or device could block or never end) and
// checks the claimed size of its first subimage: at least 1 x 1 with 1 channel, flat (no depth,
// not deep), at most kMaxImageValues values and max_claimable_bytes. Throws ToolError naming
// path and the claim otherwise.
std::unique_ptr<OIIO::ImageInput> open_image_checked(const std::string &path);

}  // namespace hso_tools
