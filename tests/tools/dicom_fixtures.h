// The DICOM tests' fixtures (dicom_read_test.cpp, dicom_refusals_test.cpp, dicom_tools_test.cpp):
// series written with GDCM's data-set writer, tag by tag, so every header field is exactly what
// the case needs, and the reader's answers on them: the volume, its voxels checked, or the
// message it refused them with.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "common/zlib/volume_file.h"
#include "formats/format_fixtures.h"

namespace dicom_fixtures {

constexpr int kCols = 16, kRows = 8;  // x, y

// One DICOM file's fields; empty strings are left out of the file.
struct Spec {
    std::string sop_class = "1.2.840.10008.5.1.4.1.1.2";  // CT Image Storage
    std::string sop_instance = "1.2.826.0.1.3680043.9.7777.1";
    std::string modality = "CT", description = "test series";
    std::string series_uid = "1.2.826.0.1.3680043.9.7777.100", series_number = "1";
    std::string instance = "1";
    std::string position = "0\\0\\0", orientation = "1\\0\\0\\0\\1\\0";
    std::string pixel_spacing = "0.5\\0.25";
    std::string slope = "1", intercept = "-1024";
    std::string photometric = "MONOCHROME2", frames;
    bool image = true;
    uint16_t rows = kRows, cols = kCols, samples = 1;
    uint16_t bits_allocated = 16, bits_stored = 16, pixel_representation = 1;
    std::vector<unsigned char> pixels;  // little-endian samples
    // Enhanced multi-frame: per-frame positions, shared orientation, spacing and rescale.
    std::vector<std::string> frame_positions;
    // Siemens MOSAIC: ImageType, the slice count in (0019,100A) (0: not written), a CSA image
    // header (0029,1010) of (name, value) elements, SpacingBetweenSlices.
    std::string image_type, spacing_between;
    uint16_t mosaic_count = 0;
    std::vector<std::pair<std::string, std::string>> csa;
};

// Writes one DICOM file (explicit VR little endian) with s's fields; a failed write fails the case.
void write_dicom(const std::string &path, const Spec &s);

// The stored CT value of voxel (x, y, z): distinct, negative and positive, int16.
int16_t ct_stored(int x, int y, int z);
// The values as 16-bit little-endian samples (Spec::pixels).
std::vector<unsigned char> samples16(const std::vector<int> &values);
// Slice z's ct_stored() values as samples, rows x cols.
std::vector<unsigned char> ct_plane(int z, int rows = kRows, int cols = kCols);

constexpr int kSlices = 6;
constexpr double kGap = 2.5;

// Slice z of the CT series: coronal (rows run towards -z, so the normal is +y), positions
// 2.5 mm apart along y starting at y = -40.
Spec ct_slice(int z);

// The CT series written in shuffled order: file names and InstanceNumbers both disagree with
// the positions, so only sorting by position gives z.
void write_ct_series(const hso_test::TempDir &dir, const std::string &sub = "", void (*edit)(int z, Spec *) = nullptr);

// Checks the CT series as write_ct_series() wrote it: int16 HU, dims, spacing, every voxel.
void check_ct(const hso_tools::VolumeFile &v);

// The reader's notes, one a line.
std::string joined(const std::vector<std::string> &notes);

// Reads path with DICOM and slice stacks enabled; series is --series.
hso_tools::VolumeFile load(const std::string &path, const std::string &series = "");
// load()'s ToolError message, or "(no error)".
std::string load_error(const std::string &path, const std::string &series = "");

// A four-slice axial series (positions 2 apart along z), each slice changed by `edit` (slice z)
// before it is written into dir as s<z>.dcm.
void write_axial_series(const hso_test::TempDir &dir, const std::function<void(int z, Spec *)> &edit);
// write_axial_series() with one field changed by `edit`: load_error() on it.
std::string refusal(void (*edit)(int z, Spec *));

// A second series of two axial slices 1 apart (series number 2), beside another: the files
// <path_prefix><z>.dcm.
void write_second_series(const std::string &path_prefix, const std::string &series_uid, const std::string &sop_prefix,
                         const std::string &description = Spec{}.description);

bool contains(const std::string &haystack, const std::string &needle);

}  // namespace dicom_fixtures
