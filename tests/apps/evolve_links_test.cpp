// tests/apps/evolve_links_test.cpp: a job never writes through a symbolic link in its folder (a folder received
// from someone else may hold them), with the real evolve: a `.lock` linked to a file outside is refused by name
// before anything is truncated (--out and --resume); a generations.csv, checkpoint.json or run folder linked
// outside is refused on resume, and summary.json, manifest.json and report.html links are replaced, never
// followed. And a fork into its own folder (`--fork-from X --out X --force`, by any path) is refused before
// anything is removed.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "support/process.h"

namespace {

namespace fs = std::filesystem;

using testing_support::slurp;
using Result = testing_support::ProcessResult;

const std::string kEvolve = EVOLVE_BIN;
// A small three-stage job (evolve_cli_test's kTiny, one run): seconds.
const std::string kJob =
    " --experiment layered --generations 2 --population 6 --trials 2 --set stages.0.task.steps=40"
    " --set stages.1.task.steps=40 --set stages.2.task.steps=40 --set stages.0.retests.0.trials=5"
    " --set stages.1.retests.0.trials=5 --set stages.1.retests.1.trials=5 --set stages.2.retests.0.trials=5"
    " --runs 1 --threads 1 --quiet --no-plot";
const std::string kPrecious = "precious: not the job's\n";

fs::path scratch(const std::string& name)
{
    return testing_support::freshFolder(fs::path(TEST_SCRATCH) / "links", name);
}

Result evolve(const fs::path& cwd, const std::string& args)
{
    return testing_support::runShell(cwd, "'" + kEvolve + "'" + args);
}

// Every file under `dir` with its content (links as "-> target"), to see that a refused job changed nothing.
std::map<std::string, std::string> snapshot(const fs::path& dir)
{
    std::map<std::string, std::string> files;
    for (const fs::directory_entry& entry : fs::recursive_directory_iterator(dir)) {
        const std::string name = entry.path().lexically_relative(dir).string();  // a link not resolved
        if (entry.is_symlink())
            files[name] = "-> " + fs::read_symlink(entry.path()).string();
        else if (entry.is_regular_file())
            files[name] = slurp(entry.path());
        else
            files[name] = "<folder>";
    }
    return files;
}

class EvolveLinks : public ::testing::Test {
protected:
    void SetUp() override
    {
        m_root = scratch(::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::ofstream(m_root / "precious.txt") << kPrecious;
    }
    fs::path path(const std::string& name) const { return m_root / name; }
    std::string precious() const { return slurp(m_root / "precious.txt"); }
    // A finished job in DIR (made by evolve itself).
    void finishedJob(const std::string& dir, const std::string& extra = "")
    {
        const Result r = evolve(m_root, kJob + " --out " + dir + extra);
        ASSERT_EQ(r.status, 0) << r.err;
    }
    // A job in DIR stopped after one generation, to be resumed.
    void stoppedJob(const std::string& dir)
    {
        const Result r = evolve(m_root, kJob + " --no-report --out " + dir + " --stop-after-generations 1");
        ASSERT_EQ(r.status, 3) << r.err;
    }

    fs::path m_root;
};

TEST_F(EvolveLinks, ALockLinkedOutsideIsRefusedByNameAndNothingIsTruncated)
{
    fs::create_directory(path("job"));
    fs::create_symlink("../precious.txt", path("job/.lock"));
    for (const std::string force : {"", " --force"}) {
        const Result r = evolve(m_root, kJob + " --out job" + force);
        EXPECT_NE(r.status, 0);
        EXPECT_NE(r.err.find("job/.lock is a symbolic link, not a regular file: remove it"), std::string::npos)
            << r.err;
        EXPECT_EQ(precious(), kPrecious);
        EXPECT_FALSE(fs::exists(path("job/manifest.json")));
    }
}

TEST_F(EvolveLinks, ALockLinkedOutsideIsRefusedOnResume)
{
    stoppedJob("job");
    const auto before = snapshot(path("job"));
    fs::remove(path("job/.lock"));
    fs::create_symlink("../precious.txt", path("job/.lock"));
    const Result r = evolve(m_root, " --resume job --quiet --no-plot");
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find("--resume job: job/.lock is a symbolic link, not a regular file: remove it"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(precious(), kPrecious);
    auto after = snapshot(path("job"));
    after.erase(".lock");
    auto expected = before;
    expected.erase(".lock");
    EXPECT_EQ(after, expected);  // the manifest's resumes list included: nothing written
}

TEST_F(EvolveLinks, ALockThatIsAFifoOrAFolderIsRefusedByName)
{
    fs::create_directories(path("fifo"));
    ASSERT_EQ(::mkfifo(path("fifo/.lock").c_str(), 0600), 0);
    Result r = evolve(m_root, kJob + " --out fifo");
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find("fifo/.lock is a FIFO, not a regular file: remove it"), std::string::npos) << r.err;
    fs::create_directories(path("folder/.lock"));
    r = evolve(m_root, kJob + " --out folder --force");
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find("folder/.lock is a folder, not a regular file: remove it"), std::string::npos) << r.err;
}

TEST_F(EvolveLinks, AGenerationsCsvOrCheckpointLinkedOutsideIsRefusedOnResume)
{
    for (const std::string file : {"generations.csv", "checkpoint.json"}) {
        SCOPED_TRACE(file);
        const std::string dir = "job-" + file;
        stoppedJob(dir);
        // The link points at a copy of the real file outside the folder: readable, valid, and not the job's.
        const fs::path outside = path("outside-" + file);
        fs::copy_file(path(dir + "/run-000/" + file), outside);
        const std::string copy = slurp(outside);
        fs::remove(path(dir + "/run-000/" + file));
        fs::create_symlink("../../outside-" + file, path(dir + "/run-000/" + file));
        const Result r = evolve(m_root, " --resume " + dir + " --quiet --no-plot --no-report");
        EXPECT_NE(r.status, 0);
        EXPECT_NE(r.err.find(dir + "/run-000/" + file + " is a symbolic link, not a regular file: remove it"),
                  std::string::npos)
            << r.err;
        EXPECT_EQ(slurp(outside), copy);
        EXPECT_TRUE(fs::is_symlink(path(dir + "/run-000/" + file)));
    }
}

TEST_F(EvolveLinks, ARunFolderLinkedOutsideIsRefusedOnResume)
{
    stoppedJob("job");
    fs::rename(path("job/run-000"), path("elsewhere"));
    fs::create_symlink("../elsewhere", path("job/run-000"));
    const auto before = snapshot(path("elsewhere"));
    const Result r = evolve(m_root, " --resume job --quiet --no-plot --no-report");
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find("job/run-000 is a symbolic link, not a folder: remove it"), std::string::npos) << r.err;
    EXPECT_EQ(snapshot(path("elsewhere")), before);
}

