#include "dicom_reader.h"

#include <dirent.h>
#include <gdcmAttribute.h>
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmReader.h>
#include <gdcmSequenceOfFragments.h>
#include <gdcmSequenceOfItems.h>
#include <gdcmTrace.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>

#include "../regular_file.h"
#include "../tool_error.h"
#include "header_text.h"
#include "dicom_child.h"
#include "volume_formats.h"

namespace hso_tools {

namespace {

// Positions and cosines are DS text (at most 16 characters), so equal-looking values differ in
// their last digits: these tolerances absorb that and nothing a scanner does on purpose.
constexpr double kCosineTolerance = 1e-4;   // direction cosines of two slices "equal"
constexpr double kSpacingTolerance = 0.01;  // a gap may differ from the median by 1%
constexpr double kMissingFactor = 1.5;      // a gap above 1.5 x the median is a missing slice
constexpr double kDuplicateMm = 1e-3;       // two slices closer than 1 micrometre coincide
constexpr double kTiltTolerance = 0.01;     // sideways drift up to 1% of the distance (0.57 deg)

const gdcm::Tag kPixelData(0x7fe0, 0x0010);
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
    uint32_t rows = 0, columns = 0, frames = 1;
    unsigned bits_allocated = 0, bits_stored = 0, high_bit = 0, pixel_representation = 0, samples = 1;
    double pixel_spacing[2] = {0, 0};  // [row spacing (y), column spacing (x)], 0 when absent
    uint64_t pixel_offset = 0;         // where the pixel data's value begins (0: unknown)
    bool encapsulated = false;         // compressed pixel data (fragments), else native samples
    bool deflated = false;             // the whole data set deflated (no file offsets)
    std::vector<Slice> slices;
};

std::string trim(std::string s) {
    while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
    size_t b = 0;
    while (b < s.size() && s[b] == ' ') ++b;
    return s.substr(b);
}

// Text for listings and messages: a description may hold any bytes.
std::string printable(const std::string &s) {
    std::string out;
    for (char c : s) out += (c >= 32 && c < 127) ? c : '?';
    return out;
}

bool has(const gdcm::DataSet &ds, const gdcm::Tag &tag) {
    return ds.FindDataElement(tag) && !ds.GetDataElement(tag).IsEmpty();
}

// A text value (UI, CS, LO, DS, IS) as stored, trimmed; "" when absent.
std::string text(const gdcm::DataSet &ds, const gdcm::Tag &tag) {
    if (!ds.FindDataElement(tag)) return "";
    const gdcm::ByteValue *bv = ds.GetDataElement(tag).GetByteValue();
    if (!bv || !bv->GetPointer()) return "";
    return trim(std::string(bv->GetPointer(), bv->GetLength()));
}

// A US value (Rows, BitsAllocated...); `fallback` when absent.
template <uint16_t G, uint16_t E>
unsigned us(const gdcm::DataSet &ds, unsigned fallback) {
    gdcm::Attribute<G, E> a;
    if (!has(ds, a.GetTag())) return fallback;
    a.SetFromDataSet(ds);
    return a.GetValue();
}

// A backslash-separated list of decimal numbers with exactly `count` finite entries.
bool numbers(const std::string &s, size_t count, double *out) {
    size_t k = 0, b = 0;
    while (b <= s.size()) {
        size_t e = s.find('\\', b);
        if (e == std::string::npos) e = s.size();
        if (k == count) return false;
        const std::string item = trim(s.substr(b, e - b));
        char *end = nullptr;
        errno = 0;
        const double v = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
        out[k++] = v;
        b = e + 1;
    }
    return k == count;
}

std::string number_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v + 0.0);  // + 0.0: no "-0" for a cross product's zeros
    return buf;
}

std::string vec_text(const double *v, int n) {
    std::string s = "(";
    for (int i = 0; i < n; ++i) s += (i ? ", " : "") + number_text(v[i]);
    return s + ")";
}

// Item `i` (0-based) of a sequence, or null.
const gdcm::DataSet *item(const gdcm::DataSet &ds, const gdcm::Tag &seq, size_t i) {
    if (!ds.FindDataElement(seq)) return nullptr;
    gdcm::SmartPointer<gdcm::SequenceOfItems> sq = ds.GetDataElement(seq).GetValueAsSQ();
    if (!sq || sq->GetNumberOfItems() <= i) return nullptr;
    return &sq->GetItem(i + 1).GetNestedDataSet();
}

