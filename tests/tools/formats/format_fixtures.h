// Builders for small volume files in a per-test temporary directory: raw bytes, gzip, and the
// NRRD, MetaImage and NIfTI-1 headers the format tests need (well-formed and deliberately not).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hso_test {

using Bytes = std::vector<unsigned char>;

// A fresh directory under $TMPDIR (or /tmp), removed with its files on destruction.
class TempDir {
   public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir &) = delete;
    TempDir &operator=(const TempDir &) = delete;
    std::string path(const std::string &name) const { return dir_ + "/" + name; }
    const std::string &dir() const { return dir_; }

   private:
    std::string dir_;
};

void write_file(const std::string &path, const Bytes &bytes);
void write_text(const std::string &path, const std::string &text);
Bytes text_bytes(const std::string &text);
Bytes concat(const Bytes &a, const Bytes &b);
Bytes gzip_bytes(const Bytes &raw);   // gzip wrapper
Bytes zlib_bytes(const Bytes &raw);   // zlib wrapper (MetaImage CompressedData)

// x + 3y + 7z (mod 256) in a 5x4x3 volume: small, asymmetric, every byte different nearby.
Bytes ramp_u8(uint32_t nx = 5, uint32_t ny = 4, uint32_t nz = 3);
// value(i) as 16-bit samples in the given byte order.
Bytes u16_samples(const std::vector<uint16_t> &values, bool big_endian);

// A NIfTI-1 header (348 bytes + 4 extension bytes, so vox_offset 352) for a 3D volume.
struct NiftiFields {
    int16_t dims[3] = {5, 4, 3};
    int16_t rank = 3;
    int16_t dim4 = 1;
    int16_t datatype = 2;  // uint8
    int16_t bitpix = 8;
    float pixdim[3] = {1, 1, 1};
    float vox_offset = 352;
    float slope = 0, intercept = 0;
    int16_t qform_code = 0, sform_code = 0;
    float quatern[3] = {0, 0, 0};           // b, c, d
    float qfac = 1;                         // pixdim[0]
    float qoffset[3] = {0, 0, 0};
    float srow[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
    const char *magic = "n+1";
    int32_t sizeof_hdr = 348;
    bool big_endian = false;
};
Bytes nifti_header(const NiftiFields &f);

}  // namespace hso_test
