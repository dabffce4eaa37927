#include "format_fixtures.h"

#include <dirent.h>
#include <unistd.h>
#include <zlib.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace hso_test {

TempDir::TempDir() {
    const char *base = std::getenv("TMPDIR");
    std::string templ = std::string(base && *base ? base : "/tmp") + "/hso-formats-XXXXXX";
    if (!mkdtemp(&templ[0])) throw std::runtime_error("mkdtemp failed");
    dir_ = templ;
}

TempDir::~TempDir() {
    if (DIR *d = opendir(dir_.c_str())) {
        while (const dirent *e = readdir(d))
            if (std::strcmp(e->d_name, ".") && std::strcmp(e->d_name, "..")) std::remove(path(e->d_name).c_str());
        closedir(d);
    }
    rmdir(dir_.c_str());
}

void write_file(const std::string &path, const Bytes &bytes) {
    std::FILE *f = std::fopen(path.c_str(), "wb");
    if (!f) throw std::runtime_error("cannot write " + path);
    const size_t n = bytes.empty() ? 0 : std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
    if (n != bytes.size()) throw std::runtime_error("short write " + path);
}

void write_text(const std::string &path, const std::string &text) { write_file(path, text_bytes(text)); }

Bytes text_bytes(const std::string &text) { return Bytes(text.begin(), text.end()); }

Bytes concat(const Bytes &a, const Bytes &b) {
    Bytes out = a;
    out.insert(out.end(), b.begin(), b.end());
    return out;
}

static Bytes deflate_with(const Bytes &raw, int window_bits) {
    z_stream z{};
    if (deflateInit2(&z, 9, Z_DEFLATED, window_bits, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw std::runtime_error("zlib");
    Bytes out(deflateBound(&z, uLong(raw.size())) + 64);
    z.next_in = const_cast<unsigned char *>(raw.data());
    z.avail_in = uInt(raw.size());
    z.next_out = out.data();
    z.avail_out = uInt(out.size());
    const int rc = deflate(&z, Z_FINISH);
    out.resize(z.total_out);
    deflateEnd(&z);
    if (rc != Z_STREAM_END) throw std::runtime_error("deflate did not finish");
    return out;
}

Bytes gzip_bytes(const Bytes &raw) { return deflate_with(raw, 15 + 16); }
Bytes zlib_bytes(const Bytes &raw) { return deflate_with(raw, 15); }

Bytes ramp_u8(uint32_t nx, uint32_t ny, uint32_t nz) {
    Bytes b;
    for (uint32_t z = 0; z < nz; ++z)
        for (uint32_t y = 0; y < ny; ++y)
            for (uint32_t x = 0; x < nx; ++x) b.push_back(uint8_t(x + 3 * y + 7 * z));
    return b;
}

Bytes u16_samples(const std::vector<uint16_t> &values, bool big_endian) {
    Bytes b;
    for (uint16_t v : values) {
        const uint8_t hi = uint8_t(v >> 8), lo = uint8_t(v & 0xff);
        b.push_back(big_endian ? hi : lo);
        b.push_back(big_endian ? lo : hi);
    }
    return b;
}

template <class T>
static void put(Bytes &b, size_t offset, T value, bool big_endian) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof value);
    for (size_t i = 0; i < sizeof(T); ++i) b[offset + i] = raw[big_endian ? sizeof(T) - 1 - i : i];
}

Bytes nifti_header(const NiftiFields &f) {
    Bytes h(352, 0);
    const bool be = f.big_endian;
    put<int32_t>(h, 0, f.sizeof_hdr, be);
    const int16_t dim[8] = {f.rank, f.dims[0], f.dims[1], f.dims[2], f.dim4, 1, 1, 1};
    for (int i = 0; i < 8; ++i) put<int16_t>(h, 40 + 2 * size_t(i), dim[i], be);
    put<int16_t>(h, 70, f.datatype, be);
    put<int16_t>(h, 72, f.bitpix, be);
    const float pixdim[8] = {f.qfac, f.pixdim[0], f.pixdim[1], f.pixdim[2], 1, 1, 1, 1};
    for (int i = 0; i < 8; ++i) put<float>(h, 76 + 4 * size_t(i), pixdim[i], be);
    put<float>(h, 108, f.vox_offset, be);
    put<float>(h, 112, f.slope, be);
    put<float>(h, 116, f.intercept, be);
    put<int16_t>(h, 252, f.qform_code, be);
    put<int16_t>(h, 254, f.sform_code, be);
    for (int i = 0; i < 3; ++i) put<float>(h, 256 + 4 * size_t(i), f.quatern[i], be);
    for (int i = 0; i < 3; ++i) put<float>(h, 268 + 4 * size_t(i), f.qoffset[i], be);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) put<float>(h, 280 + 16 * size_t(r) + 4 * size_t(c), f.srow[r][c], be);
    std::memcpy(&h[344], f.magic, std::strlen(f.magic) < 4 ? std::strlen(f.magic) + 1 : 4);
    return h;
}

}  // namespace hso_test
