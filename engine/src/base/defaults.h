// The defaults hso.h documents, named once: the API layer fills zero fields from these and
// nothing else repeats the numbers.
#pragma once

#include <cstdint>

namespace hso {

constexpr float kDefaultStep = 0.5f;              // reference voxels between lattice points
constexpr float kDefaultTermination = 0.99f;      // early ray termination opacity
constexpr double kDefaultFovDegrees = 30.0;       // perspective camera, full vertical angle
constexpr double kDefaultCameraDistance = 1.5;    // default camera: bounding-box diagonals away
constexpr uint32_t kDefaultWorkers = 2;           // the calling thread and one more

}  // namespace hso