// An attribute of a multi-frame file's frame: in the frame's own functional group `group`,
// else in the shared one, else "" (enhanced objects keep positions, orientation, spacing and
// rescale only there).
std::string frame_text(const gdcm::DataSet &top, uint32_t frame, const gdcm::Tag &group, const gdcm::Tag &tag) {
    const gdcm::Tag per_frame(0x5200, 0x9230), shared(0x5200, 0x9229);
    for (const gdcm::DataSet *fg : {item(top, per_frame, frame), item(top, shared, 0)}) {
        if (!fg) continue;
        if (const gdcm::DataSet *g = item(*fg, group, 0))
            if (has(*g, tag)) return text(*g, tag);
    }
    return "";
}

void parse_rescale(const std::string &file, const std::string &slope, const std::string &intercept, Slice *s) {
    if (!slope.empty() && !numbers(slope, 1, &s->slope))
        throw ToolError(file + ": RescaleSlope '" + printable(slope) + "' is not a number");
    if (!intercept.empty() && !numbers(intercept, 1, &s->intercept))
        throw ToolError(file + ": RescaleIntercept '" + printable(intercept) + "' is not a number");
}

void parse_geometry(const std::string &file, const std::string &where, const std::string &position,
                    const std::string &orientation, Slice *s) {
    if (position.empty() || orientation.empty())
        throw ToolError(file + ": " + where + "has no ImagePositionPatient/ImageOrientationPatient, so the slices "
                        "cannot be placed (this reader never orders them by file name or InstanceNumber)");
    if (!numbers(position, 3, s->position))
        throw ToolError(file + ": ImagePositionPatient '" + printable(position) + "' is not three numbers");
    if (!numbers(orientation, 6, s->cosines))
        throw ToolError(file + ": ImageOrientationPatient '" + printable(orientation) + "' is not six numbers");
    // Unit, orthogonal row and column directions, or the normal means nothing.
    double *r = s->cosines, *c = s->cosines + 3;
    const double lr = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const double lc = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    const double dot = (r[0] * c[0] + r[1] * c[1] + r[2] * c[2]) / (lr * lc);
    if (!(lr > 0.99 && lr < 1.01 && lc > 0.99 && lc < 1.01 && std::fabs(dot) < 1e-3))
        throw ToolError(file + ": ImageOrientationPatient " + vec_text(s->cosines, 6) +
                        " is not two orthogonal unit vectors");
    for (int i = 0; i < 3; ++i) r[i] /= lr, c[i] /= lc;
}

// Walks the file meta group (0002,xxxx, always explicit VR little endian) that follows "DICM".
// GDCM asserts, i.e. aborts the program, when this group is cut short or garbled, so such a
// file is refused here before GDCM sees it. Returns "" or what is wrong.
std::string check_meta_group(const std::string &file) {
    FILE *f = std::fopen(file.c_str(), "rb");
    if (!f) return std::string("cannot open (") + std::strerror(errno) + ")";
    std::fseek(f, 0, SEEK_END);
    const long size = std::ftell(f);
    long at = 132;
    bool transfer_syntax = false;
    std::string problem;
    for (int count = 0; problem.empty(); ++count) {
        unsigned char h[12];
        std::fseek(f, at, SEEK_SET);
        const size_t n = std::fread(h, 1, 8, f);
        const unsigned group = h[0] | (h[1] << 8), element = h[2] | (h[3] << 8);
        if (n < 8 || group != 0x0002) {
            if (count == 0) problem = "no file meta information after the DICM magic";
            break;
        }
        if (h[4] < 'A' || h[4] > 'Z' || h[5] < 'A' || h[5] > 'Z') {
            problem = "the file meta information is not explicit VR";
            break;
        }
        const std::string vr(reinterpret_cast<char *>(h + 4), 2);
        uint64_t length = h[6] | (h[7] << 8);
        long value = at + 8;
        if (vr == "OB" || vr == "OW" || vr == "OF" || vr == "SQ" || vr == "UT" || vr == "UN" || vr == "UC" ||
            vr == "UR" || vr == "OD" || vr == "OL" || vr == "OV" || vr == "SV" || vr == "UV") {
            if (std::fread(h + 8, 1, 4, f) < 4) {
                problem = "the file meta information is cut short";
                break;
            }
            length = uint64_t(h[8]) | (uint64_t(h[9]) << 8) | (uint64_t(h[10]) << 16) | (uint64_t(h[11]) << 24);
            value = at + 12;
        }
        if (uint64_t(value) + length > uint64_t(size)) {
            problem = "the file meta information is cut short";
            break;
        }
        if (element == 0x0010 && length > 0) transfer_syntax = true;
        at = value + long(length);
    }
    std::fclose(f);
    if (problem.empty() && !transfer_syntax) problem = "the file meta information names no transfer syntax";
    return problem;
}

