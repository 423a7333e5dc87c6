// The test of two pipeline runs giving the same triangles: every projected triangle's source,
// raster vertices, depth plane, object and material bit for bit, in the same order (the SIMD
// stages against the scalar loops, a soup against its mesh).
#pragma once

#include "hsr/PolygonPipeline.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <string>

namespace sightline {

inline void expectSameTriangles(const PolygonPipeline& expected, const PolygonPipeline& got,
                                const std::string& what) {
    ASSERT_EQ(got.triangles().size(), expected.triangles().size()) << what;
    for (std::size_t i = 0; i < got.triangles().size(); ++i) {
        const ProjectedTriangle& e = expected.triangles()[i];
        const ProjectedTriangle& g = got.triangles()[i];
        ASSERT_EQ(g.source, e.source) << what << " " << i;
        ASSERT_EQ(got.sources()[i], e.source) << what << " " << i;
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

} // namespace sightline
