#include "common/zlib/payload_box.h"

#include <unistd.h>
#include <zlib.h>

#include <cerrno>

#include <cstdio>
#include <cstring>

#include "common/core/regular_file.h"
#include "common/core/tool_error.h"
#include "common/zlib/payload_detail.h"

namespace hso_tools {

uint64_t BoxRuns::first_byte(uint64_t i) const {
    const uint64_t y = first[1] + i % size[1], z = first[2] + i / size[1];
    return ((z * dims[1] + y) * dims[0] + first[0]) * sample;
}

BoxRuns box_runs(const uint32_t dims[3], uint64_t sample_bytes, const VoxelBox &box) {
    BoxRuns r;
    for (int a = 0; a < 3; ++a) {
        r.dims[a] = dims[a];
        r.first[a] = box.first[a];
        r.size[a] = box.end[a] - box.first[a];
    }
    r.sample = sample_bytes;
    r.row_bytes = r.size[0] * sample_bytes;
    r.count = r.size[1] * r.size[2];
    return r;
}

namespace {

void report(void (*progress)(double, void *), void *user, uint64_t done, uint64_t total) {
    if (progress) progress(total ? double(done) / double(total) : 1.0, user);
}

void pread_all(int fd, const std::string &path, unsigned char *to, uint64_t n, uint64_t at) {
    for (uint64_t got = 0; got < n;) {
        const ssize_t k = pread(fd, to + got, size_t(n - got), off_t(at + got));
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) throw ToolError(path + ": read error at byte " + std::to_string(at + got));
        got += uint64_t(k);
    }
}

// Whole-page reads: runs less than a page apart are read as one span (at most 4 MiB), the bytes
// between them dropped; the disk reads those pages anyway, and one read(2) per short run costs
// more than the copy (a 1024^3 volume cut in bricks of 516 voxels: 266,256 runs a brick).
constexpr uint64_t kPageGap = 4096, kSpanBytes = uint64_t(4) << 20;

void read_stored_box(const PayloadRegion &r, uint64_t total, const BoxRuns &runs, unsigned char *out, bool pages,
                     void (*progress)(double, void *), void *user, PayloadTail *tail, BoxReadStats *stats) {
    const RegularFile in = open_regular_file(r.path);
    const int fd = fileno(in.file.get());
    const uint64_t start = stored_payload_start(r, in.size, total, tail);
    const uint64_t bytes = runs.count * runs.row_bytes;
    std::vector<unsigned char> span;
    uint64_t done = 0;
    for (uint64_t i = 0; i < runs.count;) {
        // Runs that follow each other in the file (the box spans x, or x and y) are one read;
        // each read is one pread(2) of exactly the runs (no stream buffer reading past them).
        const uint64_t first = runs.first_byte(i), first_run = i;
        uint64_t end = first + runs.row_bytes;
        for (++i; i < runs.count && runs.first_byte(i) == end; ++i) end += runs.row_bytes;
        if (pages && runs.row_bytes < kSpanBytes / 2) {  // and runs a gap of less than a page later
            while (i < runs.count && runs.first_byte(i) - end < kPageGap &&
                   runs.first_byte(i) + runs.row_bytes - first <= kSpanBytes)
                end = runs.first_byte(i++) + runs.row_bytes;
        }
        const uint64_t held = (i - first_run) * runs.row_bytes;
        if (held == end - first) {
            pread_all(fd, r.path, out + done, end - first, start + first);
        } else {
            span.resize(size_t(end - first));
            pread_all(fd, r.path, span.data(), end - first, start + first);
            for (uint64_t k = first_run; k < i; ++k)
                std::memcpy(out + done + (k - first_run) * runs.row_bytes, span.data() + (runs.first_byte(k) - first),
                            size_t(runs.row_bytes));
            stats->gap_bytes += end - first - held;
        }
        done += held;
        stats->stored_bytes += end - first;
        ++stats->stored_reads;
        report(progress, user, done, bytes);
    }
}

// Copies the part of decoded payload bytes [lo, lo + n) that falls in the box's runs into out;
// *run is the first run not yet complete.
void keep_box_bytes(const BoxRuns &runs, const unsigned char *decoded, uint64_t lo, uint64_t n, uint64_t *run,
                    unsigned char *out) {
    const uint64_t hi = lo + n;
    for (; *run < runs.count; ++*run) {
        const uint64_t rs = runs.first_byte(*run), re = rs + runs.row_bytes;
        if (rs >= hi) return;
        const uint64_t a = rs > lo ? rs : lo, b = re < hi ? re : hi;
        if (a < b) std::memcpy(out + *run * runs.row_bytes + (a - rs), decoded + (a - lo), size_t(b - a));
        if (re > hi) return;
    }
}

}  // namespace

