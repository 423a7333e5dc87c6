#include "core/scene/JsonReader.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <vector>

namespace sightline {

namespace {

constexpr double kMaxMagnitude = 1e30;

// 1-based line and column of byte offset `offset` (0-based) in `text`.
std::string lineColumn(std::string_view text, std::size_t offset) {
    offset = std::min(offset, text.size());
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < offset; ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return std::to_string(line) + ":" + std::to_string(column);
}

// nlohmann's messages start with "[json.exception.…] parse error at line L, column C: ";
// the place is printed our way, so keep only the problem.
std::string problemOf(const std::string& what) {
    const std::size_t colon = what.find(": ");
    std::string problem = colon == std::string::npos ? what : what.substr(colon + 2);
    std::replace(problem.begin(), problem.end(), '\n', ' ');
    return problem;
}

// Finds where a number literal that overflowed stands, for a line:column: the first
// occurrence of `token` outside string literals (the parser stopped at the first number that
// overflowed, and an equal literal before it would have overflowed too).
std::size_t findNumberToken(std::string_view text, std::string_view token) {
    auto numberChar = [](char c) {
        return std::isalnum((unsigned char)c) || c == '.' || c == '-' || c == '+';
    };
    bool inString = false;
    for (std::size_t pos = 0; pos < text.size(); ++pos) {
        const char c = text[pos];
        if (inString) {
            if (c == '\\') {
                ++pos; // skip the escaped character
            } else if (c == '"') {
                inString = false;
            }
            continue;
        }
        if (c == '"') {
            inString = true;
            continue;
        }
        const std::size_t end = pos + token.size();
        if (!token.empty() && text.compare(pos, token.size(), token) == 0 &&
            (pos == 0 || !numberChar(text[pos - 1])) &&
            (end >= text.size() || !numberChar(text[end]))) {
            return pos;
        }
    }
    return 0;
}

// Duplicate keys: nlohmann keeps the last one silently, so the parser's callback tracks the keys
// of every open object and the JSON pointer of the value being parsed.
class DuplicateKeyCheck {
public:
    explicit DuplicateKeyCheck(const std::string& file) : m_file(file) {}

    bool operator()(int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
        using Event = nlohmann::json::parse_event_t;
        switch (event) {
        case Event::object_start:
        case Event::array_start:
            m_frames.push_back({event == Event::object_start, {}, 0, {}});
            break;
        case Event::key: {
            Frame& top = m_frames.back();
            top.key = parsed.get<std::string>();
            if (!top.keys.insert(top.key).second) {
                throw InputError(m_file + ": " + pointer() + ": duplicate key '" + top.key +
                                 "' (each key may appear once in an object)");
            }
            break;
        }
        case Event::object_end:
        case Event::array_end:
            m_frames.pop_back();
            [[fallthrough]];
        case Event::value:
            if (!m_frames.empty() && !m_frames.back().object) {
                ++m_frames.back().index;
            }
            break;
        }
        return true;
    }

private:
    struct Frame {
        bool object;
        std::string key;   // object: the key whose value is being parsed
        std::size_t index; // array: the element being parsed
        std::set<std::string> keys;
    };

    std::string pointer() const {
        std::string out;
        for (const Frame& f : m_frames) {
            out += "/" + (f.object ? escapePointerToken(f.key) : std::to_string(f.index));
        }
        return out;
    }

    const std::string& m_file;
    std::vector<Frame> m_frames;
};

} // namespace

std::string escapePointerToken(std::string_view key) {
    std::string out;
    for (char c : key) {
        if (c == '~') {
            out += "~0";
        } else if (c == '/') {
            out += "~1";
        } else {
            out += c;
        }
    }
    return out;
}

nlohmann::json parseJsonText(std::string_view text, const std::string& file) {
    if (std::all_of(text.begin(), text.end(),
                    [](char c) { return std::isspace((unsigned char)c); })) {
        throw InputError(file + ":1:1: the file is empty (expected a JSON object)");
    }
    // A NUL byte ends the text for many readers (and nlohmann stops there): everything after it
    // would be ignored silently.
    if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos) {
        throw InputError(file + ":" + lineColumn(text, nul) +
                         ": a NUL byte in the file (a scene file is UTF-8 JSON text)");
    }
    try {
        return nlohmann::json::parse(text.begin(), text.end(), DuplicateKeyCheck(file));
    } catch (const nlohmann::json::parse_error& e) {
        // e.byte is 1-based: the character at which parsing stopped.
        const std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
        throw InputError(file + ":" + lineColumn(text, offset) +
                         ": syntax error: " + problemOf(e.what()));
    } catch (const nlohmann::json::out_of_range& e) {
        // Number overflow (id 406): the message quotes the literal, e.g. "parsing '1e400'".
        const std::string what = e.what();
        const std::size_t open = what.find('\'');
        const std::size_t close = what.rfind('\'');
        std::string token;
        if (open != std::string::npos && close > open) {
            token = what.substr(open + 1, close - open - 1);
        }
        throw InputError(file + ":" + lineColumn(text, findNumberToken(text, token)) + ": number " +
                         token + " overflows to infinity");
    }
}

