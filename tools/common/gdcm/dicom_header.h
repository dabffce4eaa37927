// The DICOM reader's header side (dicom_reader.cpp holds the series side): what one file says
// about its image, its slices' positions, orientation and rescale, read with GDCM up to the
// pixel data. Internal to the reader.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hso_tools {
namespace dicom {

// One slice: a single-frame file, or one frame of a multi-frame file.
struct Slice {
    size_t object = 0;  // index into the series' objects
    uint32_t frame = 0;
    double position[3] = {0, 0, 0};
    double cosines[6] = {1, 0, 0, 0, 1, 0};
    double slope = 1, intercept = 0;
    double along = 0;  // position projected on the slice normal
};

// What a file's header says (pixel data not read).
struct Object {
    std::string file;
    std::string series_uid, modality, description, photometric, transfer_syntax;
    long series_number = 0;
    bool image = false;  // has Rows and Columns: an image, not SR, RTSTRUCT, DICOMDIR...
    uint32_t rows = 0, columns = 0, frames = 1;  // one slice's size; frames: slices in the file
    // A Siemens MOSAIC: its slices are tiles of one stored image, mosaic_grid x mosaic_grid tiles
    // of rows x columns, slice k at tile (k % grid, k / grid); frames = the tiles in use. 0: not one.
    uint32_t mosaic_grid = 0;
    unsigned bits_allocated = 0, bits_stored = 0, high_bit = 0, pixel_representation = 0, samples = 1;
    double pixel_spacing[2] = {0, 0};  // [row spacing (y), column spacing (x)], 0 when absent
    uint64_t pixel_offset = 0;         // where the pixel data's value begins (0: unknown)
    bool encapsulated = false;         // compressed pixel data (fragments), else native samples
    bool deflated = false;             // the whole data set deflated (no file offsets)
    std::vector<Slice> slices;

    // The stored image (a mosaic: the whole tiled image, one frame) in samples.
    uint64_t stored_samples() const {
        return mosaic_grid ? uint64_t(rows) * columns * mosaic_grid * mosaic_grid : uint64_t(rows) * columns * frames;
    }
};

// Reads a file's header (not its pixels); returns false if GDCM cannot parse it at all, throws
// ToolError for a damaged file meta group or a malformed value it needs.
bool read_header(const std::string &file, Object *o);

// Text for listings and messages: a description may hold any bytes.
std::string printable(const std::string &s);
std::string number_text(double v);  // 6 significant digits
std::string exact_text(double v);   // the shortest text that reads back as v (slopes, intercepts)
std::string vec_text(const double *v, int n);

}  // namespace dicom
}  // namespace hso_tools