void inflate_payload(const PayloadRegion &r, uint64_t total, uint64_t end, const PayloadSink &sink,
                     void (*progress)(double, void *), void *user, PayloadTail *tail, BoxReadStats *stats) {
    const RegularFile file = open_regular_file(r.path);
    check_deflated_claim(r, file.size, total);
    seek_to(file, r.path, r.offset);
    std::FILE *f = file.file.get();
    Inflater inflater(r.path);
    z_stream &z = inflater.z;
    std::vector<unsigned char> in(1 << 18), piece(1 << 16);
    // Decoded stream bytes needed: the skipped ones, then the payload up to `end`. Output is
    // asked for no further, so decoding stops right there.
    const uint64_t stop = r.skip + end;
    uint64_t decoded = 0;
    bool ended = false, input_done = false;
    while (decoded < stop && !ended) {
        if (z.avail_in == 0 && !input_done) {
            const size_t n = std::fread(in.data(), 1, in.size(), f);
            input_done = n == 0;
            z.next_in = in.data();
            z.avail_in = uInt(n);
        }
        z.next_out = piece.data();
        z.avail_out = uInt(stop - decoded < piece.size() ? stop - decoded : piece.size());
        const uInt before = z.avail_out;
        const int rc = inflate(&z, Z_NO_FLUSH);
        if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT || rc == Z_MEM_ERROR)
            throw ToolError(r.path + ": corrupt compressed data (" + (z.msg ? z.msg : "zlib error") + ")");
        const uint64_t produced = before - z.avail_out;
        // Output zlib still holds needs no input, so the input running out ends only a stall.
        if (produced == 0 && rc != Z_STREAM_END && input_done) break;
        if (decoded + produced > r.skip) {
            const uint64_t from = decoded > r.skip ? decoded : r.skip;
            sink(from - r.skip, piece.data() + (from - decoded), size_t(decoded + produced - from));
        }
        decoded += produced;
        stats->decoded_bytes += produced;
        if (rc == Z_STREAM_END) {  // several gzip members back to back, as read_payload allows
            if (!next_member(f, &z, in)) ended = true;
            else if (inflateReset(&z) != Z_OK) throw ToolError(r.path + ": cannot restart zlib");
        }
        if (produced) report(progress, user, decoded, stop);
    }
    if (decoded < stop)
        throw ToolError(r.path + ": the compressed data decodes to " + count_text(decoded) + ", but the box needs " +
                        count_text(stop) + " of it (truncated, or wrong sizes/type)");
    // The read that ends where the payload ends makes the whole read's end checks.
    if (end == total) {
        if (r.exact) check_ends_here(r.path, total, f, &z, in, ended);
        else tail->more = more_follows(f, &z, in, ended);
    }
    const off_t at = ftello(f);
    stats->compressed_bytes = at > 0 ? uint64_t(at) - r.offset : 0;
}

void read_payload_box(const PayloadRegion &region, const uint32_t dims[3], uint64_t sample_bytes, const VoxelBox &box,
                      unsigned char *out, bool pages, void (*progress)(double, void *), void *user, PayloadTail *tail,
                      BoxReadStats *stats) {
    PayloadTail ignored_tail;
    BoxReadStats ignored_stats;
    if (!tail) tail = &ignored_tail;
    if (!stats) stats = &ignored_stats;
    *tail = PayloadTail{};
    *stats = BoxReadStats{};
    const BoxRuns runs = box_runs(dims, sample_bytes, box);
    const uint64_t total = uint64_t(dims[0]) * dims[1] * dims[2] * sample_bytes;
    if (region.compression == Compression::None)
        return read_stored_box(region, total, runs, out, pages, progress, user, tail, stats);
    if (region.from_end) throw ToolError(region.path + ": compressed data cannot be located from the end of the file");
    uint64_t run = 0;
    inflate_payload(region, total, runs.end_byte(),
                    [&](uint64_t first, const unsigned char *data, size_t n) { keep_box_bytes(runs, data, first, n, &run, out); },
                    progress, user, tail, stats);
}

}  // namespace hso_tools
