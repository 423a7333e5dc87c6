// The generated scene of the depth and coherence sweeps (`sightline bench --sweep depth=LO..HI`,
// `--sweep coherence=LO..HI`): N triangles in D layers parallel to the image plane, each layer
// cut exactly to the view's frustum at its depth and tiled without gap or overlap, so every
// pixel centre lies in exactly D triangles: the mean depth complexity over the view is D by
// construction (Sutherland, Sproull and Schumacker's depth complexity, the overlap #1's
// hidden-surface methods must resolve). Each triangle's projected area is then, on average,
// W·H·D / N pixels: with N fixed, D moves the depth complexity; with D fixed, N moves the size
// of the polygons (few large or many small: the coherence a scanline or area method exploits).
#pragma once

#include "core/scene/Scene.h"

namespace sightline {

// The scene's layers: kLayerNear (layer 0, nearest the eye) to kLayerFar (layer D − 1) in z,
// the camera at (0, 0, kLayerEyeZ) looking at +z with fov_y 45°.
constexpr double kLayerEyeZ = -3;
constexpr double kLayerNear = 0;
constexpr double kLayerFar = 1;

// N triangles (one mesh object, each facing the eye) in `depth` layers: layer l holds
// N / depth triangles, plus one for l < N mod depth, in horizontal bands whose triangles
// alternate between the band's top and bottom edges. Needs N >= 2·depth >= 2; throws InputError
// naming --sweep otherwise. Deterministic (no randomness).
Scene generateLayerScene(long long triangles, int depth, int width, int height);

// The triangle count of a coherence sweep's point: the mean projected area `pixelsPerTriangle`
// at depth complexity `depth` over a width × height view, round(W·H·D / s), at least 2·depth.
long long layerTrianglesFor(double pixelsPerTriangle, int depth, int width, int height);

} // namespace sightline
