// The visible-surface methods the CLI and the benchmark harness can run, by name
// (INTERFACES.md, `--method`). The CLI is the one place that links both raytrace/ and hsr/.
#pragma once

#include "core/Renderer.h"

#include <functional>
#include <memory>
#include <string_view>
#include <vector>

namespace sightline {

struct MethodInfo {
    const char* name;
    const char* description;
    std::function<std::unique_ptr<Renderer>()> create;
};

const std::vector<MethodInfo>& methods();
// nullptr for an unknown name.
const MethodInfo* findMethod(std::string_view name);

} // namespace sightline
