// tests/apps/command_line_test.cpp: what every app's command line shares (apps/cli): seeds parsed strictly, and,
// run on the built apps, --version (the version and the commit of the build), no prefix guessing (an
// abbreviated flag is an error naming it, never taken for the flag it abbreviates) and no negative seed taken
// for a huge one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "cli/command_line.h"
#include "common/error.h"
#include "support/process.h"

namespace {

namespace fs = std::filesystem;

using Result = testing_support::ProcessResult;

fs::path scratch(const std::string& name)
{
    return testing_support::freshFolder(fs::path(TEST_SCRATCH) / "command-line", name);
}

std::string seedError(const std::string& text)
{
    try {
        cli::parseSeed("--seed", text);
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

TEST(ParseSeed, TakesEveryWholeNumberOfSixtyFourBits)
{
    EXPECT_EQ(cli::parseSeed("--seed", "0"), 0u);
    EXPECT_EQ(cli::parseSeed("--seed", "2026"), 2026u);
    EXPECT_EQ(cli::parseSeed("--seed", "007"), 7u);
    EXPECT_EQ(cli::parseSeed("--seed", "18446744073709551615"), 18446744073709551615u);
}

TEST(ParseSeed, RefusesNegativeOutOfRangeAndNonNumbersNamingTheFlagAndTheRange)
{
    EXPECT_EQ(seedError("-1"), "--seed -1: expected a whole number from 0 to 18446744073709551615");
    for (const char* bad : {"18446744073709551616", "99999999999999999999", "123456789012345678901", "", "+5", " 5",
                            "5 ", "1e3", "0x10", "seven"})
        EXPECT_EQ(seedError(bad),
                  "--seed " + std::string(bad) + ": expected a whole number from 0 to 18446744073709551615")
            << bad;
}

// One app, its arguments, and what the one line on stderr must hold.
struct Case {
    const char* name;
    std::string binary;
    std::string arguments;
    std::string expected;
};

void PrintTo(const Case& c, std::ostream* out) { *out << c.name; }

class BadFlag : public ::testing::TestWithParam<Case> {};

TEST_P(BadFlag, IsRefusedWithOneLineNamingItAndNothingIsWritten)
{
    const Case& c = GetParam();
    const fs::path dir = scratch(c.name);
    // A bound on the time: before, the flag was taken for another (a prefix for a flag, -1 for 2^64 - 1) and the
    // command ran.
    const Result r = testing_support::runShell(dir, "timeout 120 " + c.binary + " " + c.arguments);
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(dir)) << "nothing is written";
}

std::string caseName(const ::testing::TestParamInfo<Case>& param)
{
    std::string name = param.param.name;
    std::replace(name.begin(), name.end(), '-', '_');
    return name;
}

INSTANTIATE_TEST_SUITE_P(
    Abbreviated, BadFlag,
    ::testing::Values(
        Case{"evolve-generation", EVOLVE_BIN, "--experiment layered --generation 5 --out out",
             "unrecognised option '--generation'"},
        Case{"evolve-gen", EVOLVE_BIN, "--experiment layered --gen 5 --dry-run", "unrecognised option '--gen'"},
        Case{"replay-trial", REPLAY_BIN, "--reference random --trial 2", "unrecognised option '--trial'"},
        Case{"report-trial", REPORT_BIN, "--trial 2 out", "unrecognised option '--trial'"},
        Case{"analyze-report", ANALYZE_BIN, "report --stud s --docs d --plan p", "unrecognised option '--stud'"},
        Case{"analyze-study-plan", ANALYZE_BIN, "study-plan plan.json --ou out", "unrecognised option '--ou'"},
        Case{"analyze-world", ANALYZE_BIN, "world --layout 5", "unrecognised option '--layout'"},
        Case{"analyze-task", ANALYZE_BIN, "task --experiment layered --trial 5", "unrecognised option '--trial'"},
        Case{"analyze-reference-search", ANALYZE_BIN, "reference-search --experiment layered --trial 5",
             "unrecognised option '--trial'"}),
    caseName);

const std::string kNegativeSeed = "--seed -1: expected a whole number from 0 to 18446744073709551615";

INSTANTIATE_TEST_SUITE_P(
    NegativeSeed, BadFlag,
    ::testing::Values(
        Case{"evolve", EVOLVE_BIN, "--experiment layered --seed -1 --out out", kNegativeSeed},
        Case{"replay", REPLAY_BIN, "--reference random --seed -1", kNegativeSeed},
        Case{"analyze-report", ANALYZE_BIN, "report --study s --docs d --plan p --seed -1", kNegativeSeed},
        Case{"analyze-world", ANALYZE_BIN, "world --layouts 10 --seed -1", kNegativeSeed},
        Case{"analyze-task", ANALYZE_BIN, "task --experiment layered --trials 5 --seed -1", kNegativeSeed},
        Case{"analyze-reference-search", ANALYZE_BIN, "reference-search --experiment layered --trials 5 --seed -1",
             kNegativeSeed}),
    caseName);

// Counts bounded so a typo cannot run for days: before, these were taken and the command ran.
INSTANTIATE_TEST_SUITE_P(OutOfRange, BadFlag,
                         ::testing::Values(Case{"bench-repeats", BENCH_BIN, "--repeats 2147483647",
                                                "--repeats 2147483647: expected 1..1000"},
                                           Case{"bench-min-time", BENCH_BIN, "--min-time nan",
                                                "--min-time nan: expected a number of seconds"},
                                           Case{"analyze-report-trials", ANALYZE_BIN,
                                                "report --study s --docs d --plan p --trials 2000000000",
                                                "--trials 2000000000: expected 5..1000000"},
                                           Case{"analyze-report-random-genomes", ANALYZE_BIN,
                                                "report --study s --docs d --plan p --random-genomes 2000000000",
                                                "--random-genomes 2000000000: expected 1..100000"}),
                         caseName);

// `git rev-parse --short HEAD` of the source tree, or "" if it is not a git checkout (or there is no git).
std::string sourceCommit(const fs::path& cwd)
{
    const Result r =
        testing_support::runShell(cwd, "git -C '" + std::string(LE_SOURCE_DIR) + "' rev-parse --short HEAD");
    if (r.status != 0) return "";
    std::string commit = r.out;
    while (!commit.empty() && (commit.back() == '\n' || commit.back() == ' ')) commit.pop_back();
    return commit;
}

class Version : public ::testing::TestWithParam<const char*> {};

TEST_P(Version, PrintsTheProjectVersionAndTheCommitOfTheBuild)
{
    const std::string app = GetParam();
    const fs::path dir = scratch("version-" + app);  // one each: ctest runs the cases side by side
    const std::string commit = sourceCommit(dir);
    if (commit.empty()) GTEST_SKIP() << LE_SOURCE_DIR << " is not a git checkout";
    const std::map<std::string, std::string> binaries{
        {"evolve", EVOLVE_BIN},   {"replay", REPLAY_BIN}, {"report", REPORT_BIN}, {"plot", PLOT_BIN},
        {"analyze", ANALYZE_BIN}, {"bench", BENCH_BIN},   {"study", STUDY_BIN}};
    const Result r = testing_support::runShell(dir, binaries.at(app) + " --version");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.rfind(app + " " + LE_PROJECT_VERSION + " (commit " + commit, 0), 0u) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_TRUE(r.err.empty()) << r.err;
}

INSTANTIATE_TEST_SUITE_P(EveryApp, Version,
                         ::testing::Values("evolve", "replay", "report", "plot", "analyze", "bench", "study"));

class FullStandardOutput : public ::testing::TestWithParam<const char*> {};

// Before, `evolve --list > /dev/full` and the like lost their output and exited 0.
TEST_P(FullStandardOutput, IsAnErrorWithOneLineNotASuccess)
{
    const std::string app = GetParam();
    if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
    const fs::path dir = scratch("full-" + app);
    const std::map<std::string, std::string> binaries{
        {"evolve", EVOLVE_BIN},   {"replay", REPLAY_BIN}, {"report", REPORT_BIN}, {"plot", PLOT_BIN},
        {"analyze", ANALYZE_BIN}, {"bench", BENCH_BIN},   {"study", STUDY_BIN}};
    for (const char* flags : {"--version", "--help"}) {
        const Result r = testing_support::runShell(dir, "(" + binaries.at(app) + " " + flags + " > /dev/full)");
        EXPECT_EQ(r.status, 2) << flags << ": " << r.err;
        EXPECT_EQ(r.err, app + ": cannot write standard output: No space left on device\n") << flags;
    }
    const Result fine = testing_support::runShell(dir, "(" + binaries.at(app) + " --version > /dev/null)");
    EXPECT_EQ(fine.status, 0) << fine.err;
}

INSTANTIATE_TEST_SUITE_P(EveryApp, FullStandardOutput,
                         ::testing::Values("evolve", "replay", "report", "plot", "analyze", "bench", "study"));

// Every help text a user can ask for: each app's, and each analyze subcommand's.
std::vector<std::pair<std::string, std::string>> helpCommands()
{
    std::vector<std::pair<std::string, std::string>> commands{
        {"evolve", std::string(EVOLVE_BIN) + " --help"}, {"replay", std::string(REPLAY_BIN) + " --help"},
        {"report", std::string(REPORT_BIN) + " --help"}, {"plot", std::string(PLOT_BIN) + " --help"},
        {"bench", std::string(BENCH_BIN) + " --help"},   {"analyze", std::string(ANALYZE_BIN) + " --help"}};
    // `complete` and `best-learner` take only a folder (analyze --help describes them).
    for (const char* sub : {"study-plan", "report", "task", "stages", "compare", "world", "reference-search"})
        commands.emplace_back(std::string("analyze ") + sub, std::string(ANALYZE_BIN) + " " + sub + " --help");
    commands.emplace_back("study", std::string(STUDY_BIN) + " --help");
    for (const char* sub : {"run", "status"})
        commands.emplace_back(std::string("study ") + sub, std::string(STUDY_BIN) + " " + sub + " --help");
    return commands;
}

// The flags a help text names (`--name`), in order of first mention.
std::vector<std::string> flagsIn(const std::string& text)
{
    std::vector<std::string> flags;
    for (std::size_t at = text.find("--"); at != std::string::npos; at = text.find("--", at + 2)) {
        if (at > 0 && (std::isalnum(static_cast<unsigned char>(text[at - 1])) || text[at - 1] == '-')) continue;
        std::size_t end = at + 2;
        while (end < text.size() &&
               (std::islower(static_cast<unsigned char>(text[end])) ||
                std::isdigit(static_cast<unsigned char>(text[end])) || text[end] == '-'))
            ++end;
        const std::string flag = text.substr(at, end - at);
        if (flag.size() > 2 && std::find(flags.begin(), flags.end(), flag) == flags.end()) flags.push_back(flag);
    }
    return flags;
}

TEST(Help, EveryValueHasAPlaceholderThatSaysWhatItIsNotArg)
{
    const fs::path dir = scratch("help-placeholders");
    for (const auto& [name, command] : helpCommands()) {
        const Result r = testing_support::runShell(dir, command);
        ASSERT_EQ(r.status, 0) << name << ": " << r.err;
        ASSERT_FALSE(r.out.empty()) << name;
        // Boost.Program_options writes `--flag arg` for a value without a value_name.
        for (const char* bad : {" arg ", " arg\n", " arg)", "[=arg"})
            EXPECT_EQ(r.out.find(bad), std::string::npos) << name << " --help says '" << bad << "':\n" << r.out;
    }
}

// The text of docs/REFERENCE.md's section of an app: from its heading "## `APP`" to the next "## ".
std::string referenceSection(const std::string& reference, const std::string& app)
{
    const std::string heading = "\n## `" + app + "`";
    const std::size_t begin = reference.find(heading);
    if (begin == std::string::npos) return "";
    const std::size_t end = reference.find("\n## ", begin + heading.size());
    return reference.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

// The reference stays complete: each flag an app's --help names is in that app's section of docs/REFERENCE.md.
TEST(Help, EveryFlagOfEveryAppIsInTheReference)
{
    const std::string reference = testing_support::slurp(fs::path(LE_SOURCE_DIR) / "docs" / "REFERENCE.md");
    ASSERT_FALSE(reference.empty());
    const fs::path dir = scratch("help-reference");
    int flags = 0;
    for (const auto& [name, command] : helpCommands()) {
        const std::string app = name.substr(0, name.find(' '));  // "analyze task" is documented under analyze
        const std::string section = referenceSection(reference, app);
        ASSERT_FALSE(section.empty()) << "docs/REFERENCE.md has no section \"## `" << app << "`\"";
        const Result r = testing_support::runShell(dir, command);
        ASSERT_EQ(r.status, 0) << name << ": " << r.err;
        for (const std::string& flag : flagsIn(r.out)) {
            ++flags;
            bool found = false;
            for (std::size_t at = section.find(flag); at != std::string::npos && !found;
                 at = section.find(flag, at + 1)) {
                const char next = at + flag.size() < section.size() ? section[at + flag.size()] : ' ';
                found = !(std::islower(static_cast<unsigned char>(next)) ||
                          std::isdigit(static_cast<unsigned char>(next)) || next == '-');
            }
            EXPECT_TRUE(found) << name << ": " << flag << " is in its --help but not in docs/REFERENCE.md, section `"
                               << app << "`";
        }
    }
    EXPECT_GT(flags, 60);
}

// A table with a blank line in it is two tables to Markdown, and the second, without a header, is not drawn.
TEST(Docs, EveryTableIsInOnePiece)
{
    std::vector<fs::path> pages{fs::path(LE_SOURCE_DIR) / "README.md"};
    for (const auto& entry : fs::recursive_directory_iterator(fs::path(LE_SOURCE_DIR) / "docs"))
        if (entry.is_regular_file() && entry.path().extension() == ".md") pages.push_back(entry.path());
    ASSERT_GT(pages.size(), 5u);
    for (const fs::path& page : pages) {
        const std::vector<std::string> rows = testing_support::lines(testing_support::slurp(page));
        for (std::size_t i = 2; i < rows.size(); ++i) {
            if (!rows[i - 1].empty() || rows[i].rfind("|", 0) != 0 || rows[i - 2].rfind("|", 0) != 0) continue;
            // A new table starts with its header and the |---| line under it.
            const bool header = i + 1 < rows.size() && rows[i + 1].rfind("|---", 0) == 0;
            EXPECT_TRUE(header) << page.string() << " line " << i + 1
                                << ": a table row after a blank line that splits its table: " << rows[i];
        }
    }
}

}  // namespace
