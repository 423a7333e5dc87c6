// Explicit fused multiply-adds for the scalar shading code that SIMD lanes must equal bit for
// bit (hsr/LaneMath.h, hsr/GouraudRecords.cpp), at any optimisation level.
//
// Why: with FMA in the instruction set, g++ -O3 contracts a·b + c into one fused
// multiply-add (rounded once) wherever it sees fit, and -O0 never does (rounded twice). Lanes
// written with explicit fused intrinsics therefore equalled the plain scalar expressions only
// in the optimised build, and only as long as the compiler kept choosing the same contractions.
// Written with std::fma (one rounding, IEEE 754's fusedMultiplyAdd, in every build and on any
// instruction set) and with unfused() where the lanes round the product first, the scalar
// code does the lanes' operations by construction. Each helper fixes the order in which the
// operations happen; the results are what g++ -O3 made of the former glm expressions (so the
// Release images did not change).
#pragma once

#include "core/math/Math.h"

#include <cmath>

namespace sightline {

// a·b rounded on its own, as a value no later add can absorb into a fused multiply-add: the
// barrier keeps the compiler from contracting `unfused(a * b) + c` (and it changes no bit).
inline float unfused(float product) {
    return __builtin_assoc_barrier(product);
}

// The dot product a·b as x·x' rounded, then y·y' and z·z' fused in turn (the order glm::dot
// adds in, and how g++ contracts it): fma(z, z', fma(y, y', x·x')).
inline float fmaDot(const Vec3f& a, const Vec3f& b) {
    return std::fma(a.z, b.z, std::fma(a.y, b.y, a.x * b.x));
}
inline double fmaDot(const Vec3d& a, const Vec3d& b) {
    return std::fma(a.z, b.z, std::fma(a.y, b.y, a.x * b.x));
}

// |v| = sqrt(fmaDot(v, v)) (glm::length's operations, fused as above).
inline float fmaLength(const Vec3f& v) {
    return std::sqrt(fmaDot(v, v));
}

// a·b + c per component, each rounded once.
inline Vec3f fmaAdd(const Vec3f& a, const Vec3f& b, const Vec3f& c) {
    return Vec3f(std::fma(a.x, b.x, c.x), std::fma(a.y, b.y, c.y), std::fma(a.z, b.z, c.z));
}

// s·a − b per component, each rounded once.
inline Vec3f fmaSub(float s, const Vec3f& a, const Vec3f& b) {
    return Vec3f(std::fma(s, a.x, -b.x), std::fma(s, a.y, -b.y), std::fma(s, a.z, -b.z));
}

} // namespace sightline
