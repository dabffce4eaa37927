#include "common/zlib/nrrd_reader.h"

#include <cmath>
#include <map>

#include "common/core/header_text.h"
#include "common/core/sample_type.h"
#include "common/core/tool_error.h"
#include "common/zlib/payload_reader.h"
#include "common/zlib/text_samples.h"
#include "common/zlib/volume_header.h"

namespace hso_tools {

namespace {

// Headers are small; a "header" that runs past this is not one.
constexpr size_t kMaxHeaderBytes = 1 << 20;

struct NrrdHeader {
    std::map<std::string, std::string> fields;  // lower-case field name -> value
    bool attached = false;                      // a blank line ended the header
    uint64_t data_offset = 0;                   // attached: first byte after the blank line
};

NrrdHeader parse_header(const std::string &path, const std::string &text, bool whole_file) {
    NrrdHeader h;
    size_t pos = 0;
    for (int line_number = 1;; ++line_number) {
        const size_t nl = text.find('\n', pos);
        if (nl == std::string::npos) {
            if (!whole_file)
                throw ToolError(path + ": NRRD header has no end within " + std::to_string(kMaxHeaderBytes) + " bytes");
            if (pos < text.size()) throw ToolError(path + ": NRRD header ends in the middle of a line");
            break;  // a detached header may end at the end of its file
        }
        std::string line = text.substr(pos, nl - pos);
        pos = nl + 1;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const std::string where = path + ":" + std::to_string(line_number);
        if (line_number == 1) {
            if (line.size() != 8 || line.compare(0, 7, "NRRD000") != 0 || line[7] < '1' || line[7] > '9')
                throw ToolError(where + ": not a NRRD file (the first line should read NRRD0001..NRRD0005)");
            continue;
        }
        if (line.empty()) {
            h.attached = true;
            h.data_offset = pos;
            break;
        }
        if (line[0] == '#') continue;
        if (line.find(":=") != std::string::npos) continue;  // key/value pairs carry no geometry
        const size_t colon = line.find(": ");
        if (colon == std::string::npos) throw ToolError(where + ": expected 'field: value', got '" + line + "'");
        const std::string field = lower(trim(line.substr(0, colon)));
        const std::string value = trim(line.substr(colon + 2));
        const std::string key = field == "datafile" ? "data file" : field;
        if (!h.fields.emplace(key, value).second) throw ToolError(where + ": field '" + field + "' given twice");
        if (key == "data file") break;  // the data file ends a detached header
    }
    return h;
}

// An attached header ends at its first empty line ("\n\n", or "\n\r\n" with CR line ends);
// parse_header never looks past it.
bool ends_with_blank_line(const std::string &text) {
    return text.find("\n\n") != std::string::npos || text.find("\n\r\n") != std::string::npos;
}

SampleType parse_type(const std::string &path, std::string t) {
    t = lower(t);
    static const std::map<std::string, SampleType> kTypes = {
        {"uchar", SampleType::UInt8}, {"unsigned char", SampleType::UInt8}, {"uint8", SampleType::UInt8},
        {"uint8_t", SampleType::UInt8}, {"signed char", SampleType::Int8}, {"int8", SampleType::Int8},
        {"int8_t", SampleType::Int8}, {"short", SampleType::Int16}, {"short int", SampleType::Int16},
        {"signed short", SampleType::Int16}, {"signed short int", SampleType::Int16}, {"int16", SampleType::Int16},
        {"int16_t", SampleType::Int16}, {"ushort", SampleType::UInt16}, {"unsigned short", SampleType::UInt16},
        {"unsigned short int", SampleType::UInt16}, {"uint16", SampleType::UInt16}, {"uint16_t", SampleType::UInt16},
        {"int", SampleType::Int32}, {"signed int", SampleType::Int32}, {"int32", SampleType::Int32},
        {"int32_t", SampleType::Int32}, {"uint", SampleType::UInt32}, {"unsigned int", SampleType::UInt32},
        {"uint32", SampleType::UInt32}, {"uint32_t", SampleType::UInt32}, {"float", SampleType::Float32},
        {"double", SampleType::Float64}};
    const auto it = kTypes.find(t);
    if (it == kTypes.end()) throw ToolError(path + ": NRRD type '" + t + "' is not supported (8/16/32-bit integers, float, double)");
    return it->second;
}

const std::string &required(const std::string &path, const NrrdHeader &h, const char *field) {
    const auto it = h.fields.find(field);
    if (it == h.fields.end()) throw ToolError(path + ": NRRD header lacks the required field '" + field + "'");
    return it->second;
}

// "(1,0,0) (0,1,0) (0,0,2.5)" -> the vectors; "none" -> an empty one.
std::vector<std::vector<double>> direction_vectors(const std::string &path, const std::string &value) {
    std::vector<std::vector<double>> vectors;
    for (const std::string &word : split_words(value)) {
        vectors.emplace_back();
        if (word == "none") continue;
        if (word.size() < 2 || word.front() != '(' || word.back() != ')')
            throw ToolError(path + ": 'space directions' entry '" + word + "' is not a vector like (1,0,0)");
        size_t start = 1;
        for (;;) {
            const size_t comma = word.find(',', start);
            const size_t end = comma == std::string::npos ? word.size() - 1 : comma;
            double c;
            if (!parse_finite(word.substr(start, end - start), &c))
                throw ToolError(path + ": 'space directions' entry '" + word + "' holds a non-number");
            vectors.back().push_back(c);
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
    }
    return vectors;
}

// NRRD's anatomical spaces, turned into the tools' LPS (x and y change sign from RAS, y from
// LAS); a space with no anatomy (scanner-xyz, 3D-right-handed, none given) is taken as it is.
void to_lps(const std::string &path, const NrrdHeader &h, double axes[3][3], double origin[3],
            std::vector<std::string> *notes) {
    const auto it = h.fields.find("space");
    const std::string space = it == h.fields.end() ? "" : lower(it->second);
    bool flip[3] = {false, false, false};
    if (space == "right-anterior-superior" || space == "ras" || space == "right-anterior-superior-time" ||
        space == "rast")
        flip[0] = flip[1] = true;
    else if (space == "left-anterior-superior" || space == "las" || space == "left-anterior-superior-time" ||
             space == "last")
        flip[1] = true;
    else if (space != "left-posterior-superior" && space != "lps" && space != "left-posterior-superior-time" &&
             space != "lpst")
        notes->push_back(path + ": NRRD space '" + (space.empty() ? std::string("(none)") : space) +
                         "' names no patient directions; its axes are taken as patient L, P, S");
    for (int b = 0; b < 3; ++b) {
        if (!flip[b]) continue;
        origin[b] = -origin[b];
        for (int a = 0; a < 3; ++a) axes[a][b] = -axes[a][b];
    }
}

}  // namespace

bool has_nrrd_magic(const std::string &path) {
    try {
        return read_file_prefix(path, 7) == "NRRD000";
    } catch (const ToolError &) {
        return false;
    }
}

VolumeLayout nrrd_layout(const std::string &path, const VolumeOverrides &overrides) {
    uint64_t file_size = 0;
    const std::string text = read_file_prefix(path, kMaxHeaderBytes, &file_size, ends_with_blank_line);
    const bool whole_file = file_size <= text.size();
    const NrrdHeader h = parse_header(path, text, whole_file);

    VolumeLayout layout;
    layout.header_bytes = text.size();
    VolumeHeader &v = layout.header;
    v.format = "nrrd";
    v.sample = parse_type(path, required(path, h, "type"));
    int64_t dimension;
    if (!parse_int64(required(path, h, "dimension"), &dimension) || dimension < 2 || dimension > 3)
        throw ToolError(path + ": NRRD 'dimension: " + required(path, h, "dimension") +
                        "' is not supported (scalar 2D or 3D arrays only)");
    const std::vector<std::string> sizes = split_words(required(path, h, "sizes"));
    if (int64_t(sizes.size()) != dimension)
        throw ToolError(path + ": NRRD 'sizes' gives " + std::to_string(sizes.size()) + " numbers for dimension " +
                        std::to_string(dimension));
    for (size_t a = 0; a < 3; ++a) {
        int64_t n = 1;
        if (a < sizes.size() && !parse_int64(sizes[a], &n)) throw ToolError(path + ": NRRD size '" + sizes[a] + "' is not a whole number");
        v.dims[a] = checked_dim(n, path + ": NRRD size");
    }
    const auto spacings = h.fields.find("spacings"), directions = h.fields.find("space directions");
    std::vector<std::vector<double>> axes;
    if (directions != h.fields.end()) {
        axes = direction_vectors(path, directions->second);
        if (axes.size() != sizes.size()) throw ToolError(path + ": NRRD 'space directions' needs one entry per axis");
        double matrix[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // "none" axes stay as they are
        for (size_t a = 0; a < axes.size(); ++a)
            if (!axes[a].empty())
                for (size_t b = 0; b < 3; ++b) matrix[a][b] = b < axes[a].size() ? axes[a][b] : 0.0;
        if (axes.size() == 2) {  // a single slice: its normal for the third axis
            const double *x = matrix[0], *y = matrix[1];
            const double n[3] = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
            for (int b = 0; b < 3; ++b) matrix[2][b] = n[b];
        }
        double origin[3] = {0, 0, 0};
        if (h.fields.count("space origin")) {
            const std::vector<std::vector<double>> o = direction_vectors(path, h.fields.at("space origin"));
            if (o.size() != 1 || o[0].size() != 3)
                throw ToolError(path + ": NRRD 'space origin' is not one vector like (0,0,0)");
            for (int b = 0; b < 3; ++b) origin[b] = o[0][size_t(b)];
        }
        to_lps(path, h, matrix, origin, &v.notes);
        v.set_orientation(matrix, origin, "NRRD 'space directions'");
    }
    if (spacings != h.fields.end()) {
        const std::vector<std::string> words = split_words(spacings->second);
        if (words.size() != sizes.size()) throw ToolError(path + ": NRRD 'spacings' needs one value per axis");
        for (size_t a = 0; a < words.size(); ++a) {
            double s;
            if (lower(words[a]) == "nan") continue;
            if (!parse_finite(words[a], &s)) throw ToolError(path + ": NRRD spacing '" + words[a] + "' is not a number");
            v.set_spacing(int(a), s);
        }
    } else {
        for (size_t a = 0; a < axes.size(); ++a) {
            double sum = 0.0;
            for (double c : axes[a]) sum += c * c;
            if (!axes[a].empty()) v.set_spacing(int(a), std::sqrt(sum));
        }
    }

    const std::string encoding = lower(required(path, h, "encoding"));
    bool &text_encoding = layout.text;
    PayloadRegion &region = layout.region;
    if (encoding == "gzip" || encoding == "gz") region.compression = Compression::Deflate;
    else if (encoding == "text" || encoding == "txt" || encoding == "ascii") text_encoding = true;
    else if (encoding != "raw")
        throw ToolError(path + ": NRRD encoding '" + encoding + "' is not supported (raw, gzip, text)");

    if (sample_bytes(v.sample) > 1 && !text_encoding) {
        const auto it = h.fields.find("endian");
        if (it == h.fields.end()) throw ToolError(path + ": NRRD header lacks 'endian' for multi-byte samples");
        const std::string e = lower(it->second);
        if (e != "little" && e != "big") throw ToolError(path + ": NRRD 'endian: " + e + "' is neither little nor big");
        v.big_endian = e == "big";
    }

    if (h.fields.count("data file")) {
        const std::string file = h.fields.at("data file");
        if (file == "LIST" || split_words(file).size() != 1)
            throw ToolError(path + ": NRRD 'data file: " + file + "' names several files; only one data file is supported");
        region.path = path_relative_to(directory_of(path), file);
    } else if (h.attached) {
        region.path = path;
        region.offset = h.data_offset;
    } else {
        throw ToolError(path + ": NRRD header has neither a blank line before its data nor a 'data file' field");
    }

    int64_t line_skip = 0, byte_skip = 0;
    if (h.fields.count("line skip") && (!parse_int64(h.fields.at("line skip"), &line_skip) || line_skip < 0))
        throw ToolError(path + ": NRRD 'line skip' must be a whole number >= 0");
    if (h.fields.count("byte skip") && (!parse_int64(h.fields.at("byte skip"), &byte_skip) || byte_skip < -1))
        throw ToolError(path + ": NRRD 'byte skip' must be a whole number >= -1");
    if (line_skip > 0) region.offset = skip_lines(region.path, region.offset, uint64_t(line_skip));
    if (byte_skip == -1) {
        if (region.compression != Compression::None || text_encoding)
            throw ToolError(path + ": NRRD 'byte skip: -1' works only with raw encoding");
        region.from_end = true;
    } else {
        region.skip = uint64_t(byte_skip);
    }
    if (text_encoding) v.big_endian = host_is_big_endian();  // the text reader encodes in host order
    v.check_overrides(path, overrides);
    return layout;
}

VolumeFile load_nrrd(const std::string &path, const VolumeOverrides &overrides,
                     void (*progress)(double, void *), void *user) {
    const VolumeLayout l = nrrd_layout(path, overrides);
    const VolumeHeader &v = l.header;
    if (l.text) {
        check_voxel_claim(path, v.dims, overrides);  // the text's size is checked as it is read
        return v.finish(path, read_text_samples(l.region, v.voxel_count(), v.sample), overrides);
    }
    return v.load(path, l.region, overrides, progress, user);
}

}  // namespace hso_tools
