// The transfer function an hso-render scene asks for (--tf, --opaque, --colormap, --window and
// --level, --mode): shared by hso-render (whole and in bricks), hso-render-mpi, hso-view and
// libhso_io (so Python's hso.render makes the same one). Each reads it with SceneTransfer before
// the engine is built and bakes it with table() once the voxels' value range is known.
//
//   --tf NAME|FILE (or --opaque)  that function; with --window W --level L its control points
//                 are moved linearly so their span becomes [L - W/2, L + W/2] (what hso-view's
//                 window and level sliders do)
//   --colormap C, --window/--level without --tf, or --mode mip|minip without --tf
//                 the colormap (grey unless named) over the window, or over the data's values
//                 without one: opaque for MIP and MinIP; for compositing transparent at the
//                 window's bottom, opacity rising linearly to kRampOpacity at its top
//   none of them  the dataset's preset (datasets.h), else "ramp"
#pragma once

#include <string>
#include <vector>

#include "common/core/datasets.h"
#include "hso/hso.h"
#include "common/core/transfer_function_file.h"

namespace hso_tools {

constexpr double kRampOpacity = 0.3;  // the top of a composite colormap ramp, as the ramp preset's

struct TransferChoice {
    std::string tf;        // --tf: a preset or a file; "" = not given
    bool opaque = false;   // --opaque: the dataset's isosurface-like preset
    std::string colormap;  // --colormap; "" = not given
    bool has_window = false;
    double window = 0, level = 0;  // --window W --level L (W > 0)
    hso_mode mode = HSO_MODE_COMPOSITE;
};

// Usage errors of a choice, before anything is read: an unknown colormap, --colormap with --tf
// or --opaque, --window without --level or the other way round (has_window says both came).
void check_transfer_choice(const TransferChoice &choice);

class SceneTransfer {
   public:
    // Reads (or refuses, ToolError) a preset or file now, before the volume's engine is built.
    SceneTransfer(const TransferChoice &choice, const DatasetInfo *known);
    // The control points for a volume whose values lie in [value_lo, value_hi]. *description
    // (may be null) gets what they are: "preset engine", "colormap grey over the data's values
    // 0 .. 255", "preset ct-bone moved onto the window 300 .. 1800"; notes (may be null) get it as
    // "transfer function: ..." unless it is just the preset or file named.
    std::vector<ControlPoint> points(double value_lo, double value_hi, std::string *description = nullptr,
                                     std::vector<std::string> *notes = nullptr) const;
    // The table the engine gets: points() fitted to [value_lo, value_hi] (fit_transfer_function,
    // under source()'s name). notes (may be null) get points()'s note, then the fit's.
    TransferTable table(double value_lo, double value_hi, std::vector<std::string> *notes,
                        std::string *description = nullptr) const;
    // The preset or file, or "" for a colormap (the tf --json reports).
    const std::string &name() const { return name_; }
    // What messages call the function: the preset or file, or "colormap".
    std::string source() const { return name_.empty() ? "colormap" : name_; }

   private:
    TransferChoice choice_;
    std::string name_;
    std::vector<ControlPoint> loaded_;
};

}  // namespace hso_tools
