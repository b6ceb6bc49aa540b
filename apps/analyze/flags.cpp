// apps/analyze/flags.cpp: the subcommands' flag parsing.
#include "flags.h"

#include <string>

#include "cli/command_line.h"
#include "common/error.h"

namespace analyze {

namespace po = boost::program_options;

bool parseFlags(const po::options_description& flags, int argc, const char* const* argv, po::variables_map& vm,
                const char* what, const po::positional_options_description& positional)
{
    try {
        cli::store(argc, argv, flags, vm, positional);
        if (vm.count("help")) return true;
        po::notify(vm);
    } catch (const po::error& e) {
        throw common::Error(std::string(what) + ": " + e.what());
    }
    return false;
}

}  // namespace analyze
