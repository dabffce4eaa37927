#include "scene.h"

#include "common/core/datasets.h"
#include "common/core/engine_session.h"

namespace hso_bench {

hso_render_desc scene_desc(const hso_tools::VolumeFile &volume, bool parallel, bool shade, double step) {
    const hso_tools::DatasetInfo *known = hso_tools::find_dataset(volume.name);
    hso_render_desc rd{};
    rd.camera = hso_tools::orbit_camera(volume, kAzimuth, kElevation, kDistance, kFov, parallel,
                                        known ? known->up_sign : 1.0f);
    rd.step = float(step);
    rd.shading = shade ? HSO_SHADING_PHONG : HSO_SHADING_NONE;
    return rd;
}

hso_tools::TransferTable load_table(const std::string &path) {
    return hso_tools::bake_transfer_function(hso_tools::load_transfer_function(path));
}

}  // namespace hso_bench