// summary.json, manifest.json and report.html are whole-file writes (a temporary renamed over the name): a link
// there is replaced by the job's file, and what it pointed at is untouched.
TEST_F(EvolveLinks, WholeFileWritesReplaceALinkAndNeverFollowIt)
{
    stoppedJob("job");
    for (const std::string file : {"summary.json", "report.html"})
        fs::create_symlink("../precious.txt", path("job/" + file));
    const Result r = evolve(m_root, " --resume job --quiet --no-plot");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(precious(), kPrecious);
    for (const std::string file : {"summary.json", "report.html", "manifest.json"}) {
        EXPECT_FALSE(fs::is_symlink(path("job/" + file))) << file;
        EXPECT_TRUE(fs::is_regular_file(path("job/" + file))) << file;
    }
    EXPECT_NE(slurp(path("job/summary.json")).find("\"runs\""), std::string::npos);
}

// A temporary's name planted as a link (writeFileAtomic's `<file>.tmp.<pid>`) is never written through either:
// the temporary is created with O_EXCL | O_NOFOLLOW. Every pid the next job may get cannot be planted, so the
// storage test plants the writer's own; here the folder holds such links for a range of pids and the job runs.
TEST_F(EvolveLinks, PlantedTemporaryLinksAreNotFollowed)
{
    fs::create_directory(path("job"));
    const pid_t next = ::getpid();
    for (pid_t pid = next; pid < next + 200; ++pid)
        fs::create_symlink("../precious.txt", path("job/manifest.json.tmp." + std::to_string(pid)));
    const Result r = evolve(m_root, kJob + " --no-report --out job --force");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(precious(), kPrecious);
}

TEST_F(EvolveLinks, AForkIntoItsOwnFolderIsRefusedBeforeAnythingIsRemoved)
{
    finishedJob("source", " --no-report");
    fs::create_symlink("source", path("alias"));
    const auto before = snapshot(path("source"));
    const std::string fork = kJob + " --no-report --fork-from source";
    const std::vector<std::string> spellings{"source",
                                             "./source",
                                             "source/",
                                             "alias",
                                             "../" + m_root.filename().string() + "/source",
                                             path("source").string()};
    for (const std::string& out : spellings) {
        SCOPED_TRACE(out);
        const Result r = evolve(m_root, fork + " --out " + out + " --force");
        EXPECT_NE(r.status, 0);
        EXPECT_NE(r.err.find("--fork-from source and --out " + out + " are the same folder"), std::string::npos)
            << r.err;
        EXPECT_EQ(snapshot(path("source")), before);
    }
    // A folder that holds the source: --force there would remove the source's run folders' parent's contents.
    fs::create_directory(path("holder"));
    fs::rename(path("source"), path("holder/run-000"));
    const Result r =
        evolve(m_root, fork.substr(0, fork.rfind(" --fork-from")) + " --fork-from holder/run-000 --out holder --force");
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find("--out holder holds the --fork-from folder holder/run-000"), std::string::npos) << r.err;
    EXPECT_EQ(snapshot(path("holder/run-000")), before);
}

}  // namespace