// Reads a file's header; returns false for a file that is not DICOM at all.
bool read_header(const std::string &file, Object *o) {
    const std::string meta = check_meta_group(file);
    if (!meta.empty()) throw ToolError(file + ": not a readable DICOM file (" + meta + ")");
    report_file(file);
    gdcm::Reader reader;
    reader.SetFileName(file.c_str());
    std::set<gdcm::Tag> skip;
    skip.insert(kPixelData);
    if (!reader.ReadUpToTag(kPixelData, skip)) return false;
    // Where the pixel data's value begins (the reader stops just after its tag and length).
    const size_t at = reader.GetStreamCurrentPosition();
    o->pixel_offset = at == size_t(-1) ? 0 : uint64_t(at);
    const gdcm::TransferSyntax &ts = reader.GetFile().GetHeader().GetDataSetTransferSyntax();
    o->encapsulated = ts.IsEncapsulated();
    // Deflated data sets: the position is in the inflated stream, not the file (zlib itself
    // reports a cut-short stream).
    if (ts == gdcm::TransferSyntax::DeflatedExplicitVRLittleEndian) o->pixel_offset = 0, o->deflated = true;
    const gdcm::DataSet &ds = reader.GetFile().GetDataSet();
    o->file = file;
    o->transfer_syntax = reader.GetFile().GetHeader().GetDataSetTransferSyntax().GetString()
                             ? reader.GetFile().GetHeader().GetDataSetTransferSyntax().GetString()
                             : "unknown";
    o->series_uid = text(ds, gdcm::Tag(0x0020, 0x000e));
    o->modality = text(ds, gdcm::Tag(0x0008, 0x0060));
    o->description = printable(text(ds, gdcm::Tag(0x0008, 0x103e)));
    o->series_number = std::atol(text(ds, gdcm::Tag(0x0020, 0x0011)).c_str());
    o->image = has(ds, gdcm::Tag(0x0028, 0x0010)) && has(ds, gdcm::Tag(0x0028, 0x0011));
    if (!o->image) return true;
    o->rows = us<0x0028, 0x0010>(ds, 0);
    o->columns = us<0x0028, 0x0011>(ds, 0);
    o->samples = us<0x0028, 0x0002>(ds, 1);
    o->bits_allocated = us<0x0028, 0x0100>(ds, 0);
    o->bits_stored = us<0x0028, 0x0101>(ds, o->bits_allocated);
    o->high_bit = us<0x0028, 0x0102>(ds, o->bits_stored ? o->bits_stored - 1 : 0);
    o->pixel_representation = us<0x0028, 0x0103>(ds, 0);
    o->photometric = text(ds, gdcm::Tag(0x0028, 0x0004));
    const std::string frames = text(ds, gdcm::Tag(0x0028, 0x0008));
    if (!frames.empty()) {
        double f = 0;
        if (!numbers(frames, 1, &f) || f < 1 || f > HSO_MAX_DIM || f != std::floor(f))
            throw ToolError(file + ": NumberOfFrames '" + printable(frames) + "' is not a count from 1 to " +
                            std::to_string(HSO_MAX_DIM));
        o->frames = uint32_t(f);
    }
    const gdcm::Tag measures(0x0028, 0x9110), plane_position(0x0020, 0x9113), plane_orientation(0x0020, 0x9116),
        value_transform(0x0028, 0x9145);
    const gdcm::Tag ipp(0x0020, 0x0032), iop(0x0020, 0x0037), spacing(0x0028, 0x0030), slope(0x0028, 0x1053),
        intercept(0x0028, 0x1052);
    const bool enhanced = has(ds, gdcm::Tag(0x5200, 0x9230)) || has(ds, gdcm::Tag(0x5200, 0x9229));
    std::string spacing_text = text(ds, spacing);
    if (enhanced && spacing_text.empty()) spacing_text = frame_text(ds, 0, measures, spacing);
    if (!spacing_text.empty() && (!numbers(spacing_text, 2, o->pixel_spacing) || !(o->pixel_spacing[0] > 0) ||
                                  !(o->pixel_spacing[1] > 0)))
        throw ToolError(file + ": PixelSpacing '" + printable(spacing_text) + "' is not two positive numbers");
    for (uint32_t f = 0; f < o->frames; ++f) {
        Slice s;
        s.frame = f;
        if (enhanced) {
            auto pick = [&](const gdcm::Tag &group, const gdcm::Tag &tag) {
                const std::string v = frame_text(ds, f, group, tag);
                return v.empty() ? text(ds, tag) : v;
            };
            parse_geometry(file, "frame " + std::to_string(f + 1) + " ", pick(plane_position, ipp),
                           pick(plane_orientation, iop), &s);
            parse_rescale(file, pick(value_transform, slope), pick(value_transform, intercept), &s);
        } else {
            // One position for all frames would stack them on top of each other.
            if (o->frames > 1)
                throw ToolError(file + ": " + std::to_string(o->frames) + " frames but no per-frame positions "
                                "(PerFrameFunctionalGroupsSequence), so the frames cannot be placed");
            parse_geometry(file, "", text(ds, ipp), text(ds, iop), &s);
            parse_rescale(file, text(ds, slope), text(ds, intercept), &s);
        }
        o->slices.push_back(s);
    }
    return true;
}

