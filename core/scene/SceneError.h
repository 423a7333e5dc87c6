// The one error type for bad input: the message is a complete single line that names the
// file, the place (line:column or a JSON pointer) and what is wrong. The CLI prints it and
// exits with status 2.
#pragma once

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sightline {

// The longest error line: the file, the place and the problem fit in far less, and a 10 MB key
// quoted in a message would otherwise make it 10 MB long.
constexpr std::size_t kMaxErrorBytes = 1024;
constexpr std::size_t kMaxErrorWordBytes = 200;

// Length in bytes of the valid UTF-8 sequence at `text[i]`, or 0 if none starts there.
inline std::size_t utf8SequenceLength(std::string_view text, std::size_t i) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(i);
    std::size_t length = 0;
    unsigned char lo = 0x80, hi = 0xbf; // the range of the second byte (no overlongs, surrogates)
    if (lead < 0x80) {
        return 1;
    } else if (lead >= 0xc2 && lead <= 0xdf) {
        length = 2;
    } else if (lead >= 0xe0 && lead <= 0xef) {
        length = 3;
        lo = lead == 0xe0 ? 0xa0 : 0x80;
        hi = lead == 0xed ? 0x9f : 0xbf;
    } else if (lead >= 0xf0 && lead <= 0xf4) {
        length = 4;
        lo = lead == 0xf0 ? 0x90 : 0x80;
        hi = lead == 0xf4 ? 0x8f : 0xbf;
    } else {
        return 0;
    }
    if (i + length > text.size() || byte(i + 1) < lo || byte(i + 1) > hi) {
        return 0;
    }
    for (std::size_t k = 2; k < length; ++k) {
        if (byte(i + k) < 0x80 || byte(i + k) > 0xbf) {
            return 0;
        }
    }
    return length;
}

// `text` cut at the middle to at most about `limit` bytes (the start and the end kept, with a
// note of how much went), never inside a UTF-8 sequence.
inline std::string cutMiddle(std::string_view text, std::size_t limit) {
    if (text.size() <= limit) {
        return std::string(text);
    }
    const auto continuation = [&](std::size_t k) {
        return k < text.size() && (static_cast<unsigned char>(text[k]) & 0xc0) == 0x80;
    };
    std::size_t head = limit * 3 / 4, tail = text.size() - limit / 4;
    while (head > 0 && continuation(head)) {
        --head;
    }
    while (continuation(tail)) {
        ++tail;
    }
    return std::string(text.substr(0, head)) + "[... " + std::to_string(tail - head) +
           " bytes cut ...]" + std::string(text.substr(tail));
}

// `text` made safe for one line of a terminal: every control character written as its JSON
// escape (\n, \r, \t, \u001b, ...), every byte that is not valid UTF-8 as \xNN, every word
// (a run without blanks: a quoted key, a JSON pointer) longer than kMaxErrorWordBytes cut in
// its middle, and the whole cut to about kMaxErrorBytes: the start names the file and the
// place, the end says the problem. At most 6 x (kMaxErrorBytes + 64) bytes come out.
inline std::string escapeControlCharacters(std::string_view text) {
    std::string words;
    for (std::size_t i = 0; i < text.size();) {
        std::size_t end = text.find(' ', i);
        end = end == std::string_view::npos ? text.size() : end + 1;
        words += cutMiddle(text.substr(i, end - i), kMaxErrorWordBytes);
        i = end;
    }
    const std::string shortened = cutMiddle(words, kMaxErrorBytes);
    std::string out;
    out.reserve(shortened.size() + 16);
    for (std::size_t i = 0; i < shortened.size();) {
        const char c = shortened[i];
        const auto u = static_cast<unsigned char>(c);
        const std::size_t length = utf8SequenceLength(shortened, i);
        char buf[8];
        if (c == '\n') {
            out += "\\n";
        } else if (c == '\r') {
            out += "\\r";
        } else if (c == '\t') {
            out += "\\t";
        } else if (u < 0x20 || u == 0x7f) {
            std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(u));
            out += buf;
        } else if (length == 0) {
            std::snprintf(buf, sizeof buf, "\\x%02x", unsigned(u));
            out += buf;
        } else {
            out.append(shortened.data() + i, length);
            i += length;
            continue;
        }
        ++i;
    }
    return out;
}

class InputError : public std::runtime_error {
public:
    explicit InputError(const std::string& message)
        : std::runtime_error(escapeControlCharacters(message)) {}
};

} // namespace sightline
