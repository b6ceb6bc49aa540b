// apps/analyze/flags.h: one way every analyze subcommand parses its flags.
#pragma once

#include <boost/program_options.hpp>

namespace analyze {

/// Parses a subcommand's flags with the apps' one style (cli::store) and notifies unless --help was given.
/// Boost errors become common::Error "<what>: ...". Returns true when --help was asked for.
bool parseFlags(const boost::program_options::options_description& flags, int argc, const char* const* argv,
                boost::program_options::variables_map& vm, const char* what,
                const boost::program_options::positional_options_description& positional = {});

}  // namespace analyze
