// The page's requests that read the voxels themselves rather than render: a slice pane's
// image (POST /api/slice) and one voxel (GET /api/voxel). Both throw hso_tools::UsageError,
// naming the parameter, for a request the page got wrong.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "common/core/volume.h"

namespace hso_view {

// pane=0|1|2 (slice_panes.h: axial, coronal, sagittal), index=K along the pane's normal, and
// for a scalar volume the grey window lo=L&hi=H; a label map's slices are coloured by the
// request's body, the page's label table (the text of --labels files), and a scalar volume's
// take none. The PNG of the slice, dims[across] x dims[down].
std::vector<unsigned char> slice_png(const hso_tools::VolumeFile &volume, bool labels,
                                     const std::multimap<std::string, std::string> &params, const std::string &body);

// x=&y=&z=: {"value": V, "world": [X, Y, Z]}, the voxel's value and its centre in the world.
std::string voxel_json(const hso_tools::VolumeFile &volume, const std::multimap<std::string, std::string> &params);

}  // namespace hso_view
