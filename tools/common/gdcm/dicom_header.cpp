#include "common/gdcm/dicom_header.h"

#include <gdcmAttribute.h>
#include <gdcmCSAHeader.h>
#include <gdcmReader.h>
#include <gdcmSequenceOfItems.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <sstream>

#include "hso/hso.h"
#include "common/core/dicom_child.h"
#include "common/core/tool_error.h"

namespace hso_tools {
namespace dicom {

namespace {

const gdcm::Tag kPixelData(0x7fe0, 0x0010);

std::string trim(std::string s) {
    while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
    size_t b = 0;
    while (b < s.size() && s[b] == ' ') ++b;
    return s.substr(b);
}

}  // namespace

// Text for listings and messages: a description may hold any bytes.
std::string printable(const std::string &s) {
    std::string out;
    for (char c : s) out += (c >= 32 && c < 127) ? c : '?';
    return out;
}

namespace {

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

}  // namespace

std::string number_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v + 0.0);  // + 0.0: no "-0" for a cross product's zeros
    return buf;
}

std::string exact_text(double v) {
    char buf[32];
    for (int digits = 6; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, v + 0.0);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

std::string vec_text(const double *v, int n) {
    std::string s = "(";
    for (int i = 0; i < n; ++i) s += (i ? ", " : "") + number_text(v[i]);
    return s + ")";
}

namespace {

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

// One of a backslash-separated list of codes (ImageType: ORIGINAL\PRIMARY\M\ND\MOSAIC).
bool has_code(const std::string &list, const char *code) {
    std::istringstream in(list);
    for (std::string item; std::getline(in, item, '\\');)
        if (trim(item) == code) return true;
    return false;
}

// An element of the Siemens CSA image header (0029,xx10) as text, "" when absent.
std::string csa_text(const gdcm::DataSet &ds, const char *name) {
    gdcm::CSAHeader csa;
    const gdcm::PrivateTag &tag = csa.GetCSAImageHeaderInfoTag();
    if (!ds.FindDataElement(tag) || !csa.LoadFromDataElement(ds.GetDataElement(tag)) ||
        !csa.FindCSAElementByName(name))
        return "";
    const gdcm::CSAElement &e = csa.GetCSAElementByName(name);
    const gdcm::ByteValue *bv = e.IsEmpty() ? nullptr : e.GetByteValue();
    return bv && bv->GetPointer() ? trim(std::string(bv->GetPointer(), bv->GetLength())) : "";
}

// How many slices a MOSAIC holds: the CSA header's NumberOfImagesInMosaic, else the private
// (0019,100A) of "SIEMENS MR HEADER" (what anonymisers leave); 0 when neither says.
uint32_t mosaic_slice_count(const gdcm::DataSet &ds) {
    double n = 0;
    if (numbers(csa_text(ds, "NumberOfImagesInMosaic"), 1, &n) && n >= 1 && n <= HSO_MAX_DIM && n == std::floor(n))
        return uint32_t(n);
    const gdcm::PrivateTag count(0x0019, 0x0a, "SIEMENS MR HEADER");
    if (!ds.FindDataElement(count)) return 0;
    const gdcm::ByteValue *bv = ds.GetDataElement(count).GetByteValue();
    if (!bv || bv->GetLength() != 2) return 0;
    const unsigned char *b = reinterpret_cast<const unsigned char *>(bv->GetPointer());
    return uint32_t(b[0] | (b[1] << 8));
}

// A Siemens MOSAIC unpacked into its slices: the tiles' size, and a Slice per tile. The stored
// image's position is that of its top-left pixel as if the mosaic were one large slice, so the
// first tile's lies half the unused width and height further along the rows and columns; the
// tiles follow one another along the CSA SliceNormalVector (row x column, or its opposite) at
// SpacingBetweenSlices (else SliceThickness).
void unpack_mosaic(const std::string &file, const gdcm::DataSet &ds, const Slice &stored, Object *o) {
    const uint32_t n = mosaic_slice_count(ds);
    const std::string what = file + ": a Siemens MOSAIC (ImageType MOSAIC, " + std::to_string(o->columns) + "x" +
                             std::to_string(o->rows) + ")";
    if (n == 0)
        throw ToolError(what + " that says neither in its CSA header (NumberOfImagesInMosaic) nor in (0019,100A) "
                        "how many slices it holds, so it cannot be unpacked");
    if (o->frames > 1) throw ToolError(what + " with " + std::to_string(o->frames) + " frames; one mosaic per file is read");
    const uint32_t grid = uint32_t(std::ceil(std::sqrt(double(n))));
    if (o->rows % grid || o->columns % grid)
        throw ToolError(what + ": its " + std::to_string(n) + " slices need a " + std::to_string(grid) + "x" +
                        std::to_string(grid) + " grid of tiles, which does not divide the image");
    const uint32_t rows = o->rows / grid, columns = o->columns / grid;
    const double *r = stored.cosines, *c = stored.cosines + 3;
    double normal[3] = {r[1] * c[2] - r[2] * c[1], r[2] * c[0] - r[0] * c[2], r[0] * c[1] - r[1] * c[0]};
    double snv[3];
    const std::string snv_text = csa_text(ds, "SliceNormalVector");
    if (!snv_text.empty()) {
        const double length = numbers(snv_text, 3, snv) ? std::sqrt(snv[0] * snv[0] + snv[1] * snv[1] + snv[2] * snv[2]) : 0;
        const double along = length > 0 ? (snv[0] * normal[0] + snv[1] * normal[1] + snv[2] * normal[2]) / length : 0;
        if (std::fabs(std::fabs(along) - 1) > 1e-4)
            throw ToolError(what + ": its CSA SliceNormalVector '" + printable(snv_text) +
                            "' is not along the slices' normal (row x column direction)");
        if (along < 0)
            for (double &x : normal) x = -x;
    }
    double gap = 0;
    const std::string between = text(ds, gdcm::Tag(0x0018, 0x0088)), thickness = text(ds, gdcm::Tag(0x0018, 0x0050));
    if (!(numbers(between, 1, &gap) && gap > 0) && !(numbers(thickness, 1, &gap) && gap > 0) && n > 1)
        throw ToolError(what + " without SpacingBetweenSlices or SliceThickness: its slices cannot be placed");
    // PixelSpacing is [between rows, between columns]; 1 when absent, as for any slice.
    const double dy = o->pixel_spacing[0] > 0 ? o->pixel_spacing[0] : 1, dx = o->pixel_spacing[1] > 0 ? o->pixel_spacing[1] : 1;
    const double across = 0.5 * (o->columns - columns) * dx, down = 0.5 * (o->rows - rows) * dy;
    o->rows = rows;
    o->columns = columns;
    o->frames = n;
    o->mosaic_grid = grid;
    for (uint32_t k = 0; k < n; ++k) {
        Slice s = stored;
        s.frame = k;
        for (int i = 0; i < 3; ++i) s.position[i] = stored.position[i] + across * r[i] + down * c[i] + k * gap * normal[i];
        o->slices.push_back(s);
    }
}

}  // namespace

bool read_header(const std::string &file, Object *o) {
    const std::string meta = check_meta_group(file);
    if (!meta.empty()) throw ToolError(file + ": not a readable DICOM file (" + meta + ")");
    const GdcmSection gdcm_section(file);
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
    const bool mosaic = !enhanced && has_code(text(ds, gdcm::Tag(0x0008, 0x0008)), "MOSAIC");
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
            parse_geometry(file, "", text(ds, ipp), text(ds, iop), &s);
            parse_rescale(file, text(ds, slope), text(ds, intercept), &s);
            if (mosaic) {
                unpack_mosaic(file, ds, s, o);
                return true;
            }
            // One position for all frames would stack them on top of each other.
            if (o->frames > 1)
                throw ToolError(file + ": " + std::to_string(o->frames) + " frames but no per-frame positions "
                                "(PerFrameFunctionalGroupsSequence), so the frames cannot be placed");
        }
        o->slices.push_back(s);
    }
    return true;
}


}  // namespace dicom
}  // namespace hso_tools
