// tests/apps/command_line_test.cpp: what every app's command line shares (apps/cli), run on the built apps: no
// prefix guessing (an abbreviated flag is an error naming it, never taken for the flag it abbreviates).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <string>

#include "support/process.h"

namespace {

namespace fs = std::filesystem;

using Result = testing_support::ProcessResult;

fs::path scratch(const std::string& name) { return testing_support::freshFolder(fs::path(TEST_SCRATCH) / "command-line", name); }

// One app, its arguments, and what the one line on stderr must hold.
struct Case {
    const char* name;
    std::string binary;
    std::string arguments;
    std::string expected;
};

void PrintTo(const Case& c, std::ostream* out) { *out << c.name; }

class AbbreviatedFlag : public ::testing::TestWithParam<Case> {};

TEST_P(AbbreviatedFlag, IsRefusedNamingIt)
{
    const Case& c = GetParam();
    const fs::path dir = scratch(c.name);
    // A bound on the time: before, the abbreviation was taken for the flag and the command ran.
    const Result r = testing_support::runShell(dir, "timeout 120 " + c.binary + " " + c.arguments);
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(dir)) << "nothing is written";
}

INSTANTIATE_TEST_SUITE_P(
    EveryApp, AbbreviatedFlag,
    ::testing::Values(
        Case{"evolve-generation", EVOLVE_BIN, "--experiment layered --generation 5 --out out", "unrecognised option '--generation'"},
        Case{"evolve-gen", EVOLVE_BIN, "--experiment layered --gen 5 --dry-run", "unrecognised option '--gen'"},
        Case{"replay-trial", REPLAY_BIN, "--reference random --trial 2", "unrecognised option '--trial'"},
        Case{"report-trial", REPORT_BIN, "--trial 2 out", "unrecognised option '--trial'"},
        Case{"analyze-report", ANALYZE_BIN, "report --stud s --docs d --plan p", "unrecognised option '--stud'"},
        Case{"analyze-study-plan", ANALYZE_BIN, "study-plan plan.json --ou out", "unrecognised option '--ou'"},
        Case{"analyze-world", ANALYZE_BIN, "world --layout 5", "unrecognised option '--layout'"},
        Case{"analyze-task", ANALYZE_BIN, "task --experiment layered --trial 5", "unrecognised option '--trial'"},
        Case{"analyze-reference-search", ANALYZE_BIN, "reference-search --experiment layered --trial 5",
             "unrecognised option '--trial'"}),
    [](const ::testing::TestParamInfo<Case>& param) {
        std::string name = param.param.name;
        std::replace(name.begin(), name.end(), '-', '_');
        return name;
    });

} // namespace
