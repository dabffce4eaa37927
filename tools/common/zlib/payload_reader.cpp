#include "common/zlib/payload_reader.h"

#include <zlib.h>

#include <cstdio>
#include <cstring>

#include "common/core/regular_file.h"
#include "common/core/tool_error.h"
#include "common/zlib/payload_detail.h"

namespace hso_tools {

// Decoded data is appended in pieces of this size, so a lying header costs at most one piece.
static constexpr uint64_t kGrowBytes = uint64_t(32) << 20;

Inflater::Inflater(const std::string &path) {
    if (inflateInit2(&z, 15 + 32) != Z_OK) throw ToolError(path + ": cannot start zlib");  // 32: gzip or zlib header
}

void seek_to(const RegularFile &f, const std::string &path, uint64_t offset) {
    if (fseeko(f.file.get(), off_t(offset), SEEK_SET) != 0)
        throw ToolError(path + ": cannot seek to byte " + std::to_string(offset));
}

std::string count_text(uint64_t n) { return std::to_string(n) + (n == 1 ? " byte" : " bytes"); }

uint64_t stored_payload_start(const PayloadRegion &r, uint64_t size, uint64_t bytes, PayloadTail *tail) {
    const uint64_t need = r.offset + r.skip;
    if (need > size || size - need < bytes)
        throw ToolError(r.path + ": holds " + count_text(size > need ? size - need : 0) +
                        " of voxel data after its header, but the header needs " + count_text(bytes) +
                        " (truncated file, or wrong sizes/type in the header)");
    if (r.exact && size - need != bytes)
        throw ToolError(r.path + ": holds more than the " + count_text(bytes) + " of voxel data its header needs");
    *tail = PayloadTail{};
    if (!r.from_end && size - need > bytes) *tail = PayloadTail{true, size - need - bytes};
    return r.from_end ? size - bytes : need;
}

void check_deflated_claim(const PayloadRegion &r, uint64_t size, uint64_t bytes) {
    if (r.offset > size) throw ToolError(r.path + ": the compressed data would start past the end of the file");
    const uint64_t compressed = size - r.offset;
    const uint64_t wanted = bytes + r.skip;
    if (wanted < bytes || wanted / kMaxDeflateRatio > compressed)
        throw ToolError(r.path + ": the header claims " + count_text(wanted) + " of voxel data, but " +
                        count_text(compressed) + " of compressed data cannot hold that much (wrong sizes in the header?)");
}

namespace {

void grow(std::vector<unsigned char> *out, uint64_t target) {
    const uint64_t next = out->size() + kGrowBytes < target ? out->size() + kGrowBytes : target;
    out->resize(size_t(next));
}

std::vector<unsigned char> read_stored(const PayloadRegion &r, uint64_t bytes, void (*progress)(double, void *),
                                       void *user, PayloadTail *tail) {
    const RegularFile in = open_regular_file(r.path);
    const uint64_t start = stored_payload_start(r, in.size, bytes, tail);
    check_volume_bytes(r.path, bytes);  // a file that does hold that much: a sparse one, say
    seek_to(in, r.path, start);
    std::FILE *f = in.file.get();
    std::vector<unsigned char> out(static_cast<size_t>(bytes));
    uint64_t got = 0;
    while (got < bytes) {
        const size_t chunk = size_t(bytes - got < kGrowBytes ? bytes - got : kGrowBytes);
        const size_t n = std::fread(out.data() + got, 1, chunk, f);
        if (n == 0) throw ToolError(r.path + ": read error after " + count_text(got) + " of voxel data");
        got += n;
        if (progress) progress(double(got) / double(bytes), user);
    }
    return out;
}

}  // namespace

bool next_member(std::FILE *f, z_stream *z, std::vector<unsigned char> &in) {
    if (z->avail_in < 2) {  // keep what is left and top the buffer up
        std::memmove(in.data(), z->next_in, z->avail_in);
        const size_t n = std::fread(in.data() + z->avail_in, 1, in.size() - z->avail_in, f);
        z->next_in = in.data();
        z->avail_in += uInt(n);
    }
    return z->avail_in >= 2 && z->next_in[0] == 0x1f && z->next_in[1] == 0x8b;
}

// The voxels are all the data: the stream must end right after them, with nothing behind it.
void check_ends_here(const std::string &path, uint64_t bytes, std::FILE *f, z_stream *z,
                     std::vector<unsigned char> &in, bool ended) {
    unsigned char extra[64];
    while (!ended) {
        if (z->avail_in == 0) {
            const size_t n = std::fread(in.data(), 1, in.size(), f);
            if (n == 0) throw ToolError(path + ": the compressed data is truncated (its stream does not end)");
            z->next_in = in.data();
            z->avail_in = uInt(n);
        }
        z->next_out = extra;
        z->avail_out = sizeof extra;
        const int rc = inflate(z, Z_NO_FLUSH);
        if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT || rc == Z_MEM_ERROR)
            throw ToolError(path + ": corrupt compressed data (" + (z->msg ? z->msg : "zlib error") + ")");
        if (z->avail_out != sizeof extra)
            throw ToolError(path + ": holds more than the " + count_text(bytes) +
                            " of voxel data that are needed (wrong dims, type or sizes?)");
        if (rc == Z_STREAM_END) {
            if (!next_member(f, z, in)) ended = true;
            else if (inflateReset(z) != Z_OK) throw ToolError(path + ": cannot restart zlib");
        }
    }
    if (z->avail_in > 0 || std::fread(extra, 1, 1, f) > 0)
        throw ToolError(path + ": has trailing bytes after the end of its compressed data (damaged or appended file)");
}

