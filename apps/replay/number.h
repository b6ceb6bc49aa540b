// apps/replay/number.h: numbers as replay prints them, in their shortest exact form.
#pragma once

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>

namespace replay {

/// The shortest text that reads back as exactly `value` (std::to_chars): 0.1 prints as 0.1, not
/// 0.10000000000000001, and no bit is lost; "nan", "inf", "-inf" otherwise.
inline std::string shortestNumber(double value)
{
    if (std::isnan(value)) return "nan";
    char text[32];
    const std::to_chars_result result = std::to_chars(text, text + sizeof text, value);
    return result.ec == std::errc() ? std::string(text, result.ptr) : std::string("?");
}

} // namespace replay
