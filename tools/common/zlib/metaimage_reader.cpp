#include "common/zlib/metaimage_reader.h"

#include <map>

#include "common/core/header_text.h"
#include "common/core/tool_error.h"
#include "common/zlib/payload_reader.h"
#include "common/zlib/volume_header.h"

namespace hso_tools {

namespace {

constexpr size_t kMaxHeaderBytes = 1 << 20;

struct MetaHeader {
    std::map<std::string, std::string> fields;  // lower-case key -> value
    uint64_t data_offset = 0;                   // first byte after the ElementDataFile line
};

// Reads "Key = Value" lines up to ElementDataFile, which by the format's rule comes last.
MetaHeader parse_header(const std::string &path, const std::string &text) {
    MetaHeader h;
    size_t pos = 0;
    for (int line_number = 1;; ++line_number) {
        const size_t nl = text.find('\n', pos);
        const std::string where = path + ":" + std::to_string(line_number);
        if (nl == std::string::npos && pos >= text.size())
            throw ToolError(path + ": MetaImage header has no ElementDataFile line");
        if (nl == std::string::npos && text.size() >= kMaxHeaderBytes)
            throw ToolError(path + ": MetaImage header has no end within " + std::to_string(kMaxHeaderBytes) + " bytes");
        const size_t end = nl == std::string::npos ? text.size() : nl;
        std::string line = text.substr(pos, end - pos);
        pos = end + 1;
        line = trim(line);
        if (line.empty()) continue;
        const size_t eq = line.find('=');
        if (eq == std::string::npos) throw ToolError(where + ": expected 'Key = Value', got '" + line.substr(0, 80) + "'");
        const std::string key = lower(trim(line.substr(0, eq)));
        if (key.empty() || key.find_first_of(" \t") != std::string::npos)
            throw ToolError(where + ": '" + line.substr(0, 80) + "' is not a MetaImage 'Key = Value' line");
        if (!h.fields.emplace(key, trim(line.substr(eq + 1))).second)
            throw ToolError(where + ": key '" + key + "' given twice");
        if (key == "elementdatafile") {
            h.data_offset = pos < text.size() ? pos : text.size();
            return h;
        }
    }
}

// The header ends with its (whole) ElementDataFile line; parse_header stops there.
bool has_data_file_line(const std::string &text) {
    for (size_t pos = 0, nl; (nl = text.find('\n', pos)) != std::string::npos; pos = nl + 1) {
        const size_t eq = text.find('=', pos);
        if (eq < nl && lower(trim(text.substr(pos, eq - pos))) == "elementdatafile") return true;
    }
    return false;
}

const std::string &required(const std::string &path, const MetaHeader &h, const char *key, const char *shown) {
    const auto it = h.fields.find(key);
    if (it == h.fields.end()) throw ToolError(path + ": MetaImage header lacks " + shown);
    return it->second;
}

bool boolean(const std::string &path, const MetaHeader &h, const char *key, const char *shown) {
    const auto it = h.fields.find(key);
    if (it == h.fields.end()) return false;
    const std::string v = lower(it->second);
    if (v == "true" || v == "1") return true;
    if (v == "false" || v == "0") return false;
    throw ToolError(path + ": MetaImage " + shown + " = '" + it->second + "' is neither True nor False");
}

SampleType element_type(const std::string &path, const std::string &t) {
    static const std::map<std::string, SampleType> kTypes = {
        {"MET_UCHAR", SampleType::UInt8}, {"MET_CHAR", SampleType::Int8}, {"MET_USHORT", SampleType::UInt16},
        {"MET_SHORT", SampleType::Int16}, {"MET_UINT", SampleType::UInt32}, {"MET_INT", SampleType::Int32},
        {"MET_ULONG", SampleType::UInt32}, {"MET_LONG", SampleType::Int32}, {"MET_FLOAT", SampleType::Float32},
        {"MET_DOUBLE", SampleType::Float64}};
    const auto it = kTypes.find(t);
    if (it == kTypes.end())
        throw ToolError(path + ": MetaImage ElementType '" + t + "' is not supported (MET_UCHAR, MET_CHAR, MET_USHORT, "
                        "MET_SHORT, MET_UINT, MET_INT, MET_FLOAT, MET_DOUBLE)");
    return it->second;
}

}  // namespace

VolumeLayout metaimage_layout(const std::string &path, const VolumeOverrides &overrides) {
    VolumeLayout layout;
    VolumeHeader &v = layout.header;
    PayloadRegion &region = layout.region;
    const std::string text = read_file_prefix(path, kMaxHeaderBytes, nullptr, has_data_file_line);
    layout.header_bytes = text.size();
    const MetaHeader h = parse_header(path, text);
    v.format = "metaimage";
    if (h.fields.count("objecttype") && lower(h.fields.at("objecttype")) != "image")
        throw ToolError(path + ": MetaImage ObjectType '" + h.fields.at("objecttype") + "' is not Image");
    int64_t ndims;
    if (!parse_int64(required(path, h, "ndims", "NDims"), &ndims) || ndims < 2 || ndims > 3)
        throw ToolError(path + ": MetaImage NDims = " + h.fields.at("ndims") + " is not supported (2 or 3)");
    const std::vector<std::string> sizes = split_words(required(path, h, "dimsize", "DimSize"));
    if (int64_t(sizes.size()) != ndims)
        throw ToolError(path + ": MetaImage DimSize gives " + std::to_string(sizes.size()) + " numbers for NDims " +
                        std::to_string(ndims));
    for (size_t a = 0; a < 3; ++a) {
        int64_t n = 1;
        if (a < sizes.size() && !parse_int64(sizes[a], &n)) throw ToolError(path + ": MetaImage DimSize '" + sizes[a] + "' is not a whole number");
        v.dims[a] = checked_dim(n, path + ": MetaImage DimSize");
    }
    if (h.fields.count("elementnumberofchannels") && h.fields.at("elementnumberofchannels") != "1")
        throw ToolError(path + ": MetaImage ElementNumberOfChannels = " + h.fields.at("elementnumberofchannels") +
                        " is not supported (scalar volumes only)");
    v.sample = element_type(path, required(path, h, "elementtype", "ElementType"));
    const char *spacing_key = h.fields.count("elementspacing") ? "elementspacing" : "elementsize";
    if (h.fields.count(spacing_key)) {
        const std::vector<std::string> words = split_words(h.fields.at(spacing_key));
        if (int64_t(words.size()) != ndims) throw ToolError(path + ": MetaImage ElementSpacing needs one value per axis");
        for (size_t a = 0; a < words.size(); ++a) {
            double s;
            if (!parse_finite(words[a], &s)) throw ToolError(path + ": MetaImage spacing '" + words[a] + "' is not a number");
            v.set_spacing(int(a), s);
        }
    }
    // Orientation: TransformMatrix row a is where index axis a points (as ITK reads it), Offset
    // where voxel 0 is; MetaImage (ITK) worlds are LPS already.
    double axes[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, origin[3] = {0, 0, 0};
    bool oriented = false;
    for (const char *key : {"transformmatrix", "rotation", "orientation"}) {  // synonyms
        if (!h.fields.count(key)) continue;
        const std::vector<std::string> words = split_words(h.fields.at(key));
        bool read = int64_t(words.size()) == ndims * ndims;
        for (size_t i = 0; read && i < words.size(); ++i)
            read = parse_finite(words[i], &axes[i / size_t(ndims)][i % size_t(ndims)]);
        if (!read) {
            for (auto &row : axes) row[0] = row[1] = row[2] = 0.0;
            axes[0][0] = axes[1][1] = axes[2][2] = 1.0;
            v.notes.push_back("MetaImage TransformMatrix is not " + std::to_string(ndims * ndims) +
                              " numbers; ignored (index axes taken as patient L, P, S)");
        }
        oriented = read;
        break;
    }
    for (const char *key : {"offset", "position", "origin"}) {  // synonyms
        if (!h.fields.count(key)) continue;
        const std::vector<std::string> words = split_words(h.fields.at(key));
        if (int64_t(words.size()) != ndims) throw ToolError(path + ": MetaImage Offset needs one value per axis");
        for (size_t i = 0; i < words.size(); ++i)
            if (!parse_finite(words[i], &origin[i]))
                throw ToolError(path + ": MetaImage Offset '" + words[i] + "' is not a number");
        oriented = true;
        break;
    }
    if (ndims == 2) {  // a single slice: its normal for the third axis
        const double *x = axes[0], *y = axes[1];
        const double n[3] = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
        for (int b = 0; b < 3; ++b) axes[2][b] = n[b];
    }
    if (oriented) v.set_orientation(axes, origin, "MetaImage TransformMatrix and Offset");
    v.big_endian = boolean(path, h, "binarydatabyteordermsb", "BinaryDataByteOrderMSB") ||
                   boolean(path, h, "elementbyteordermsb", "ElementByteOrderMSB");
    if (h.fields.count("binarydata") && !boolean(path, h, "binarydata", "BinaryData"))
        throw ToolError(path + ": MetaImage BinaryData = False (text data) is not supported");

    if (boolean(path, h, "compresseddata", "CompressedData")) region.compression = Compression::Deflate;
    const std::string data_file = h.fields.at("elementdatafile");
    if (lower(data_file) == "local") {
        region.path = path;
        region.offset = h.data_offset;
    } else if (data_file == "LIST" || data_file.find('%') != std::string::npos || split_words(data_file).size() != 1) {
        throw ToolError(path + ": MetaImage ElementDataFile = " + data_file + " names several files; only one is supported");
    } else {
        region.path = path_relative_to(directory_of(path), data_file);
    }
    if (h.fields.count("headersize")) {
        int64_t skip;
        if (!parse_int64(h.fields.at("headersize"), &skip) || skip < -1)
            throw ToolError(path + ": MetaImage HeaderSize must be a whole number >= -1");
        if (skip == -1) {
            if (region.compression != Compression::None) throw ToolError(path + ": MetaImage HeaderSize = -1 needs uncompressed data");
            region.from_end = true;
        } else {
            region.offset += uint64_t(skip);
        }
    }
    v.check_overrides(path, overrides);
    return layout;
}

VolumeFile load_metaimage(const std::string &path, const VolumeOverrides &overrides,
                          void (*progress)(double, void *), void *user) {
    const VolumeLayout l = metaimage_layout(path, overrides);
    return l.header.load(path, l.region, overrides, progress, user);
}

}  // namespace hso_tools
