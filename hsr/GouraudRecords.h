// The per-frame Gouraud records (#38) of the shown triangles: the builder behind
// gouraudTriangle / gouraudTriangles (declared in hsr/GouraudPixels.h, which the shading pass
// includes), and the one-at-a-time batch the lane version must equal.
//
// Why the lanes give the same bits: every operation of the scalar record is written out with
// explicit fused multiply-adds exactly where g++ contracted the plain glm expressions of the
// Release build before (read from its disassembly: the dot products as x·x' rounded then y·y'
// and z·z' fused in turn, core/math/Fma.h's fmaDot, n·w as y·y' rounded first, each cross
// product's components with one product rounded and the other fused, which one per component
// as the compiler chose), and
// nothing else is left that the compiler could contract: the remaining products feed only the
// addends of explicit fused operations, conversions or stores. With AVX-512 the batch runs 8
// triangles per pass in double lanes doing those very operations (divisions, square roots and
// floor included: all correctly rounded), selecting by masks where the scalar code branches,
// so the records (and every image) are the same bits as one at a time, with or without
// contraction and on any instruction set.
#pragma once

#include "hsr/GouraudPixels.h"

namespace sightline {

// out[i] = gouraudTriangle(*triangles[i], its barycentricGradients, colors[i], film,
// nearDistance) one triangle at a time: the reference gouraudTriangles must equal bit for bit
// (it is gouraudTriangles itself where AVX-512 is not compiled in).
void gouraudTrianglesScalar(const SceneTriangle* const* triangles, const Vec3f (*colors)[3],
                            int count, const FilmMapping& film, double nearDistance,
                            GouraudTriangle* out);

} // namespace sightline
