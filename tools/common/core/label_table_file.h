// Label tables as text (hso-render --labels FILE, docs/FORMATS.md "Label tables"): a colour
// for each integer label of a segmentation, in the formats segmentation tools write:
//   3D Slicer colour table (.ctbl, .txt): "index name R G B A", colour and opacity 0 .. 255;
//   ITK-SNAP label description: "index R G B A visible mesh "name"", A in [0, 1].
// '#' starts a comment; blank lines are skipped. Labels the file does not list are transparent,
// and so is any label whose opacity is 0 (or whose ITK-SNAP "visible" flag is 0).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hso/hso.h"

namespace hso_tools {

struct LabelEntry {
    uint32_t label;
    std::string name;          // "" when the file gives none
    float rgba[4];             // as the file gives it (opacity before any scale)
    bool visible;              // ITK-SNAP's visible flag (Slicer tables: always); hidden = opacity 0
};

struct LabelTable {
    std::vector<float> rgba;   // entry v = label v; entries = largest label listed + 1
    std::vector<LabelEntry> entries;  // the labels as the file lists them, in its order
    uint32_t listed = 0;       // labels the file names
    uint32_t visible = 0;      // of those, with opacity > 0
    hso_transfer_function_desc desc() const;  // labels = 1
};

// Throws ToolError "SOURCE:LINE: ..." for a malformed line, a label outside
// 0 .. HSO_MAX_TRANSFER_FUNCTION_ENTRIES - 1, a value out of range, a label listed twice, or a
// text without labels. `opacity_scale` multiplies every opacity (Slicer's 255 is opaque in one
// voxel; 1 keeps the file's).
LabelTable parse_label_table(const std::string &text, const std::string &source, double opacity_scale = 1.0);

// A regular file of at most kMaxTransferFunctionBytes (1 MiB), parsed as above.
LabelTable load_label_table(const std::string &path, double opacity_scale = 1.0);

}  // namespace hso_tools
