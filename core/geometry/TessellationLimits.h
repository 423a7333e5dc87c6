// Caps shared by every tessellator (the sphere grid of Tessellation.cpp and the quadric
// polygoniser), in a header of their own so neither includes the other.
#pragma once

#include <cstddef>

namespace sightline {

// The most triangles a sphere or quadric tessellation may produce. A chord error that would
// need more throws std::invalid_argument (for a sphere: below about 5e-6·radius).
constexpr std::size_t kMaxTessellationTriangles = 2'000'000;

} // namespace sightline
