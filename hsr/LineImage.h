// The raster image of a line method: its visible segments one pixel wide in the framebuffer
// (objectId of the body, RGB of its material, Z of the line; N is left zero, a line has no
// surface normal), over the background. Where two lines cross a pixel the nearer one stays.
#pragma once

#include "core/image/Framebuffer.h"
#include "core/math/Camera.h"
#include "core/render/VectorFrame.h"
#include "core/scene/Scene.h"

namespace sightline {

// Clears `target` to the scene's background, then draws every visible segment of `vectors`.
// Returns the number of pixels written.
std::size_t drawVisibleLines(const VectorFrame& vectors, const Scene& scene, const Camera& camera,
                             Framebuffer& target);

} // namespace sightline
