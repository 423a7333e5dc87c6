// Strict, pointer-tracking access to a parsed JSON document. Every accessor either returns a
// valid value or throws InputError naming the file, the JSON pointer and the problem, so the
// scene loader reads like the format's grammar and never forgets a check.
#pragma once

#include "core/math/Math.h"
#include "core/scene/SceneError.h"

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>
#include <string_view>

namespace sightline {

class JsonNode {
public:
    JsonNode(const nlohmann::json& value, std::string pointer, const std::string& file)
        : m_value(&value), m_pointer(std::move(pointer)), m_file(&file) {}

    const std::string& pointer() const { return m_pointer; }
    const nlohmann::json& raw() const { return *m_value; }
    [[noreturn]] void fail(const std::string& problem) const;

    bool isObject() const { return m_value->is_object(); }
    bool isArray() const { return m_value->is_array(); }
    bool isNumber() const { return m_value->is_number(); }

    // Object access. `expectObject` also rejects every key not in `allowed`.
    void expectObject(std::initializer_list<std::string_view> allowed) const;
    bool has(std::string_view key) const;
    JsonNode at(std::string_view key) const; // required member
    JsonNode element(std::size_t index) const;
    std::size_t arraySize() const; // the node must be an array

    // Scalars. Numbers must be finite and of magnitude ≤ 1e30 so that float arithmetic on them
    // stays finite too.
    double number() const;
    double numberIn(double lo, double hi, bool loOpen = false, bool hiOpen = false) const;
    long long integerIn(long long lo, long long hi) const;
    bool boolean() const;
    std::string string() const;
    Vec3d vec3() const;

    // Optional members with defaults.
    double number(std::string_view key, double fallback) const {
        return has(key) ? at(key).number() : fallback;
    }
    Vec3d vec3(std::string_view key, const Vec3d& fallback) const {
        return has(key) ? at(key).vec3() : fallback;
    }

private:
    std::string typeName() const;

    const nlohmann::json* m_value;
    std::string m_pointer;
    const std::string* m_file;
};

// Escapes a key for a JSON pointer (RFC 6901): '~' → "~0", '/' → "~1".
std::string escapePointerToken(std::string_view key);

// Parses `text` (the contents of `file`), turning syntax errors into InputError
// "file:line:column: problem".
nlohmann::json parseJsonText(std::string_view text, const std::string& file);

} // namespace sightline