// Every regular file of a directory, in name order (listing order is arbitrary); notes what is
// skipped.
std::vector<std::string> directory_files(const std::string &dir, std::vector<std::string> *notes) {
    DIR *d = opendir(dir.c_str());
    if (!d) throw ToolError(dir + ": cannot list the directory (" + std::strerror(errno) + ")");
    std::vector<std::string> names;
    while (const dirent *e = readdir(d))
        if (e->d_name[0] != '.') names.push_back(e->d_name);
    closedir(d);
    std::sort(names.begin(), names.end());
    const std::string prefix = dir.back() == '/' ? dir : dir + "/";
    std::vector<std::string> files;
    size_t skipped = 0;
    std::string first_skipped;
    for (const std::string &n : names) {
        struct stat st;
        if (stat((prefix + n).c_str(), &st) == 0 && S_ISREG(st.st_mode)) {
            files.push_back(prefix + n);
        } else if (skipped++ == 0) {
            first_skipped = n;
        }
    }
    if (skipped)
        notes->push_back(std::to_string(skipped) + " entr" + (skipped == 1 ? "y" : "ies") + " of " + dir +
                         " that are not regular files (subdirectories are not searched) ignored, e.g. " +
                         first_skipped);
    return files;
}

struct Series {
    std::string uid, modality, description;
    long number = 0;
    std::vector<size_t> objects;  // into the object list
    size_t slice_count = 0;
};

std::string series_line(size_t n, const Series &s, const std::vector<Object> &objects) {
    const Object &o = objects[s.objects[0]];
    return "  " + std::to_string(n) + ": " + (s.uid.empty() ? "(no SeriesInstanceUID)" : s.uid) + "  " +
           (s.modality.empty() ? "?" : s.modality) + "  '" + s.description + "'  " + std::to_string(s.slice_count) +
           " slice" + (s.slice_count == 1 ? "" : "s") + "  " + std::to_string(o.columns) + "x" +
           std::to_string(o.rows);
}

