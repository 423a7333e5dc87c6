#include "cli/Methods.h"

#include "raytrace/PrimaryCaster.h"

namespace sightline {

const std::vector<MethodInfo>& methods() {
    static const std::vector<MethodInfo> list = {
        {"raytrace",
         "ray caster, native intersector: primary rays, ambient + Lambert (the Whitted tracer "
         "replaces it)",
         [] { return std::make_unique<PrimaryCaster>(); }},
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
