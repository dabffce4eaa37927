#include "common/gdcm/dicom_reader.h"

#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmSequenceOfFragments.h>
#include <gdcmTrace.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>

#include "common/core/dicom_child.h"
#include "common/core/directory_tree.h"
#include "common/core/header_text.h"
#include "common/core/regular_file.h"
#include "common/core/tool_error.h"
#include "common/gdcm/dicom_header.h"
#include "common/zlib/payload_reader.h"
#include "common/zlib/volume_formats.h"

namespace hso_tools {

namespace {

using dicom::Object;
using dicom::Slice;
using dicom::exact_text;
using dicom::number_text;
using dicom::printable;
using dicom::vec_text;

const gdcm::Tag kPixelData(0x7fe0, 0x0010);

// Positions and cosines are DS text (at most 16 characters), so equal-looking values differ in
// their last digits: these tolerances absorb that and nothing a scanner does on purpose.
constexpr double kCosineTolerance = 1e-4;   // direction cosines of two slices "equal"
constexpr double kSpacingTolerance = 0.01;  // a gap may differ from the median by 1%
constexpr double kMissingFactor = 1.5;      // a gap above 1.5 x the median is a missing slice
constexpr double kDuplicateMm = 1e-3;       // two slices closer than 1 micrometre coincide
constexpr double kTiltTolerance = 0.01;     // sideways drift up to 1% of the distance (0.57 deg)

// Every regular file under a directory, its subdirectories too (a study folder holds a folder
// per series), in path order; notes what is skipped.
std::vector<std::string> directory_files(const std::string &dir, std::vector<std::string> *notes) {
    std::vector<std::string> files;
    std::string example;
    const size_t skipped = walk_directory(dir, [&](const std::string &f) {
        files.push_back(f);
        return true;
    }, &example);
    if (skipped)
        notes->push_back(std::to_string(skipped) + " entr" + (skipped == 1 ? "y" : "ies") + " under " + dir +
                         " that are neither files nor folders searched ignored, e.g. " + example);
    return files;
}

struct Series {
    std::string uid, modality, description;
    long number = 0;
    std::vector<size_t> objects;  // into the object list
    size_t slice_count = 0;
};

// One line of the series list: number, UID, modality, description, size, and the folder (below
// the directory given) its first file is in.
std::string series_line(size_t n, const Series &s, const std::vector<Object> &objects, const std::string &top) {
    const Object &o = objects[s.objects[0]];
    std::string folder = o.file.substr(0, o.file.find_last_of('/') + 1);
    const std::string prefix = top.back() == '/' ? top : top + "/";
    folder = folder.compare(0, prefix.size(), prefix) == 0 ? folder.substr(prefix.size()) : folder;
    return "  " + std::to_string(n) + ": " + (s.uid.empty() ? "(no SeriesInstanceUID)" : s.uid) + "  " +
           (s.modality.empty() ? "?" : s.modality) + "  '" + s.description + "'  " + std::to_string(s.slice_count) +
           " slice" + (s.slice_count == 1 ? "" : "s") + "  " + std::to_string(o.columns) + "x" +
           std::to_string(o.rows) + (folder.empty() ? "" : "  in " + folder);
}

// The one series to read: the only one, or the one --series names.
const Series &choose_series(const std::string &path, const std::vector<Series> &all, const std::string &wanted,
                            const std::vector<Object> &objects) {
    std::string list;
    for (size_t i = 0; i < all.size(); ++i) list += "\n" + series_line(i + 1, all[i], objects, path);
    if (wanted.empty()) {
        if (all.size() == 1) return all[0];
        throw ToolError(path + ": " + std::to_string(all.size()) +
                        " DICOM series; pick one with --series N or --series UID:" + list);
    }
    for (const Series &s : all)
        if (s.uid == wanted) return s;
    char *end = nullptr;
    const long n = std::strtol(wanted.c_str(), &end, 10);
    if (*end == '\0' && n >= 1 && size_t(n) <= all.size()) return all[size_t(n) - 1];
    throw ToolError(path + ": no series '" + wanted + "' (give its number or its SeriesInstanceUID):" + list);
}

std::string describe(const Object &o) {
    return std::to_string(o.columns) + "x" + std::to_string(o.rows) + ", " + std::to_string(o.bits_allocated) +
           "-bit " + (o.pixel_representation ? "signed" : "unsigned") + " (" + std::to_string(o.bits_stored) +
           " stored), " + (o.photometric.empty() ? "no PhotometricInterpretation" : o.photometric);
}

// Refuses what the engine's voxels cannot hold exactly.
void check_pixels(const Object &o) {
    if (o.rows < 1 || o.columns < 1 || o.rows > HSO_MAX_DIM || o.columns > HSO_MAX_DIM)
        throw ToolError(o.file + ": image size " + std::to_string(o.columns) + "x" + std::to_string(o.rows) +
                        " is outside 1.." + std::to_string(HSO_MAX_DIM));
    if (o.samples != 1 || (o.photometric != "MONOCHROME2" && o.photometric != "MONOCHROME1"))
        throw ToolError(o.file + ": " + (o.photometric.empty() ? std::string("unknown") : o.photometric) + " with " +
                        std::to_string(o.samples) + " sample(s) per pixel; only greyscale (MONOCHROME2) images "
                        "make a volume (colour and palette images are refused)");
    // MONOCHROME1 means "high values are dark"; inverting it would need a choice of range that
    // changes the values, and such images (radiographs) are rarely volumes.
    if (o.photometric == "MONOCHROME1")
        throw ToolError(o.file + ": MONOCHROME1 (inverted greyscale) is not read; convert it to MONOCHROME2 first");
    if (o.bits_allocated != 8 && o.bits_allocated != 16)
        throw ToolError(o.file + ": " + std::to_string(o.bits_allocated) +
                        "-bit samples; only 8- and 16-bit samples are read (the engine has no 32-bit voxels)");
    if (o.bits_stored < 1 || o.bits_stored > o.bits_allocated || o.high_bit != o.bits_stored - 1)
        throw ToolError(o.file + ": BitsStored " + std::to_string(o.bits_stored) + " and HighBit " +
                        std::to_string(o.high_bit) + " do not describe low-aligned samples in " +
                        std::to_string(o.bits_allocated) + " bits");
    if (o.pixel_representation > 1)
        throw ToolError(o.file + ": PixelRepresentation " + std::to_string(o.pixel_representation) + " is neither 0 nor 1");
}

// JPEG baseline/extended/lossless (1.2.840.10008.1.2.4.50-70), JPEG-LS (.80/.81), JPEG 2000
// (.90-.93) and HTJ2K (.201-.203): codestreams that end with FF D9. Not MPEG (.100-.108), not RLE.
bool jpeg_family(const std::string &uid) {
    const std::string prefix = "1.2.840.10008.1.2.4.";
    if (uid.compare(0, prefix.size(), prefix) != 0) return false;
    const long n = std::atol(uid.c_str() + prefix.size());
    return (n >= 50 && n < 100) || (n >= 201 && n <= 203);
}

// FF D9 at the end, allowing the one zero byte that pads a fragment to even length.
bool ends_with_eoi(const char *p, uint32_t n) {
    const unsigned char *b = reinterpret_cast<const unsigned char *>(p);
    if (!b) return false;
    while (n > 0 && b[n - 1] == 0 && n > 2) --n;
    return n >= 2 && b[n - 2] == 0xff && b[n - 1] == 0xd9;
}

// The best ratio a DICOM codec may reach, as image_claim.h allows other image formats: above RLE
// (64 : 1), deflate (1032 : 1), JPEG and the run modes of JPEG-LS and JPEG 2000 on real images.
constexpr uint64_t kMaxCodecRatio = 65536;

// A header is a few bytes that can claim 65535 x 65535 pixels: the claim is checked against
// the file before anything is allocated or decoded for it. Native samples must all be in the
// file after the pixel data's offset; compressed ones (fragments, or a deflated data set)
// within the codec's best ratio of the file's size.
void check_pixel_claim(const Object &o) {
    const uint64_t stored = uint64_t(o.rows) * o.columns * o.frames * (o.bits_allocated / 8);
    const uint64_t size = check_regular_file(o.file);
    if (!o.encapsulated && !o.deflated) {
        if (o.pixel_offset == 0 || o.pixel_offset > size || size - o.pixel_offset < stored)
            throw ToolError(o.file + ": the file is cut short: its pixel data needs " + std::to_string(stored) +
                            " bytes, the file holds " +
                            std::to_string(o.pixel_offset && o.pixel_offset <= size ? size - o.pixel_offset : 0));
        return;
    }
    const uint64_t ratio = o.deflated ? kMaxDeflateRatio : kMaxCodecRatio;
    if (stored / ratio > size)
        throw ToolError(o.file + ": the header claims " + std::to_string(o.frames) + " frame(s) of " +
                        std::to_string(o.columns) + "x" + std::to_string(o.rows) + " (" + std::to_string(stored) +
                        " bytes of samples), more than " + std::to_string(size) + " bytes of " +
                        (o.deflated ? "deflated" : "compressed") + " data can hold (at most " +
                        std::to_string(ratio) + " : 1)");
}

bool integral(double v) { return std::fabs(v - std::round(v)) <= 1e-6 * std::max(1.0, std::fabs(v)); }

}  // namespace

VolumeFile load_dicom_in_process(const std::string &path, const VolumeOverrides &ov, void (*progress)(double, void *),
                           void *user) {
    if (ov.has_dims || ov.has_type)
        throw UsageError(path + ": --dims and --type are for headerless raw files; DICOM headers give them");
    VolumeFile v;
    v.path = path;
    v.format = "dicom";
    std::string stem = path;
    while (stem.size() > 1 && stem.back() == '/') stem.pop_back();
    v.name = file_name_of(stem);

    struct stat st;
    if (stat(path.c_str(), &st) != 0) throw ToolError(path + ": cannot open (" + std::strerror(errno) + ")");
    const bool directory = S_ISDIR(st.st_mode);
    std::vector<std::string> files;
    if (directory) files = directory_files(path, &v.notes);
    else {
        check_regular_file(path);
        files.push_back(path);
    }

    // Headers first, pixels later: one odd file fails before anything big is read.
    std::vector<Object> objects;
    size_t not_dicom = 0, non_image = 0;
    std::string first_not_dicom;
    std::set<std::string> non_image_kinds;
    for (const std::string &f : files) {
        Object o;
        // Only DICOM Part 10 files (the "DICM" magic at offset 128) go to GDCM: it would parse
        // almost anything as a preamble-less data set, and Debian's build asserts (aborts) on
        // some of what it cannot read, a file shorter than the preamble among them.
        if (!has_dicom_magic(f)) {
            if (!directory)
                throw ToolError(f + ": not a DICOM Part 10 file (no \"DICM\" at offset 128); files without the "
                                "preamble (old ACR-NEMA) are not read");
            if (not_dicom++ == 0) first_not_dicom = file_name_of(f);
            continue;
        }
        if (!dicom::read_header(f, &o)) throw ToolError(f + ": not a readable DICOM file (GDCM cannot parse its header)");
        if (!o.image) {
            ++non_image;
            non_image_kinds.insert(o.modality.empty() ? "no modality" : o.modality);
            continue;
        }
        objects.push_back(std::move(o));
    }
    std::string kinds;
    for (const std::string &k : non_image_kinds) kinds += (kinds.empty() ? "" : ", ") + k;
    if (not_dicom)
        v.notes.push_back(std::to_string(not_dicom) + " file" + (not_dicom == 1 ? "" : "s") +
                          " that are not DICOM ignored, e.g. " + first_not_dicom);
    if (non_image)
        v.notes.push_back(std::to_string(non_image) + " DICOM object" + (non_image == 1 ? "" : "s") +
                          " without an image (" + kinds + ") ignored");
    if (objects.empty()) {
        if (non_image)
            throw ToolError(path + ": only DICOM objects without an image (" + kinds +
                            ": structured reports, structure sets, directories...); no volume to read");
        throw ToolError(path + ": holds no DICOM files");
    }

    // Group by SeriesInstanceUID, listed by SeriesNumber then UID.
    std::map<std::string, Series> by_uid;
    for (size_t i = 0; i < objects.size(); ++i) {
        Series &s = by_uid[objects[i].series_uid];
        if (s.objects.empty()) {
            s.uid = objects[i].series_uid;
            s.modality = objects[i].modality;
            s.description = objects[i].description;
            s.number = objects[i].series_number;
        }
        s.objects.push_back(i);
        s.slice_count += objects[i].slices.size();
    }
    std::vector<Series> all;
    for (auto &kv : by_uid) all.push_back(kv.second);
    std::stable_sort(all.begin(), all.end(), [](const Series &a, const Series &b) { return a.number < b.number; });
    if (!ov.series.empty() && !directory && all.size() == 1 && ov.series != "1" && ov.series != all[0].uid)
        throw ToolError(path + ": no series '" + ov.series + "' in this file (it holds " + all[0].uid + ")");
    const Series &series = choose_series(path, all, ov.series, objects);

    // One geometry and one pixel layout for the whole series.
    const Object &first = objects[series.objects[0]];
    check_pixels(first);
    std::vector<Slice> slices;
    for (size_t oi : series.objects) {
        const Object &o = objects[oi];
        check_pixels(o);
        if (o.rows != first.rows || o.columns != first.columns || o.bits_allocated != first.bits_allocated ||
            o.bits_stored != first.bits_stored || o.pixel_representation != first.pixel_representation)
            throw ToolError("mixed image sizes or sample types in the series: " + o.file + " is " + describe(o) +
                            ", but " + first.file + " is " + describe(first));
        if (std::fabs(o.pixel_spacing[0] - first.pixel_spacing[0]) > 1e-4 * first.pixel_spacing[0] ||
            std::fabs(o.pixel_spacing[1] - first.pixel_spacing[1]) > 1e-4 * first.pixel_spacing[1])
            throw ToolError("mixed PixelSpacing in the series: " + o.file + " has " + vec_text(o.pixel_spacing, 2) +
                            ", " + first.file + " has " + vec_text(first.pixel_spacing, 2));
        for (Slice s : o.slices) {
            s.object = oi;
            slices.push_back(s);
        }
    }
    auto where = [&](const Slice &s) {
        const Object &o = objects[s.object];
        return o.frames > 1 ? o.file + " (frame " + std::to_string(s.frame + 1) + ")" : o.file;
    };
    const double *cos0 = slices[0].cosines;
    for (const Slice &s : slices)
        for (int i = 0; i < 6; ++i)
            if (std::fabs(s.cosines[i] - cos0[i]) > kCosineTolerance)
                throw ToolError("mixed orientations in the series: " + where(s) + " has ImageOrientationPatient " +
                                vec_text(s.cosines, 6) + ", " + where(slices[0]) + " has " + vec_text(cos0, 6));
    // The slice normal: row direction x column direction (right-handed, as DICOM defines it).
    const double *r = cos0, *c = cos0 + 3;
    const double normal[3] = {r[1] * c[2] - r[2] * c[1], r[2] * c[0] - r[0] * c[2], r[0] * c[1] - r[1] * c[0]};
    for (Slice &s : slices)
        s.along = s.position[0] * normal[0] + s.position[1] * normal[1] + s.position[2] * normal[2];
    std::stable_sort(slices.begin(), slices.end(), [](const Slice &a, const Slice &b) { return a.along < b.along; });
    if (slices.size() > HSO_MAX_DIM)
        throw ToolError(path + ": " + std::to_string(slices.size()) + " slices, more than " + std::to_string(HSO_MAX_DIM));

    const size_t n = slices.size();
    double spacing_z = 1;
    if (n > 1) {
        std::vector<double> gaps;
        for (size_t k = 0; k + 1 < n; ++k) {
            const double g = slices[k + 1].along - slices[k].along;
            if (g < kDuplicateMm)
                throw ToolError("two slices at the same position (" + number_text(slices[k].along) +
                                " mm along the normal): " + where(slices[k]) + " and " + where(slices[k + 1]) +
                                "; the series holds more than one volume (echoes, phases, time points?), which "
                                "this reader does not split");
            gaps.push_back(g);
        }
        std::vector<double> sorted = gaps;
        std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
        const double median = sorted[sorted.size() / 2];
        for (size_t k = 0; k < gaps.size(); ++k) {
            if (gaps[k] > kMissingFactor * median)
                throw ToolError("missing slices: a gap of " + number_text(gaps[k]) + " mm between " + where(slices[k]) +
                                " and " + where(slices[k + 1]) + ", the usual spacing is " + number_text(median) +
                                " mm");
            if (std::fabs(gaps[k] - median) > kSpacingTolerance * median)
                throw ToolError("uneven slice spacing: " + number_text(gaps[k]) + " mm between " + where(slices[k]) +
                                " and " + where(slices[k + 1]) + ", but " + number_text(median) +
                                " mm elsewhere (more than 1% apart); the volume would be distorted");
        }
        // Gantry tilt (or a sheared stack): the positions drift sideways, off the normal.
        for (size_t k = 1; k < n; ++k) {
            double d[3], side = 0;
            const double along = slices[k].along - slices[0].along;
            for (int i = 0; i < 3; ++i) d[i] = slices[k].position[i] - slices[0].position[i] - along * normal[i];
            for (int i = 0; i < 3; ++i) side += d[i] * d[i];
            side = std::sqrt(side);
            if (side > kTiltTolerance * along + kDuplicateMm)
                throw ToolError("gantry tilt: the slice positions move " + number_text(side) + " mm sideways over " +
                                number_text(along) + " mm (" + number_text(std::atan2(side, along) * 180 / M_PI) +
                                " degrees) between " + where(slices[0]) + " and " + where(slices[k]) +
                                "; the slices are not stacked along their normal (resample the series first)");
        }
        spacing_z = (slices[n - 1].along - slices[0].along) / double(n - 1);
    }

    // Slope and intercept, per slice. They are applied in double; an integral rescale whose
    // values all fit 16 bits keeps integer voxels, anything else becomes float32.
    bool rescaled = false, per_slice = false, integral_rescale = true;
    for (const Slice &s : slices) {
        if (s.slope == 0)
            throw ToolError(where(s) + ": RescaleSlope 0 (with RescaleIntercept " + exact_text(s.intercept) +
                            ") maps every sample to one value");
        integral_rescale = integral_rescale && integral(s.slope) && integral(s.intercept);
        if (s.slope != 1 || s.intercept != 0) rescaled = true;
        if (s.slope != slices[0].slope || s.intercept != slices[0].intercept) per_slice = true;
    }
    // DS text of an integer may read as 0.9999999: integral ones are the integers they mean.
    for (Slice &s : slices)
        if (integral_rescale) s.slope = std::round(s.slope), s.intercept = std::round(s.intercept);

    v.dims[0] = first.columns;
    v.dims[1] = first.rows;
    v.dims[2] = uint32_t(n);
    // PixelSpacing is [between rows (y), between columns (x)].
    v.spacing[0] = float(first.pixel_spacing[1] > 0 ? first.pixel_spacing[1] : 1);
    v.spacing[1] = float(first.pixel_spacing[0] > 0 ? first.pixel_spacing[0] : 1);
    v.spacing[2] = float(spacing_z);
    if (first.pixel_spacing[0] <= 0) v.notes.push_back("no PixelSpacing: x and y spacing 1");
    if (n == 1) v.notes.push_back("a single slice: z spacing 1 (the slice spacing comes from positions)");
    if (ov.has_spacing) {
        for (int a = 0; a < 3; ++a) v.spacing[a] = ov.spacing[a];
        v.notes.push_back("--spacing replaces the spacing from the DICOM headers");
    }
    const size_t plane = size_t(first.columns) * first.rows;
    for (size_t oi : series.objects) check_pixel_claim(objects[oi]);
    check_voxel_claim(path, v.dims, ov);
    check_volume_bytes(path, uint64_t(plane) * n * (integral_rescale ? 2 : 4));
    // The stored samples first (their low 16 bits), rescaled once every slice is in.
    std::vector<uint16_t> stored(plane * n, 0);
    std::vector<int32_t> stored_min(n, INT32_MAX), stored_max(n, INT32_MIN);

    // Where each frame goes: z of (object, frame).
    std::map<std::pair<size_t, uint32_t>, size_t> z_of;
    for (size_t z = 0; z < n; ++z) z_of[{slices[z].object, slices[z].frame}] = z;
    std::vector<const Slice *> by_z(n);
    for (size_t z = 0; z < n; ++z) by_z[z] = &slices[z];

    // Decode file by file (a multi-frame file, or a mosaic, once).
    const unsigned bytes = first.bits_allocated / 8;
    const int32_t mask = int32_t((1u << first.bits_stored) - 1);
    size_t done = 0;
    for (size_t oi : series.objects) {
        const Object &o = objects[oi];
        const uint64_t want = o.stored_samples() * bytes;
        std::vector<char> buf(want);
        {  // GDCM at work: a crash in here is GDCM's (see dicom_child.h)
            const GdcmSection gdcm_section(o.file);
            gdcm::ImageReader ir;
            ir.SetFileName(o.file.c_str());
            if (!ir.Read())
                throw ToolError(o.file + ": GDCM cannot read the image (transfer syntax " + o.transfer_syntax + ")");
            const gdcm::Image &img = ir.GetImage();
            // GDCM reads a file cut short inside native pixel data without a word (the missing
            // samples would be made up), so the stored length is checked here.
            const gdcm::DataSet &pds = ir.GetFile().GetDataSet();
            if (!pds.FindDataElement(kPixelData))
                throw ToolError(o.file + ": no pixel data (the file ends before it, or it is not an image)");
            const gdcm::DataElement &pde = pds.GetDataElement(kPixelData);
            if (const gdcm::ByteValue *bv = pde.GetByteValue()) {
                if (bv->GetLength() < want || pde.GetVL() < want)
                    throw ToolError(o.file + ": the pixel data holds " + std::to_string(bv->GetLength()) +
                                    " bytes, " + std::to_string(want) + " are needed (the file is cut short)");
        }
        // The JPEG family (lossless, JPEG-LS, JPEG 2000) ends each codestream with the EOI
        // marker FF D9; libjpeg decodes a cut-short stream without failing, inventing the rest.
        if (o.encapsulated && jpeg_family(o.transfer_syntax)) {
            const gdcm::SequenceOfFragments *frags = pde.GetSequenceOfFragments();
            const gdcm::ByteValue *last = frags && frags->GetNumberOfFragments()
                                              ? frags->GetFragment(frags->GetNumberOfFragments() - 1).GetByteValue()
                                              : nullptr;
            if (!last || !ends_with_eoi(last->GetPointer(), last->GetLength()))
                throw ToolError(o.file + ": the compressed pixel data does not end with the JPEG end-of-image marker "
                                "(the file is cut short or damaged)");
        }
        // GDCM fills what is missing with zeros, so the file's own size is the witness (again:
        // the file may have changed since check_pixel_claim).
        check_pixel_claim(o);
        if (img.GetPixelFormat().GetBitsAllocated() != first.bits_allocated || img.GetBufferLength() != want)
            throw ToolError(o.file + ": the pixel data does not hold " + std::to_string(o.frames) + " frame(s) of " +
                            describe(o));
        if (!img.GetBuffer(buf.data()))
            throw ToolError(o.file + ": GDCM cannot decode the pixel data (transfer syntax " + o.transfer_syntax + ")");
        }
        const unsigned char *samples = reinterpret_cast<const unsigned char *>(buf.data());
        const size_t stored_columns = size_t(o.columns) * (o.mosaic_grid ? o.mosaic_grid : 1);
        for (uint32_t f = 0; f < o.frames; ++f) {
            const size_t z = z_of.at({oi, f});
            // A frame's first sample: frame f of a multi-frame file, tile f of a mosaic.
            const size_t first_sample = o.mosaic_grid ? (size_t(f / o.mosaic_grid) * o.rows * stored_columns +
                                                         size_t(f % o.mosaic_grid) * o.columns)
                                                      : size_t(f) * plane;
            uint16_t *dst = stored.data() + z * plane;
            int32_t lo = INT32_MAX, hi = INT32_MIN;
            for (size_t y = 0; y < o.rows; ++y)
                for (size_t x = 0; x < o.columns; ++x) {
                    const size_t i = first_sample + y * stored_columns + x;
                    // GDCM hands samples in native (little-endian) order; only the low BitsStored
                    // bits are the value (overlays may live above them), sign-extended if signed.
                    int32_t raw = bytes == 1 ? samples[i] : int32_t(samples[2 * i] | (samples[2 * i + 1] << 8));
                    raw &= mask;
                    if (first.pixel_representation && (raw >> (first.bits_stored - 1)))
                        raw -= int32_t(1) << first.bits_stored;
                    lo = std::min(lo, raw);
                    hi = std::max(hi, raw);
                    dst[y * o.columns + x] = uint16_t(raw);
                }
            stored_min[z] = lo;
            stored_max[z] = hi;
        }
        if (progress) progress(double(++done) / double(series.objects.size()), user);
    }

    // The rescaled range, in double: from each slice's stored extremes, and from the range the
    // headers allow (BitsStored), which decides uint8 for 8-bit data.
    const double lo_allowed = first.pixel_representation ? -std::ldexp(1.0, int(first.bits_stored) - 1) : 0.0;
    const double hi_allowed = first.pixel_representation ? std::ldexp(1.0, int(first.bits_stored) - 1) - 1
                                                         : std::ldexp(1.0, int(first.bits_stored)) - 1;
    double vmin = INFINITY, vmax = -INFINITY, dmin = INFINITY, dmax = -INFINITY, largest_term = 0;
    for (size_t z = 0; z < n; ++z) {
        const Slice &s = *by_z[z];
        for (double raw : {double(stored_min[z]), double(stored_max[z])}) {
            vmin = std::min(vmin, s.slope * raw + s.intercept);
            vmax = std::max(vmax, s.slope * raw + s.intercept);
        }
        for (double raw : {lo_allowed, hi_allowed}) {
            dmin = std::min(dmin, s.slope * raw + s.intercept);
            dmax = std::max(dmax, s.slope * raw + s.intercept);
        }
        largest_term = std::max({largest_term, std::fabs(s.slope) * hi_allowed, std::fabs(s.slope) * -lo_allowed,
                                 std::fabs(s.intercept)});
    }
    auto sample_at = [&](size_t z, size_t i) {  // the stored sample, sign restored
        const uint16_t u = stored[z * plane + i];
        return first.pixel_representation ? double(int16_t(u)) : double(u);
    };
    // Integers stay integers while every product and sum is exact in double (2^53) and the
    // values fit 16 bits.
    const bool fits_u16 = vmin >= 0 && vmax <= 65535, fits_i16 = vmin >= -32768 && vmax <= 32767;
    const bool integer = integral_rescale && 2 * largest_term < 0x1p53 && (fits_u16 || fits_i16);
    const std::string rescale_text = "RescaleSlope " + exact_text(slices[0].slope) + " and RescaleIntercept " +
                                     exact_text(slices[0].intercept) + (per_slice ? " (and other values in other slices)" : "");
    if (integer) {
        v.type = first.bits_allocated == 8 && dmin >= 0 && dmax <= 255 ? HSO_VOXEL_UINT8
                 : fits_i16 && (dmin < 0 || !fits_u16)                 ? HSO_VOXEL_INT16
                                                                       : HSO_VOXEL_UINT16;
        for (size_t z = 0; z < n; ++z) {
            const Slice &s = *by_z[z];
            for (size_t i = 0; i < plane; ++i)
                stored[z * plane + i] = uint16_t(int32_t(s.slope * sample_at(z, i) + s.intercept));
        }
        v.storage = std::move(stored);
        if (v.type == HSO_VOXEL_UINT8) {
            unsigned char *b = reinterpret_cast<unsigned char *>(v.storage.data());
            for (size_t i = 0; i < plane * n; ++i) b[i] = uint8_t(v.storage[i]);  // byte i never passes voxel i
            v.storage.resize((plane * n + 1) / 2);
        }
    } else {
        // float32 holds the rescaled values rounded to the nearest float32; a value beyond its
        // range would become an infinity, so it is refused.
        if (!(std::fabs(vmin) <= double(FLT_MAX)) || !(std::fabs(vmax) <= double(FLT_MAX)))
            throw ToolError(path + ": " + rescale_text + " map the stored samples to " + number_text(vmin) + " .. " +
                            number_text(vmax) + ", beyond the float32 range");
        check_volume_bytes(path, uint64_t(plane) * n * 4);
        v.type = HSO_VOXEL_FLOAT32;
        v.storage.assign(plane * n * 2, 0);
        float *out = reinterpret_cast<float *>(v.storage.data());
        uint64_t rounded = 0;
        for (size_t z = 0; z < n; ++z) {
            const Slice &s = *by_z[z];
            for (size_t i = 0; i < plane; ++i) {
                const double value = s.slope * sample_at(z, i) + s.intercept;
                out[z * plane + i] = float(value);
                rounded += double(out[z * plane + i]) != value;
            }
        }
        v.notes.push_back(rescale_text + (integral_rescale ? " give values " + number_text(vmin) + " .. " +
                                                                 number_text(vmax) + ", beyond 16-bit integers"
                                                           : " are not integers") +
                          ": float32 voxels" +
                          (rounded ? " (" + std::to_string(rounded) + " values rounded to the nearest float32)"
                                   : " (every value exact)"));
    }

    v.notes.push_back("DICOM series " + series.uid + " (" + (series.modality.empty() ? "?" : series.modality) +
                      (series.description.empty() ? "" : ", '" + series.description + "'") + "): " +
                      std::to_string(n) + " slice" + (n == 1 ? "" : "s") + " from " +
                      std::to_string(series.objects.size()) + " file" + (series.objects.size() == 1 ? "" : "s") +
                      ", sorted by ImagePositionPatient along the slice normal");
    if (first.mosaic_grid)
        v.notes.push_back("Siemens MOSAIC unpacked: " + std::to_string(first.frames) + " slices of " +
                          std::to_string(first.columns) + "x" + std::to_string(first.rows) + " from a " +
                          std::to_string(first.mosaic_grid) + "x" + std::to_string(first.mosaic_grid) + " grid of tiles");
    if (rescaled && integer)
        v.notes.push_back(per_slice ? "RescaleSlope/Intercept applied slice by slice (they differ between slices)"
                                    : "RescaleSlope " + number_text(slices[0].slope) + " and RescaleIntercept " +
                                          number_text(slices[0].intercept) + " applied" +
                                          (series.modality == "CT" ? " (Hounsfield units)" : ""));
    // DICOM's patient coordinates are the tools' LPS: x along a row (the first cosines), y down
    // the columns, z along the normal the slices were sorted by.
    const double axes[3][3] = {{cos0[0], cos0[1], cos0[2]}, {cos0[3], cos0[4], cos0[5]}, {normal[0], normal[1], normal[2]}};
    v.orientation = make_orientation(axes, slices[0].position, "DICOM ImageOrientationPatient and ImagePositionPatient",
                                     &v.notes);
    if (v.orientation.given) v.notes.push_back("orientation " + orientation_text(v.orientation));
    return v;
}

VolumeFile load_dicom(const std::string &path, const VolumeOverrides &ov, void (*progress)(double, void *),
                      void *user) {
    return load_in_child(path, ov, progress, user);
}


void enable_dicom() {
    // GDCM reports to stderr by itself; the reader's own messages say what went wrong.
    gdcm::Trace::SetWarning(false);
    gdcm::Trace::SetError(false);
    gdcm::Trace::SetDebug(false);
    set_dicom_loader(load_dicom);
}

}  // namespace hso_tools
