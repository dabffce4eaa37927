// The pieces of the payload reader that the box reader (payload_box.h) shares with it: region
// size checks, and what happens at and after the end of a deflate stream. Internal to the
// readers; the rest of the tools use payload_reader.h.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "common/core/regular_file.h"
#include "common/zlib/payload_reader.h"

namespace hso_tools {

void seek_to(const RegularFile &f, const std::string &path, uint64_t offset);
std::string count_text(uint64_t n);  // "1 byte", "7 bytes"

// A stored payload of `bytes` in a file of `size`: throws ToolError when it does not fit (or,
// `exact`, is not all the data) and returns the file offset of its first byte; `tail` gets
// what follows it.
uint64_t stored_payload_start(const PayloadRegion &r, uint64_t size, uint64_t bytes, PayloadTail *tail);
// A compressed payload: throws ToolError when `size` bytes of file cannot hold the claim.
void check_deflated_claim(const PayloadRegion &r, uint64_t size, uint64_t bytes);

// A zlib inflate stream for gzip or zlib-wrapped data (either header), ended with its scope.
struct Inflater {
    z_stream z{};
    explicit Inflater(const std::string &path);
    ~Inflater() { inflateEnd(&z); }
    Inflater(const Inflater &) = delete;  // zlib keeps a pointer back to z
    Inflater &operator=(const Inflater &) = delete;
};

// After a member's end: true (input positioned at it) if the next bytes start another gzip member.
bool next_member(std::FILE *f, z_stream *z, std::vector<unsigned char> &in);
// The voxels (`bytes` of them) are all the data: throws ToolError unless the stream ends right
// after them, with nothing behind it. `ended`: the stream has already ended.
void check_ends_here(const std::string &path, uint64_t bytes, std::FILE *f, z_stream *z,
                     std::vector<unsigned char> &in, bool ended);
// After the voxels of a stream not required to end there: whether anything follows.
bool more_follows(std::FILE *f, z_stream *z, std::vector<unsigned char> &in, bool ended);

}  // namespace hso_tools
