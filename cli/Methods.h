// The visible-surface methods the CLI and the benchmark harness can run, by name
// (INTERFACES.md, `--method`). The CLI is the one place that links both raytrace/ and hsr/.
#pragma once

#include "core/render/Renderer.h"

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace sightline {

// The flags of `render` and `bench` that belong to one method or one family of methods; each
// method's factory takes what concerns it and ignores the rest.
struct MethodOptions {
    std::string rtPath = "fast"; // the ray tracer's intersection path: fast, seed or embree
};

struct MethodInfo {
    const char* name;
    const char* description;
    std::function<std::unique_ptr<Renderer>(const MethodOptions&)> create;
};

const std::vector<MethodInfo>& methods();
// nullptr for an unknown name.
const MethodInfo* findMethod(std::string_view name);

} // namespace sightline