// The one series to read: the only one, or the one --series names.
const Series &choose_series(const std::string &path, const std::vector<Series> &all, const std::string &wanted,
                            const std::vector<Object> &objects) {
    std::string list;
    for (size_t i = 0; i < all.size(); ++i) list += "\n" + series_line(i + 1, all[i], objects);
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

bool integral(double v) { return std::fabs(v - std::round(v)) <= 1e-6 * std::max(1.0, std::fabs(v)); }

}  // namespace

namespace {

VolumeFile load_in_process(const std::string &path, const VolumeOverrides &ov, void (*progress)(double, void *),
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
        if (!read_header(f, &o)) throw ToolError(f + ": not a readable DICOM file (GDCM cannot parse its header)");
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

    // The value range the rescaled samples can take, and whether slope/intercept keep integers.
    const Object &o0 = first;
    const double lo = o0.pixel_representation ? -std::ldexp(1.0, int(o0.bits_stored) - 1) : 0.0;
    const double hi = o0.pixel_representation ? std::ldexp(1.0, int(o0.bits_stored) - 1) - 1
                                              : std::ldexp(1.0, int(o0.bits_stored)) - 1;
    double dmin = INFINITY, dmax = -INFINITY;
    bool rescaled = false, per_slice = false;
    for (const Slice &s : slices) {
        if (!integral(s.slope) || !integral(s.intercept) || s.slope == 0)
            throw ToolError(where(s) + ": RescaleSlope " + number_text(s.slope) + " and RescaleIntercept " +
                            number_text(s.intercept) + " do not map integers to integers; the engine has no "
                            "float voxels yet, so these values cannot be kept exactly");
        dmin = std::min({dmin, s.slope * lo + s.intercept, s.slope * hi + s.intercept});
        dmax = std::max({dmax, s.slope * lo + s.intercept, s.slope * hi + s.intercept});
        if (s.slope != 1 || s.intercept != 0) rescaled = true;
        if (s.slope != slices[0].slope || s.intercept != slices[0].intercept) per_slice = true;
    }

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
    check_volume_bytes(path, uint64_t(plane) * n * 2);
    v.storage.assign(plane * n, 0);

    // Where each frame goes: z of (object, frame).
    std::map<std::pair<size_t, uint32_t>, size_t> z_of;
    for (size_t z = 0; z < n; ++z) z_of[{slices[z].object, slices[z].frame}] = z;
    std::vector<const Slice *> by_z(n);
    for (size_t z = 0; z < n; ++z) by_z[z] = &slices[z];

    // Decode file by file (a multi-frame file once), rescale, and keep the low 16 bits: the
    // same bits whether the range settles on int16 or uint16, decided from the values seen.
    const unsigned bytes = first.bits_allocated / 8;
    const int32_t mask = int32_t((1u << first.bits_stored) - 1);
    int64_t amin = INT64_MAX, amax = INT64_MIN;
    size_t done = 0;
    for (size_t oi : series.objects) {
        const Object &o = objects[oi];
        report_file(o.file);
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
            const uint64_t stored = uint64_t(plane) * o.frames * (first.bits_allocated / 8);
            if (bv->GetLength() < stored || pde.GetVL() < stored)
                throw ToolError(o.file + ": the pixel data holds " + std::to_string(bv->GetLength()) +
                                " bytes, " + std::to_string(stored) + " are needed (the file is cut short)");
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
        // GDCM fills what is missing with zeros, so the file's own size is the witness.
        if (!o.encapsulated && !o.deflated) {
            const uint64_t size = check_regular_file(o.file);
            const uint64_t stored = uint64_t(plane) * o.frames * (first.bits_allocated / 8);
            if (o.pixel_offset == 0 || o.pixel_offset > size || size - o.pixel_offset < stored)
                throw ToolError(o.file + ": the file is cut short: its pixel data needs " + std::to_string(stored) +
                                " bytes, the file holds " +
                                std::to_string(o.pixel_offset && o.pixel_offset <= size ? size - o.pixel_offset : 0));
        }
        const uint64_t want = uint64_t(plane) * o.frames * bytes;
        if (img.GetPixelFormat().GetBitsAllocated() != first.bits_allocated || img.GetBufferLength() != want)
            throw ToolError(o.file + ": the pixel data does not hold " + std::to_string(o.frames) + " frame(s) of " +
                            describe(o));
        std::vector<char> buf(want);
        if (!img.GetBuffer(buf.data()))
            throw ToolError(o.file + ": GDCM cannot decode the pixel data (transfer syntax " + o.transfer_syntax + ")");
        for (uint32_t f = 0; f < o.frames; ++f) {
            const size_t z = z_of.at({oi, f});
            const Slice &s = *by_z[z];
            const int64_t slope = int64_t(std::llround(s.slope)), intercept = int64_t(std::llround(s.intercept));
            const unsigned char *src = reinterpret_cast<const unsigned char *>(buf.data()) + size_t(f) * plane * bytes;
            uint16_t *dst = v.storage.data() + z * plane;
            for (size_t i = 0; i < plane; ++i) {
                // GDCM hands samples in native (little-endian) order; only the low BitsStored
                // bits are the value (overlays may live above them), sign-extended if signed.
                int32_t raw = bytes == 1 ? src[i] : int32_t(src[2 * i] | (src[2 * i + 1] << 8));
                raw &= mask;
                if (first.pixel_representation && (raw >> (first.bits_stored - 1)))
                    raw -= int32_t(1) << first.bits_stored;
                const int64_t value = slope * raw + intercept;
                amin = std::min(amin, value);
                amax = std::max(amax, value);
                dst[i] = uint16_t(uint64_t(value) & 0xffff);
            }
        }
        if (progress) progress(double(++done) / double(series.objects.size()), user);
    }

    // The voxel type: by the range the headers allow when it fits, else by the values present.
    const bool fits_u16 = amin >= 0 && amax <= 65535, fits_i16 = amin >= -32768 && amax <= 32767;
    if (first.bits_allocated == 8 && dmin >= 0 && dmax <= 255) {
        v.type = HSO_VOXEL_UINT8;
        unsigned char *b = reinterpret_cast<unsigned char *>(v.storage.data());
        for (size_t i = 0; i < plane * n; ++i) b[i] = uint8_t(v.storage[i]);  // byte i never passes voxel i
        v.storage.resize((plane * n + 1) / 2);
    } else if (fits_i16 && (dmin < 0 || !fits_u16)) {
        v.type = HSO_VOXEL_INT16;
    } else if (fits_u16) {
        v.type = HSO_VOXEL_UINT16;
    } else {
        throw ToolError(path + ": the rescaled values span " + std::to_string(amin) + " to " + std::to_string(amax) +
                        ", which fit neither int16 nor uint16 (the engine has no wider voxels yet)");
    }

    v.notes.push_back("DICOM series " + series.uid + " (" + (series.modality.empty() ? "?" : series.modality) +
                      (series.description.empty() ? "" : ", '" + series.description + "'") + "): " +
                      std::to_string(n) + " slice" + (n == 1 ? "" : "s") + " from " +
                      std::to_string(series.objects.size()) + " file" + (series.objects.size() == 1 ? "" : "s") +
                      ", sorted by ImagePositionPatient along the slice normal");
    if (rescaled)
        v.notes.push_back(per_slice ? "RescaleSlope/Intercept applied slice by slice (they differ between slices)"
                                    : "RescaleSlope " + number_text(slices[0].slope) + " and RescaleIntercept " +
                                          number_text(slices[0].intercept) + " applied" +
                                          (series.modality == "CT" ? " (Hounsfield units)" : ""));
    v.notes.push_back("orientation (LPS mm, reported, not applied): origin " + vec_text(slices[0].position, 3) +
                      ", x (columns) along " + vec_text(cos0, 3) + ", y (rows) along " + vec_text(cos0 + 3, 3) +
                      ", z (slices) along " + vec_text(normal, 3));
    return v;
}


}  // namespace

VolumeFile load_dicom(const std::string &path, const VolumeOverrides &ov, void (*progress)(double, void *),
                      void *user) {
    return load_in_child(load_in_process, path, ov, progress, user);
}


void enable_dicom() {
    // GDCM reports to stderr by itself; the reader's own messages say what went wrong.
    gdcm::Trace::SetWarning(false);
    gdcm::Trace::SetError(false);
    gdcm::Trace::SetDebug(false);
    set_dicom_loader(load_dicom);
}

}  // namespace hso_tools
