// The one error type for bad input: the message is a complete single line that names the
// file, the place (line:column or a JSON pointer) and what is wrong. The CLI prints it and
// exits with status 2.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sightline {

// `text` with every control character written as its JSON escape (\n, \r, \t, \u001b, ...),
// so a message quoting a key or value from the file stays on one line.
inline std::string escapeControlCharacters(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (const char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '\n') {
            out += "\\n";
        } else if (c == '\r') {
            out += "\\r";
        } else if (c == '\t') {
            out += "\\t";
        } else if (u < 0x20 || u == 0x7f) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(u));
            out += buf;
        } else {
            out += c;
        }
    }
    return out;
}

class InputError : public std::runtime_error {
public:
    explicit InputError(const std::string& message)
        : std::runtime_error(escapeControlCharacters(message)) {}
};

} // namespace sightline
