// tests/fuzz/fuzz_common.h: what every libFuzzer target shares: the input as text, and the rule that a
// parser may only ever reject input with common::Error (any other exception, crash or sanitizer report
// is a finding).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "common/error.h"

namespace fuzz {

/// The fuzzer's bytes as a string (they need not be UTF-8 or NUL-free).
inline std::string text(const std::uint8_t* data, std::size_t size)
{
    return std::string(reinterpret_cast<const char*>(data), size);
}

/// Aborts (a libFuzzer crash, with the input saved) when a property that must hold does not.
inline void require(bool condition, const char* what)
{
    if (condition) return;
    std::fprintf(stderr, "fuzz property violated: %s\n", what);
    std::abort();
}

/// Runs `body`; a common::Error is a clean rejection (its message must not be empty), anything else
/// escapes and crashes the target. Returns true when `body` completed without an error.
template <typename Body>
bool accepts(Body&& body)
{
    try {
        body();
        return true;
    } catch (const common::Error& e) {
        require(e.what()[0] != '\0', "a rejection has an empty message");
        return false;
    }
}

}  // namespace fuzz
