// A validator for bench/results.schema.json, the JSON Schema subset the schema uses (type,
// required, properties, additionalProperties, items, enum, minimum, maximum, pattern), shared by
// the tests of `sightline bench` output (tests/test_bench_output.cpp,
// tests/test_characterization.cpp).
#pragma once

#include "tests/CliRunner.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <regex>
#include <string>
#include <vector>

namespace sightline::test {

using nlohmann::json;

// Appends to `errors` every place where `value` breaks `schema` (a JSON Schema subset).
inline void validate(const json& schema, const json& value, const std::string& where,
                     std::vector<std::string>& errors) {
    if (schema.contains("type")) {
        const std::string type = schema["type"];
        const bool ok =
            (type == "object" && value.is_object()) || (type == "array" && value.is_array()) ||
            (type == "string" && value.is_string()) || (type == "boolean" && value.is_boolean()) ||
            (type == "number" && value.is_number()) ||
            (type == "integer" && value.is_number_integer());
        if (!ok) {
            errors.push_back(where + ": expected " + type + ", got " + value.dump());
            return;
        }
    }
    if (schema.contains("enum") &&
        std::find(schema["enum"].begin(), schema["enum"].end(), value) == schema["enum"].end()) {
        errors.push_back(where + ": " + value.dump() + " is not in " + schema["enum"].dump());
    }
    if (value.is_number()) {
        const double v = value.get<double>();
        if (!std::isfinite(v)) {
            errors.push_back(where + ": not finite");
        }
        if (schema.contains("minimum") && v < schema["minimum"].get<double>()) {
            errors.push_back(where + ": " + value.dump() + " < minimum");
        }
        if (schema.contains("maximum") && v > schema["maximum"].get<double>()) {
            errors.push_back(where + ": " + value.dump() + " > maximum");
        }
    }
    if (value.is_string() && schema.contains("pattern") &&
        !std::regex_search(value.get<std::string>(),
                           std::regex(schema["pattern"].get<std::string>()))) {
        errors.push_back(where + ": " + value.dump() + " does not match " +
                         schema["pattern"].dump());
    }
    if (value.is_object()) {
        for (const auto& key : schema.value("required", json::array())) {
            if (!value.contains(key.get<std::string>())) {
                errors.push_back(where + ": missing " + key.get<std::string>());
            }
        }
        if (schema.contains("properties")) {
            for (const auto& [key, sub] : schema["properties"].items()) {
                if (value.contains(key)) {
                    validate(sub, value[key], where + "/" + key, errors);
                }
            }
        }
        if (schema.contains("additionalProperties")) {
            for (const auto& [key, sub] : value.items()) {
                if (!schema.value("properties", json::object()).contains(key)) {
                    validate(schema["additionalProperties"], sub, where + "/" + key, errors);
                }
            }
        }
    }
    if (value.is_array() && schema.contains("items")) {
        for (std::size_t i = 0; i < value.size(); ++i) {
            validate(schema["items"], value[i], where + "/" + std::to_string(i), errors);
        }
    }
}

inline json loadSchema() {
    return json::parse(readText(std::string(SIGHTLINE_SOURCE_DIR) + "/bench/results.schema.json"));
}

inline std::string schemaErrors(const json& doc) {
    std::vector<std::string> errors;
    validate(loadSchema(), doc, "", errors);
    std::string all;
    for (const std::string& e : errors) {
        all += e + "\n";
    }
    return all;
}

} // namespace sightline::test
