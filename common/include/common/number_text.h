// common/number_text.h: the one way numbers become text: shortest exact, fixed decimals, or significant digits.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <system_error>

namespace common {

/// The shortest text that reads back as exactly `value` (std::to_chars): 0.1 prints as 0.1, not
/// 0.10000000000000001, and no bit is lost; "nan" (any NaN), "inf", "-inf" otherwise.
inline std::string shortestNumber(double value)
{
    if (std::isnan(value)) return "nan";
    char text[32];
    const std::to_chars_result result = std::to_chars(text, text + sizeof text, value);
    return result.ec == std::errc() ? std::string(text, result.ptr) : std::string("?");
}

/// `value` with `decimals` digits after the point, as printf's "%.*f" (rounded to nearest; "nan" or "-nan", "inf",
/// "-inf" for the non-finite, which callers that show a dash test first).
inline std::string fixedNumber(double value, int decimals)
{
    char text[400];  // %f of the largest double has 309 digits before the point
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
    return text;
}

/// `value` in exponent form with `digits` digits after the point, as printf's "%.*e": 2.5e-04.
inline std::string scientificNumber(double value, int digits)
{
    char text[64];
    std::snprintf(text, sizeof text, "%.*e", digits, value);
    return text;
}

/// `value` with at most `digits` significant digits, as printf's "%.*g" (and a default std::ostream, digits 6):
/// 1e-05, 0.25, 123457.
inline std::string significantNumber(double value, int digits)
{
    char text[64];
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    return text;
}

/// significantNumber, but the non-finite as "nan" (any NaN), "inf" and "-inf", the words CSV files and the study's
/// texts read back.
inline std::string significantOrWord(double value, int digits)
{
    if (std::isnan(value)) return "nan";
    if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
    return significantNumber(value, digits);
}

/// fixedNumber, but the non-finite as significantOrWord gives them.
inline std::string fixedOrWord(double value, int decimals)
{
    return std::isfinite(value) ? fixedNumber(value, decimals) : significantOrWord(value, 0);
}

}  // namespace common
