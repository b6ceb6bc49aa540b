// apps/cli/src/command_line.cpp: the shared parser style and strict seeds (see cli/command_line.h).
#include "cli/command_line.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>

#include "common/error.h"

namespace cli {

namespace po = boost::program_options;

int style() { return po::command_line_style::default_style & ~po::command_line_style::allow_guessing; }

void store(int argc, const char* const* argv, const po::options_description& options, po::variables_map& vm,
           const po::positional_options_description& positional)
{
    po::store(po::command_line_parser(argc, argv).options(options).positional(positional).style(style()).run(), vm);
}

std::uint64_t parseSeed(const std::string& flag, const std::string& text)
{
    constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
    const auto refuse = [&] {
        return common::Error(flag + " " + text + ": expected a whole number from 0 to " + std::to_string(kMax));
    };
    if (text.empty() || text.size() > 20 || text.find_first_not_of("0123456789") != std::string::npos) throw refuse();
    std::uint64_t value = 0;
    for (const char c : text) {
        const auto digit = static_cast<std::uint64_t>(c - '0');
        if (value > (kMax - digit) / 10) throw refuse();
        value = value * 10 + digit;
    }
    return value;
}

po::typed_value<std::string>* seedValue(const std::string& flag, std::uint64_t* target)
{
    return po::value<std::string>()->value_name("S")->notifier(
        [flag, target](const std::string& text) { *target = parseSeed(flag, text); });
}

int withStandardOutputChecked(const char* app, int status)
{
    errno = 0;
    std::cout.flush();  // synced with stdio: this is where a buffered write fails
    const bool streamFailed = std::cout.fail();
    const bool flushFailed = std::fflush(stdout) != 0;
    const int error = errno;
    if (!streamFailed && !flushFailed && !std::ferror(stdout)) return status;
    std::fprintf(stderr, "%s: cannot write standard output%s%s\n", app, error != 0 ? ": " : "",
                 error != 0 ? std::strerror(error) : "");
    return 2;
}

int outOfMemory(const char* app)
{
    // fprintf of fixed text: no allocation, so the message is printed even with no memory left.
    std::fprintf(
        stderr,
        "%s: out of memory (an allocation failed: the input asks for more than the memory this process may use; "
        "see the limits of a file's size and of each setting in docs/RELIABILITY.md)\n",
        app);
    return 2;
}

}  // namespace cli
