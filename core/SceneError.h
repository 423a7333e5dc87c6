// The one error type for bad input: the message is a complete single line that names the
// file, the place (line:column or a JSON pointer) and what is wrong. The CLI prints it and
// exits with status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace sightline {

class InputError : public std::runtime_error {
public:
    explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

} // namespace sightline
