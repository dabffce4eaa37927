// The tools' side of the engine: one engine in memory the tool allocates, errors turned into
// ToolError, and the orbit camera the command-line options describe.
#pragma once

#include <cstdint>
#include <string>

#include "hso/hso.h"
#include "common/core/volume.h"

namespace hso_tools {

// Throws ToolError("what: <status string>") unless s is HSO_OK.
void check(hso_status s, const std::string &what);

class EngineSession {
   public:
    // A box read (volume.global_dims set) is a brick of its file's volume that renders the
    // voxels `owned` (global indices; required then).
    EngineSession(const VolumeFile &volume, uint32_t workers, uint32_t levels, bool distance_map,
                  hso_simd simd = HSO_SIMD_AUTO, bool preintegration = false, const VoxelBox *owned = nullptr);
    ~EngineSession();
    EngineSession(const EngineSession &) = delete;
    EngineSession &operator=(const EngineSession &) = delete;

    hso_engine *get() const { return engine_; }
    const hso_memory_requirements &requirements() const { return requirements_; }
    hso_engine_info info() const;
    // Destroys the engine and creates it again in the same block, with the same description (no
    // transfer function: set it again). The new engine's builds run on memory the first one has
    // touched, so they pay no first-touch page faults: what a build costs the next time.
    void recreate();

   private:
    hso_engine_desc desc_{};
    void *memory_ = nullptr;
    hso_engine *engine_ = nullptr;
    hso_memory_requirements requirements_{};
};

// What EngineSession would allocate for `volume` (its voxels may be absent: only the shape
// counts): the engine block, rounded up as the session rounds it.
uint64_t engine_bytes(const VolumeFile &volume, uint32_t workers, uint32_t levels, bool distance_map, hso_simd simd,
                      const VoxelBox *owned);

// "auto", "scalar", "avx2", "avx512": the names --simd takes and --json reports.
const char *simd_name(hso_simd level);
// The level a --simd value names; throws UsageError for anything else.
hso_simd parse_simd(const std::string &option, const std::string &value);

// What an orbit turns about: at azimuth and elevation 0 the eye lies along `eye` from the
// centre and the image's up is `up` (unit, at right angles). The default is the world x axis
// and z up; hso-render --view and --up pick others (anatomical_view).
struct OrbitBase {
    double eye[3] = {1, 0, 0};
    double up[3] = {0, 0, 1};
};

// Orbit around the volume's centre in the world (its box centre through the volume's
// orientation): azimuth about base.up, elevation towards it (any values; the poles work because
// "up" follows the orbit), distance in bounding-box diagonals. up_sign -1 turns the image upside
// down (for volumes stored head-down). With the default base, the orbit of every earlier
// version, bit for bit.
hso_camera orbit_camera(const VolumeFile &volume, double azimuth_deg, double elevation_deg,
                        double distance, double fov_deg, bool orthographic, float up_sign,
                        const OrbitBase &base = OrbitBase{});

// The base of --view NAME (an anatomical_view name, "" = the default) and --up X Y Z (null =
// the view's up): throws UsageError for an unknown view or an up along the view direction.
OrbitBase orbit_base(const std::string &view, const double *up);

// Moves the camera (position and target together) across the view: right by pan_x and up by
// pan_y image heights, the height measured at the target (perspective) or the orthographic view
// height, so the volume moves the other way on screen. hso-render's --pan and hso-view's
// shift-drag; pan 0 0 leaves the camera unchanged, bit for bit.
void pan_camera(hso_camera *camera, const VolumeFile &volume, double pan_x, double pan_y);

}  // namespace hso_tools
