// Transfer functions as text: one control point per line, "scalar r g b a" (scalar in voxel
// units, colour and opacity in [0, 1], opacity per reference voxel), '#' starts a comment.
// Scalars must not decrease; two points at one scalar make a step. Between points the function
// is linear; outside them it keeps the end values.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hso/hso.h"

namespace hso_tools {

struct ControlPoint {
    double scalar;
    float rgba[4];
};

// Throws ToolError naming `source` and the line for garbage, NaN, out-of-range or
// out-of-order values, or a text without points.
std::vector<ControlPoint> parse_transfer_function(const std::string &text, const std::string &source);

// The most a transfer-function file may hold (docs/FORMATS.md, "Limits"): a function is a few
// lines, and the cap keeps an endless or huge file from being read into memory.
constexpr uint64_t kMaxTransferFunctionBytes = uint64_t(1) << 20;

// A preset name or the path of a regular file of at most kMaxTransferFunctionBytes.
std::vector<ControlPoint> load_transfer_function(const std::string &preset_or_path);

// The piecewise-linear function sampled into an engine table over [first, last scalar].
struct TransferTable {
    std::vector<float> rgba;
    float lo = 0, hi = 1;
    hso_transfer_function_desc desc() const;
};
TransferTable bake_transfer_function(const std::vector<ControlPoint> &points, uint32_t entries = 4096);

// The table for a volume whose values lie in [value_lo, value_hi], as hso-render bakes it. It is
// bake_transfer_function()'s table unless that one is too coarse where the volume's values
// are: entries more than one value apart, and a change (ramp or step) there narrower than two
// entries, which linear interpolation between entries would smear (a control point at 1e6 for
// a uint8 volume leaves 0..255 to about one entry). Then the function is sampled over the
// volume's values only, which changes nothing else: outside its points the function is
// constant, and no sample lies outside the voxels' range. Either change, and a table that is
// still too coarse (a 16-bit volume using its whole range with a step of one value), gets a
// line in `notes` naming `source`.
TransferTable fit_transfer_function(const std::vector<ControlPoint> &points, double value_lo, double value_hi,
                                    const std::string &source, std::vector<std::string> *notes,
                                    uint32_t entries = 4096);

}  // namespace hso_tools
