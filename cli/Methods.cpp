#include "cli/Methods.h"

#include "raytrace/WhittedRenderer.h"

namespace sightline {

const std::vector<MethodInfo>& methods() {
    static const std::vector<MethodInfo> list = {
        {"raytrace",
         "Whitted ray tracer, native intersector (--rt-path fast: BVH; seed: the notes' #36 "
         "method)",
         [](const MethodOptions& o) {
             return std::make_unique<WhittedRenderer>(parseTracePath(o.rtPath));
         }},
        {"raytrace-embree",
         "the same Whitted renderer and shading, every ray answered by Intel Embree 3 (AVX2)",
         [](const MethodOptions&) { return std::make_unique<WhittedRenderer>(TracePath::Embree); }},
    };
    return list;
}

const MethodInfo* findMethod(std::string_view name) {
    for (const MethodInfo& m : methods()) {
        if (name == m.name) {
            return &m;
        }
    }
    return nullptr;
}

} // namespace sightline
