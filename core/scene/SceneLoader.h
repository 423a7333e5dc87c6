// Reads sightline-scene/1 files (docs/scene-format.md) strictly: any problem is
// an InputError naming the file, the place and what is wrong; nothing is half-loaded.
#pragma once

#include "core/scene/Scene.h"

#include <filesystem>
#include <string_view>

namespace sightline {

// The largest image the loader accepts: a side of at most kMaxImageSide pixels and at most
// kMaxImagePixels in all, so a typo cannot make a renderer allocate terabytes.
constexpr int kMaxImageSide = 16384;
constexpr long long kMaxImagePixels = 8192LL * 8192LL;
// The widest vertical field of view in degrees: tan(fov_y / 2) must stay well inside float
// precision of the ray directions (just under 180 the forward part of every ray is lost).
constexpr double kMaxFovY = 179;
constexpr int kMaxTraceDepth = 64;

Scene loadScene(const std::filesystem::path& path);
// `text` is the contents of `path`; mesh files are looked up relative to path's directory.
Scene loadSceneFromText(std::string_view text, const std::filesystem::path& path);

// The checks on a camera that the loader applies; throws InputError at `pointer` of `file`.
void validateCamera(const CameraDesc& camera, const std::string& file, const std::string& pointer);

} // namespace sightline
