#include "volume_requests.h"

#include <array>

#include "common/core/cli.h"
#include "common/core/json_writer.h"
#include "common/core/label_table_file.h"
#include "common/core/tool_error.h"
#include "common/oiio/image_encode.h"
#include "slice_panes.h"

namespace hso_view {

using hso_tools::UsageError;

namespace {

struct SliceRequest {
    int pane = 0;
    uint32_t index = 0;
    double lo = 0, hi = 1;
};

SliceRequest parse_slice_request(const std::multimap<std::string, std::string> &params, const uint32_t normal_dims[3],
                                 bool labels) {
    SliceRequest s;
    bool has_pane = false, has_lo = false, has_hi = false;
    for (auto it = params.begin(); it != params.end(); ++it) {
        const std::string &key = it->first, &text = it->second;
        if (params.count(key) > 1) throw UsageError("parameter '" + key + "' is given more than once");
        const std::string what = "parameter '" + key + "'";
        if (key == "pane") s.pane = int(hso_tools::parse_integer(text, what, 0, 2)), has_pane = true;
        else if (key == "index") s.index = hso_tools::parse_integer(text, what, 0, HSO_MAX_DIM - 1);
        else if (key == "lo" && !labels) s.lo = hso_tools::parse_number(text, what, -1e30, 1e30), has_lo = true;
        else if (key == "hi" && !labels) s.hi = hso_tools::parse_number(text, what, -1e30, 1e30), has_hi = true;
        else throw UsageError("unknown parameter '" + key + "'" + (labels && (key == "lo" || key == "hi") ?
                              " (a label map's slices are coloured by its label table)" : ""));
    }
    if (!has_pane) throw UsageError("parameter 'pane' (0, 1 or 2) is missing");
    if (!labels && (!has_lo || !has_hi)) throw UsageError("parameters 'lo' and 'hi' (the grey window) are missing");
    if (s.index >= normal_dims[s.pane])
        throw UsageError("parameter 'index': " + std::to_string(s.index) + " is outside 0 .. " +
                         std::to_string(normal_dims[s.pane] - 1));
    return s;
}

}  // namespace

std::vector<unsigned char> slice_png(const hso_tools::VolumeFile &v, bool labels,
                                     const std::multimap<std::string, std::string> &params, const std::string &body) {
    const std::array<SlicePane, 3> panes = slice_panes(v);
    const uint32_t slices[3] = {v.dims[panes[0].normal], v.dims[panes[1].normal], v.dims[panes[2].normal]};
    const SliceRequest r = parse_slice_request(params, slices, labels);
    SliceLook look{r.lo, r.hi, nullptr};
    hso_tools::LabelTable table;
    if (labels) {
        try {
            table = hso_tools::parse_label_table(body, "the page's label table");
        } catch (const hso_tools::ToolError &e) {
            throw UsageError(e.what());
        }
        look.labels = &table;
    } else if (!body.empty()) {
        throw UsageError("a slice of a scalar volume takes no body (its window is lo and hi)");
    }
    const SlicePane &pane = panes[size_t(r.pane)];
    const std::vector<uint32_t> pixels = slice_pixels(v, pane, r.index, look);
    return hso_tools::encode_image("slice.png", {v.dims[pane.across], v.dims[pane.down], 4, false}, pixels.data());
}

std::string voxel_json(const hso_tools::VolumeFile &v, const std::multimap<std::string, std::string> &params) {
    uint32_t at[3] = {0, 0, 0};
    bool given[3] = {false, false, false};
    for (const auto &[key, text] : params) {
        const int axis = key == "x" ? 0 : key == "y" ? 1 : key == "z" ? 2 : -1;
        if (axis < 0) throw UsageError("unknown parameter '" + key + "'");
        if (given[axis]) throw UsageError("parameter '" + key + "' is given more than once");
        at[axis] = hso_tools::parse_integer(text, "parameter '" + key + "'", 0, v.dims[axis] - 1);
        given[axis] = true;
    }
    if (!given[0] || !given[1] || !given[2]) throw UsageError("parameters 'x', 'y' and 'z' are needed");
    const double voxel[3] = {double(at[0]), double(at[1]), double(at[2])};
    double world[3];
    voxel_world(v, voxel, world);
    hso_tools::JsonWriter j;
    j.begin_object().value("value", voxel_value(v, at[0], at[1], at[2])).begin_array("world");
    for (double w : world) j.value(nullptr, w);
    j.end_array().end_object();
    return j.str();
}

}  // namespace hso_view
