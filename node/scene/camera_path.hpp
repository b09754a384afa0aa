#pragma once
// The camera of each frame of a sequence ([sequence] in the config): an orbit of camera.position
// about the axis camera.up through camera.look_at, evenly over the frames (a full turn loops
// without repeating a frame), or keyframes joined by Catmull–Rom splines (position and look_at;
// fov_y linearly), held before the first keyframe and after the last.
#include "node/settings/settings.hpp"

namespace cl {

[[nodiscard]] CameraSettings cameraAt(const CameraSettings& camera,
                                      const SequenceSettings& sequence, int frame);

}  // namespace cl
