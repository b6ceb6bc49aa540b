// cli/command_line.h: what the apps' command lines share: one parser style (no prefix guessing), strict seeds.
#pragma once

#include <cstdint>
#include <string>

#include <boost/program_options.hpp>

namespace cli {

/// Boost's default style without prefix guessing, so `--trial 2` is not taken for `--trials 2`: a flag that
/// is abbreviated or unknown is an error naming it ("unrecognised option '--trial'").
int style();

/// Parses argv (argv[0] is the program) into `vm` with style() and the given positional arguments; does not
/// notify. Throws boost::program_options errors, as the apps' own parsers did.
void store(int argc, const char* const* argv, const boost::program_options::options_description& options,
           boost::program_options::variables_map& vm,
           const boost::program_options::positional_options_description& positional = {});

/// `text` as a seed: a whole number from 0 to 18446744073709551615, digits only. Throws common::Error
/// "<flag> <text>: expected a whole number from 0 to 18446744073709551615" otherwise (Boost's own
/// conversion takes `-1` for 2^64 - 1).
std::uint64_t parseSeed(const std::string& flag, const std::string& text);

/// The value of a seed flag `flag` (e.g. "--seed"): read as text and stored into `*target` by parseSeed when
/// the parsed flags are notified (po::notify). `target` must outlive the notification.
boost::program_options::typed_value<std::string>* seedValue(const std::string& flag, std::uint64_t* target);

/// `status`, or 2 with one line on stderr ("APP: cannot write standard output: No space left on device") if
/// anything written to standard output was lost (a full disk, a closed descriptor): what every app's main
/// returns, so `evolve --list > /dev/full` is not a success. Flushes std::cout and stdout first.
int withStandardOutputChecked(const char* app, int status);

/// What every app's main does when an allocation failed (std::bad_alloc, caught before std::exception): one
/// line on stderr, "APP: out of memory (...)", without allocating, and 2 to return.
int outOfMemory(const char* app);

}  // namespace cli