// After the voxels of a stream that is not required to end there: whether anything follows
// (more decoded data, or bytes after the stream's end).
bool more_follows(std::FILE *f, z_stream *z, std::vector<unsigned char> &in, bool ended) {
    unsigned char extra[64];
    while (!ended) {
        if (z->avail_in == 0) {
            const size_t n = std::fread(in.data(), 1, in.size(), f);
            if (n == 0) return false;  // the stream stops short of its end marker: nothing more
            z->next_in = in.data();
            z->avail_in = uInt(n);
        }
        z->next_out = extra;
        z->avail_out = sizeof extra;
        const int rc = inflate(z, Z_NO_FLUSH);
        if (z->avail_out != sizeof extra) return true;
        if (rc != Z_OK) ended = true;  // the end, or damage past the voxels: either way no more voxels
    }
    return z->avail_in > 0 || std::fread(extra, 1, 1, f) > 0;
}

namespace {

std::vector<unsigned char> read_deflated(const PayloadRegion &r, uint64_t bytes, void (*progress)(double, void *),
                                         void *user, PayloadTail *tail) {
    const RegularFile file = open_regular_file(r.path);
    check_deflated_claim(r, file.size, bytes);
    const uint64_t wanted = bytes + r.skip;
    check_volume_bytes(r.path, bytes);
    seek_to(file, r.path, r.offset);
    std::FILE *f = file.file.get();
    Inflater inflater(r.path);
    z_stream &z = inflater.z;
    std::vector<unsigned char> in(1 << 18), discard(1 << 16), out;
    out.reserve(size_t(bytes < kGrowBytes ? bytes : kGrowBytes));
    uint64_t skipped = 0, got = 0;
    bool ended = false;
    while (got < bytes && !ended) {
        if (z.avail_in == 0) {
            const size_t n = std::fread(in.data(), 1, in.size(), f);
            if (n == 0) break;  // input exhausted before the stream ended: truncated
            z.next_in = in.data();
            z.avail_in = uInt(n);
        }
        if (skipped < r.skip) {
            const uint64_t left = r.skip - skipped;
            z.next_out = discard.data();
            z.avail_out = uInt(left < discard.size() ? left : discard.size());
        } else {
            if (out.size() == got) grow(&out, bytes);
            z.next_out = out.data() + got;
            z.avail_out = uInt(out.size() - got);
        }
        const uInt before = z.avail_out;
        const int rc = inflate(&z, Z_NO_FLUSH);
        if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT || rc == Z_MEM_ERROR)
            throw ToolError(r.path + ": corrupt compressed data (" + (z.msg ? z.msg : "zlib error") + ")");
        const uInt produced = before - z.avail_out;
        if (skipped < r.skip) skipped += produced;
        else got += produced;
        if (rc == Z_STREAM_END) {
            // A gzip file may hold several members back to back (cat a.gz b.gz): go on into the
            // next one; anything else ends the data.
            if (!next_member(f, &z, in)) ended = true;
            else if (inflateReset(&z) != Z_OK) throw ToolError(r.path + ": cannot restart zlib");
        }
        if (progress && produced) progress(double(got) / double(bytes), user);
    }
    if (got < bytes)
        throw ToolError(r.path + ": the compressed data decodes to " + count_text(skipped + got) +
                        ", but " + count_text(wanted) + " are needed (truncated, or wrong sizes/type)");
    if (r.exact) check_ends_here(r.path, bytes, f, &z, in, ended);
    else tail->more = more_follows(f, &z, in, ended);
    return out;
}

}  // namespace

void check_payload_claim(const PayloadRegion &r, uint64_t bytes) {
    const uint64_t size = open_regular_file(r.path).size;
    PayloadTail ignored;
    if (r.compression == Compression::None) stored_payload_start(r, size, bytes, &ignored);
    else check_deflated_claim(r, size, bytes);
}

bool starts_with_gzip_magic(const std::string &path) {
    try {
        const RegularFile in = open_regular_file(path);
        unsigned char b[2] = {0, 0};
        return std::fread(b, 1, 2, in.file.get()) == 2 && b[0] == 0x1f && b[1] == 0x8b;
    } catch (const ToolError &) {
        return false;  // the reader that opens it next says why
    }
}

std::vector<unsigned char> read_payload(const PayloadRegion &region, uint64_t bytes,
                                        void (*progress)(double, void *), void *user, PayloadTail *tail) {
    PayloadTail ignored;
    if (!tail) tail = &ignored;
    *tail = PayloadTail{};
    if (region.compression == Compression::None) return read_stored(region, bytes, progress, user, tail);
    if (region.from_end) throw ToolError(region.path + ": compressed data cannot be located from the end of the file");
    return read_deflated(region, bytes, progress, user, tail);
}

}  // namespace hso_tools
