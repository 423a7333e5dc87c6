// The test of two pipeline runs giving the same triangles: every projected triangle's source,
// raster vertices, depth plane, object and material bit for bit, in the same order (the SIMD
// stages against the scalar loops, a soup against its mesh).
#pragma once

#include "hsr/PolygonPipeline.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <string>
#include <vector>

namespace sightline {

// Two lists of projected triangles, element by element.
inline void expectSameProjected(const std::vector<ProjectedTriangle>& expected,
                                const std::vector<ProjectedTriangle>& got,
                                const std::string& what) {
    ASSERT_EQ(got.size(), expected.size()) << what;
    for (std::size_t i = 0; i < got.size(); ++i) {
        const ProjectedTriangle& e = expected[i];
        const ProjectedTriangle& g = got[i];
        ASSERT_EQ(g.source, e.source) << what << " " << i;
        for (int k = 0; k < 3; ++k) {
            ASSERT_EQ(g.raster[k], e.raster[k]) << what << " " << i;
        }
        ASSERT_EQ(g.invZ.a, e.invZ.a) << what << " " << i;
        ASSERT_EQ(g.invZ.b, e.invZ.b) << what << " " << i;
        ASSERT_EQ(g.invZ.c, e.invZ.c) << what << " " << i;
        ASSERT_EQ(g.objectId, e.objectId) << what << " " << i;
        ASSERT_EQ(g.material, e.material) << what << " " << i;
    }
}

// Two pipeline runs: their stored triangles, and `got`'s packed sources against them.
inline void expectSameTriangles(const PolygonPipeline& expected, const PolygonPipeline& got,
                                const std::string& what) {
    expectSameProjected(expected.triangles(), got.triangles(), what);
    ASSERT_EQ(got.sources().size(), expected.triangles().size()) << what;
    for (std::size_t i = 0; i < got.sources().size(); ++i) {
        ASSERT_EQ(got.sources()[i], expected.triangles()[i].source) << what << " " << i;
    }
}

} // namespace sightline
