// common/error.h: the one exception type for user errors (bad files, flags, configs).
#pragma once

#include <stdexcept>
#include <string>

namespace common {

/// A user error: bad input, an unsatisfiable config, an unwritable file. The message names the
/// file, field or flag and what was expected; apps print it on one line and exit with status 2.
/// Programmer errors are asserts, not Errors.
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Re-throws `e` with `context` prepended ("context: message"), so a parse error carries its path.
[[noreturn]] inline void rethrowWithContext(const std::string& context, const std::exception& e)
{
    throw Error(context + ": " + e.what());
}

} // namespace common