void JsonNode::fail(const std::string& problem) const {
    throw InputError(*m_file + ": " + (m_pointer.empty() ? "/" : m_pointer) + ": " + problem);
}

std::string JsonNode::typeName() const {
    switch (m_value->type()) {
    case nlohmann::json::value_t::null:
        return "null";
    case nlohmann::json::value_t::boolean:
        return "a boolean";
    case nlohmann::json::value_t::string:
        return "a string";
    case nlohmann::json::value_t::array:
        return "an array";
    case nlohmann::json::value_t::object:
        return "an object";
    default:
        return "a number";
    }
}

void JsonNode::expectObject(std::initializer_list<std::string_view> allowed) const {
    if (!m_value->is_object()) {
        fail("expected an object, got " + typeName());
    }
    for (const auto& item : m_value->items()) {
        if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
            std::string expected;
            for (std::string_view k : allowed) {
                expected += (expected.empty() ? "" : ", ") + std::string(k);
            }
            JsonNode(item.value(), m_pointer + "/" + escapePointerToken(item.key()), *m_file)
                .fail("unknown key '" + item.key() + "' (expected one of: " + expected + ")");
        }
    }
}

bool JsonNode::has(std::string_view key) const {
    return m_value->is_object() && m_value->contains(key);
}

JsonNode JsonNode::at(std::string_view key) const {
    if (!m_value->is_object()) {
        fail("expected an object, got " + typeName());
    }
    const auto it = m_value->find(key);
    if (it == m_value->end()) {
        fail("missing required field '" + std::string(key) + "'");
    }
    return {*it, m_pointer + "/" + escapePointerToken(key), *m_file};
}

std::size_t JsonNode::arraySize() const {
    if (!m_value->is_array()) {
        fail("expected an array, got " + typeName());
    }
    return m_value->size();
}

JsonNode JsonNode::element(std::size_t index) const {
    return {(*m_value)[index], m_pointer + "/" + std::to_string(index), *m_file};
}

double JsonNode::number() const {
    if (!m_value->is_number()) {
        fail("expected a number, got " + typeName());
    }
    const double v = m_value->get<double>();
    if (!std::isfinite(v) || std::abs(v) > kMaxMagnitude) {
        fail("number out of range (magnitude must be at most 1e30)");
    }
    return v;
}

double JsonNode::numberIn(double lo, double hi, bool loOpen, bool hiOpen) const {
    const double v = number();
    const bool below = loOpen ? !(v > lo) : !(v >= lo);
    const bool above = hiOpen ? !(v < hi) : !(v <= hi);
    if (below || above) {
        auto fmt = [](double x) {
            nlohmann::json j = x;
            return j.dump();
        };
        const std::string range = std::string(loOpen ? "(" : "[") + fmt(lo) + ", " +
                                  (std::isinf(hi) ? std::string("inf") : fmt(hi)) +
                                  (hiOpen ? ")" : "]");
        fail("value " + fmt(v) + " is outside " + range);
    }
    return v;
}

long long JsonNode::integerIn(long long lo, long long hi) const {
    if (!m_value->is_number()) {
        fail("expected an integer, got " + typeName());
    }
    // Compared as doubles so that huge or unsigned literals are range errors, not wrap-arounds;
    // the bounds used here are far below 2^53.
    const double v = m_value->get<double>();
    if (!std::isfinite(v) || v != std::floor(v)) {
        fail("expected an integer, got " + m_value->dump());
    }
    if (v < double(lo) || v > double(hi)) {
        fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
             "], got " + m_value->dump());
    }
    return (long long)v;
}

bool JsonNode::boolean() const {
    if (!m_value->is_boolean()) {
        fail("expected true or false, got " + typeName());
    }
    return m_value->get<bool>();
}

std::string JsonNode::string() const {
    if (!m_value->is_string()) {
        fail("expected a string, got " + typeName());
    }
    return m_value->get<std::string>();
}

Vec3d JsonNode::vec3() const {
    if (!m_value->is_array() || m_value->size() != 3) {
        fail(m_value->is_array() ? "expected 3 numbers, got " + std::to_string(m_value->size())
                                 : "expected an array of 3 numbers, got " + typeName());
    }
    return {element(0).number(), element(1).number(), element(2).number()};
}

} // namespace sightline
