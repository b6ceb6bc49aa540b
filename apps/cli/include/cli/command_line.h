// cli/command_line.h: what the apps' command lines share: one parser style (no prefix guessing).
#pragma once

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

} // namespace cli
