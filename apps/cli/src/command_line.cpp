// apps/cli/src/command_line.cpp: the shared parser style (see cli/command_line.h).
#include "cli/command_line.h"

namespace cli {

namespace po = boost::program_options;

int style() { return po::command_line_style::default_style & ~po::command_line_style::allow_guessing; }

void store(int argc, const char* const* argv, const po::options_description& options, po::variables_map& vm,
           const po::positional_options_description& positional)
{
    po::store(po::command_line_parser(argc, argv).options(options).positional(positional).style(style()).run(), vm);
}

} // namespace cli
