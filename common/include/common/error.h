// common/error.h: the one exception type for user errors (bad files, flags, configs).
#pragma once

#include <new>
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

/// Re-throws `e` with `context` prepended ("context: message"), so a parse error carries its path. An
/// allocation failure stays std::bad_alloc, so the app's main reports it as such ("out of memory").
[[noreturn]] inline void rethrowWithContext(const std::string& context, const std::exception& e)
{
    if (const auto* failed = dynamic_cast<const std::bad_alloc*>(&e)) throw *failed;
    throw Error(context + ": " + e.what());
}

}  // namespace common
