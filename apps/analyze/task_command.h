// apps/analyze/task_command.h: `analyze task` and `analyze reference-search`: flag parsing and printing over
// study/task_check.h and study/reference_search.h.
#pragma once

namespace analyze {

/// `analyze task ...` (argv[0] is "task"). Returns the exit status: 0 every applicable criterion passes, 1 some fail.
int taskCommand(int argc, const char* const* argv);

/// `analyze reference-search ...`: the search behind the searching and skirting references' weights.
int referenceSearchCommand(int argc, const char* const* argv);

}  // namespace analyze
