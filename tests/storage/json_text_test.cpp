// tests/storage/json_text_test.cpp: the strict text parse, its nesting limit, the checksum, the readable dump, and hostile input to every parser.
#include "storage/json_text.h"

#include <fstream>
#include <new>
#include <string>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "file_test_support.h"
#include "storage/checkpoint_file.h"
#include "storage/controller_file.h"

namespace {

using namespace storage_test;

// ---- hostile input ---------------------------------------------------------------------------------

TEST(HostileInput, AbsurdSizesAreRefusedNamingTheFieldAndTheRange)
{
    json doc = presetDocument("layered");
    doc["ga"]["population"] = 1000000000;
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: ga.population = 1e+09: expected an even number in 2..100000");
    doc = presetDocument("layered");
    doc["ga"]["trials"] = 1000000000;
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: ga.trials = 1e+09: expected 1..100000");
    doc = presetDocument("layered");
    doc["stages"][2]["generations"] = 2000000000;
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: stages[2] 'learning'.generations = 2000000000: expected 1..1000000");
    doc = presetDocument("layered");
    doc["stages"][0]["retests"][0]["trials"] = 1000000000;
    EXPECT_NE(
        errorOf([&] { storage::experimentFromJson(doc, "x.json"); }).find("'photo-free'.trials: expected 1..1000000"),
        std::string::npos);
    doc = presetDocument("layered");
    doc["stages"][0]["task"]["steps"] = 1e12;
    EXPECT_EQ(errorOf([&] {
                  storage::experimentFromJson(doc, "x.json");
              }).rfind("x.json: stages[0].task.steps: expected an integer", 0),
              0u);
}

TEST(HostileInput, AMillionLayersAreRefusedBeforeAnyIsRead)
{
    common::Rng rng(3);
    storage::ControllerFile file;
    file.layout = controller::l1Layout();
    file.genome = randomGenome(file.layout, rng);
    json j = storage::toJson(file);
    j["genome"]["layers"] = json::array();
    for (int i = 0; i < 1000000; ++i) j["genome"]["layers"].push_back(nullptr);  // not one valid layer
    EXPECT_EQ(errorOf([&] { storage::controllerFromJson(j, "c.json"); }),
              "c.json: genome.layers: expected at most 1000 entries, got 1000000");
}

TEST(HostileInput, NonFiniteNumbersAreRefusedAndNamedAsSuch)
{
    // JSON has no literal for infinity or NaN; a number beyond a double's range is a syntax error.
    EXPECT_EQ(errorOf([] { storage::parseExperiment(R"({"ga": {"mutationRate": 1e999}, "stages": [{}]})", "x.json"); }),
              "x.json: not valid JSON: number overflow parsing '1e999'");
    EXPECT_EQ(errorOf([] { storage::parseController(R"({"format": -1e400})", "c.json"); }),
              "c.json: not valid JSON: number overflow parsing '-1e400'");
    // The fuzzer's first finding: nlohmann reports this as out_of_range, which escaped every file reader.
    EXPECT_EQ(errorOf([] {
                  storage::parseLayer(R"({"synapses": [{"weight": 3e308e1}]})", "l.json");
              }).rfind("l.json: not valid JSON", 0),
              0u);
    EXPECT_EQ(errorOf([] { storage::parseLayer(R"({"synapses": [{"weight": 1e309}]})", "l.json"); }),
              "l.json: not valid JSON: number overflow parsing '1e309'");
    const ExperimentConfig tiny = storage::parseExperiment(storage::presetJson("monolithic"), "monolithic");
    EXPECT_EQ(errorOf([&] { storage::parseCheckpoint(R"({"state": {"seed": 1e999}})", tiny, "ck.json"); }),
              "ck.json: not valid JSON: number overflow parsing '1e999'");
    EXPECT_NE(errorOf([] {
                  storage::parseExperiment(R"({"ga": {"mutationRate": NaN}, "stages": [{}]})", "x.json");
              }).find("x.json: not valid JSON"),
              std::string::npos);
    // As a --set value it is not JSON, so it is the string "1e999", which is not a number.
    json doc = presetDocument("layered");
    EXPECT_EQ(errorOf([&] {
                  storage::applySetting(doc, "ga.weightSigma=1e999");
                  storage::experimentFromJson(doc, "--set");
              }),
              "--set: ga.weightSigma: expected a number, got \"1e999\"");
    // A document built in code can hold them; they are named, not printed as null.
    doc = presetDocument("layered");
    doc["ga"]["mutationRate"] = std::numeric_limits<double>::infinity();
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: ga.mutationRate: expected a finite number, got infinity");
    doc["ga"]["mutationRate"] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: ga.mutationRate: expected a finite number, got NaN");
    doc = presetDocument("layered");
    doc["runs"] = -std::numeric_limits<double>::infinity();
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: runs: expected an integer in 1..100000, got -infinity");
}

TEST(HostileInput, DeepNestingIsRefusedBeforeParsing)
{
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    EXPECT_EQ(errorOf([&] { storage::parseExperiment(deep, "deep.json"); }),
              "deep.json: nested deeper than 64 levels of lists and objects at byte 65 (no file of this project is)");
    EXPECT_EQ(errorOf([&] { storage::parseController(deep, "deep.json"); }),
              "deep.json: nested deeper than 64 levels of lists and objects at byte 65 (no file of this project is)");
    json doc = presetDocument("layered");
    EXPECT_EQ(
        errorOf([&] { storage::applySetting(doc, "description=" + deep); }),
        "--set description: nested deeper than 64 levels of lists and objects at byte 65 (no file of this project is)");
    // Brackets inside strings do not count; 64 levels do.
    const std::string quoted =
        "{\"description\": \"" + std::string(1000, '[') + "\\\"\", \"stages\": [{\"name\": \"s\"}]}";
    EXPECT_EQ(storage::parseExperiment(quoted, "q.json").description, std::string(1000, '[') + "\"");
    const std::string sixtyFour = std::string(64, '[') + std::string(64, ']');
    EXPECT_NO_THROW(storage::parseJsonText(sixtyFour, "ok.json"));
    EXPECT_THROW(storage::parseJsonText("[" + sixtyFour + "]", "deep.json"), common::Error);
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;  // the sanitizers reserve terabytes of address space: no RLIMIT_AS for them
#else
constexpr bool kSanitized = false;
#endif

// A document too large for the memory the process may have is std::bad_alloc (what an app's main reports as
// "out of memory"), never an abort: the JSON library's destructor allocates, and a parse that ran out of memory
// half-way terminated the process from it (SIGABRT), before anything could catch the exception.
TEST(HostileInput, ADocumentLargerThanTheMemoryLeftIsBadAllocNotAnAbort)
{
    if (kSanitized) GTEST_SKIP() << "RLIMIT_AS does not work under the sanitizers";
    std::string text = "[{}";
    while (text.size() < (8u << 20)) text += ",{}";  // 2.8 million objects: about 300 MB as a document
    text += "]";
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        // The address space in use now plus 64 MiB: the text fits, its document does not.
        std::ifstream statm("/proc/self/statm");
        unsigned long pages = 0;
        statm >> pages;
        const rlim_t limit =
            static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) + (rlim_t{64} << 20);
        const rlimit cap{limit, limit};
        if (setrlimit(RLIMIT_AS, &cap) != 0) _exit(10);
        try {
            storage::parseJsonText(text, "big.json");
        } catch (const std::bad_alloc&) {
            _exit(0);
        } catch (...) {
            _exit(11);
        }
        _exit(12);  // parsed: the limit did not bite
    }
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_FALSE(WIFSIGNALED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 0);
    // Without the limit the same text parses.
    EXPECT_EQ(storage::parseJsonText(text, "big.json").size(), (text.size() - 1) / 3);
}

TEST(Fnv1a64, KnownValues)
{
    EXPECT_EQ(storage::fnv1a64(""), 0xcbf29ce484222325ULL);
    EXPECT_EQ(storage::fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
    EXPECT_EQ(storage::fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(DumpReadable, KeepsScalarContainersOnOneLine)
{
    const json j =
        json::parse(R"({"a": [1, 2, 3], "b": {"c": {"d": true, "e": 0.1}}, "f": [[1, 0], [2, 1]], "g": []})");
    EXPECT_EQ(storage::dumpReadable(j),
              "{\n  \"a\": [1, 2, 3],\n  \"b\": {\n    \"c\": {\"d\": true, \"e\": 0.1}\n  },\n"
              "  \"f\": [\n    [1, 0],\n    [2, 1]\n  ],\n  \"g\": []\n}\n");
    EXPECT_EQ(json::parse(storage::dumpReadable(j)), j);
}

}  // namespace
