// A portrait camera for scenes without [camera]: the whole head (and what the rig has of the
// neck) in frame, seen from the front, the eye line a third from the top, as portrait and
// interview framing put it (the "rule of thirds").
#pragma once
#include "head/head_geometry.h"
#include "scene/scene.h"

namespace speechface::render {

// For an image of width x height: looks along -z at the head's rest shape (the rig's
// frame: y up, the face towards +z), at `fov_y_degrees`, from the nearest distance at which
// every control vertex is inside a 5 % margin (perspective included). The eye line is the
// mean of the eye objects' centres, or 60 % up the head when the rig has no eyes.
scene::Camera portrait_camera(const head::HeadGeometry& head, int width, int height, float fov_y_degrees = 25.0f);

}  // namespace speechface::render
