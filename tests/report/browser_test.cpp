// tests/report/browser_test.cpp: report pages opened in a real browser (headless Chromium from file://): no
// console error, no network request, the replay advances, the strips and network diagrams draw, the screenshot
// is not blank; a 10-run job's page stays under its stated size. Chromium missing is a failure, not a skip:
// scripts/install-deps.sh installs it.
#include <gtest/gtest.h>

#include <cairo.h>

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "support/process.h"

namespace {

namespace fs = std::filesystem;

using testing_support::slurp;
using testing_support::spit;
using Result = testing_support::ProcessResult;

const std::string kEvolve = EVOLVE_BIN;
const std::string kReport = REPORT_BIN;

/// The size a 10-run job's report.html stays under (docs/REFERENCE.md, `report`): 2 replays per run of ~60 kB each.
constexpr std::size_t kTenRunPageLimit = 2'000'000;

fs::path scratch(const std::string& name) { return testing_support::freshFolder(TEST_SCRATCH, name); }

Result run(const fs::path& cwd, const std::string& command) { return testing_support::runShell(cwd, command); }

/// What Chromium said about a page: the DOM after the page ran, and its log (console messages go to stderr).
struct Page {
    std::string dom;
    std::string log;
};

/// Opens `file` (with `fragment`) in headless Chromium and dumps the DOM after `virtualMs` of virtual time
/// (timers run, so the page's self-test can play the replay). Fails the test if Chromium cannot run.
Page open(const fs::path& dir, const fs::path& file, const std::string& fragment, int virtualMs = 4000)
{
    const Result r = run(dir,
                         "chromium --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir=profile "
                         "--enable-logging=stderr --v=0 --virtual-time-budget=" +
                             std::to_string(virtualMs) + " --dump-dom 'file://" + file.string() + fragment + "'");
    EXPECT_EQ(r.status, 0) << r.err;
    return {r.out, r.err};
}

/// Console messages in Chromium's log: errors, CSP violations (blocked fetches) and anything the page logged.
std::vector<std::string> consoleLines(const std::string& log)
{
    std::vector<std::string> found;
    for (const std::string& line : testing_support::lines(log))
        if (line.find("CONSOLE") != std::string::npos || line.find("Content Security Policy") != std::string::npos)
            found.push_back(line);
    return found;
}

/// The page's self-test verdict (<pre id="le-selftest" data-done="1">JSON</pre>), or null if it is missing.
nlohmann::json selfTest(const std::string& dom)
{
    const std::string open = "<pre id=\"le-selftest\" data-done=\"1\">";
    const std::size_t begin = dom.find(open);
    if (begin == std::string::npos) return nullptr;
    const std::size_t end = dom.find("</pre>", begin);
    std::string text = dom.substr(begin + open.size(), end - begin - open.size());
    for (const auto& [entity, c] : {std::pair{"&quot;", "\""}, {"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
        for (std::size_t at = text.find(entity); at != std::string::npos; at = text.find(entity, at + 1))
            text.replace(at, std::string(entity).size(), c);
    }
    return nlohmann::json::parse(text);
}

/// Distinct colours in a PNG (every pixel), and the share of pixels that differ from the top-left one.
struct Picture {
    int width = 0;
    int height = 0;
    std::size_t colours = 0;
    double inked = 0.0;
};

Picture picture(const fs::path& png)
{
    cairo_surface_t* surface = cairo_image_surface_create_from_png(png.string().c_str());
    Picture p;
    if (cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS) {
        p.width = cairo_image_surface_get_width(surface);
        p.height = cairo_image_surface_get_height(surface);
        const unsigned char* data = cairo_image_surface_get_data(surface);
        const int stride = cairo_image_surface_get_stride(surface);
        std::set<std::uint32_t> colours;
        const std::uint32_t background = *reinterpret_cast<const std::uint32_t*>(data);
        long inked = 0;
        for (int y = 0; y < p.height; ++y) {
            const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
            for (int x = 0; x < p.width; ++x) {
                colours.insert(row[x]);
                inked += row[x] != background;
            }
        }
        p.colours = colours.size();
        p.inked = static_cast<double>(inked) / (static_cast<double>(p.width) * p.height);
    }
    cairo_surface_destroy(surface);
    return p;
}

/// Every check of a report page: loads with no console line, fetches nothing, the self-test played the replay
/// and found the strips, the network diagrams and the charts drawn; the screenshot is not blank.
void expectWorkingPage(const fs::path& dir, const fs::path& html, int minCharts)
{
    ASSERT_TRUE(fs::exists(html)) << html;
    const Page page = open(dir, html, "#selftest");
    EXPECT_TRUE(consoleLines(page.log).empty()) << consoleLines(page.log).front();
    const nlohmann::json verdict = selfTest(page.dom);
    ASSERT_FALSE(verdict.is_null()) << "no self-test verdict in the DOM";
    EXPECT_TRUE(verdict["errors"].empty()) << verdict.dump();
    EXPECT_TRUE(verdict["violations"].empty()) << verdict.dump();
    EXPECT_EQ(verdict["resources"], 0) << "the page fetched something";
    EXPECT_GT(verdict["replays"].get<int>(), 0);
    EXPECT_GT(verdict["framesAdvanced"].get<int>(), 5) << verdict.dump();
    EXPECT_GT(verdict["step"].get<int>(), 5) << verdict.dump();
    EXPECT_TRUE(verdict["robotMoved"].get<bool>());
    EXPECT_GE(verdict["stripPaths"].get<int>(), 9) << "a line per sensor input at least";
    EXPECT_GT(verdict["stripRects"].get<int>(), 10);
    EXPECT_GT(verdict["netUnits"].get<int>(), 5);
    EXPECT_GT(verdict["netEdges"].get<int>(), 5);
    EXPECT_GE(verdict["charts"].get<int>(), minCharts);
    // The same, read from the DOM itself.
    EXPECT_NE(page.dom.find("id=\"le-strips\""), std::string::npos);
    EXPECT_NE(page.dom.find("class=\"net\""), std::string::npos);
    EXPECT_NE(page.dom.find("id=\"le-arena\""), std::string::npos);

    const fs::path png = dir / (html.stem().string() + ".png");
    const Result shot = run(dir,
                            "chromium --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir=profile "
                            "--hide-scrollbars --window-size=1280,1600 --virtual-time-budget=1000 --screenshot='" +
                                png.string() + "' 'file://" + html.string() + "' 2>/dev/null");
    ASSERT_EQ(shot.status, 0);
    const Picture p = picture(png);
    EXPECT_EQ(p.width, 1280);
    EXPECT_EQ(p.height, 1600);
    EXPECT_GT(p.colours, 100u) << "a blank or nearly blank screenshot";
    EXPECT_GT(p.inked, 0.05);
}

TEST(ReportBrowser, ChromiumIsInstalled)
{
    // A missing browser fails here (and in every test below) rather than passing silently.
    ASSERT_EQ(std::system("command -v chromium >/dev/null 2>&1"), 0)
        << "chromium not found: scripts/install-deps.sh installs it (Debian package chromium)";
}

TEST(ReportBrowser, TheHarnessSeesConsoleErrorsAndBlockedFetches)
{
    // A page under the report's Content-Security-Policy that throws and tries to load an image from the
    // network: both must show in the log, or the checks above would pass for the wrong reason.
    const fs::path dir = scratch("harness");
    spit(dir / "bad.html",
         "<!DOCTYPE html><html><head><meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
         "script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:\"></head><body>"
         "<img src=\"http://127.0.0.1:9/x.png\"><script>throw new Error('deliberate');</script></body></html>");
    const Page page = open(dir, dir / "bad.html", "", 500);
    const std::vector<std::string> console = consoleLines(page.log);
    std::string all;
    for (const std::string& line : console) all += line + "\n";
    EXPECT_NE(all.find("deliberate"), std::string::npos) << page.log;
    EXPECT_NE(all.find("Content Security Policy"), std::string::npos) << page.log;
}

TEST(ReportBrowser, EvolveLeavesAWorkingReportOfASmallJob)
{
    // The issue's "done when" command.
    const fs::path dir = scratch("small");
    const Result r =
        run(dir, kEvolve + " --experiment layered --runs 2 --generations 10 --threads 2 --quiet --no-plot --out job");
    ASSERT_EQ(r.status, 0) << r.err;
    expectWorkingPage(dir, dir / "job" / "report.html", 3 * 2);
}

TEST(ReportBrowser, AComparisonOfTwoFoldersWorks)
{
    const fs::path dir = scratch("compare");
    const std::string tiny = " --experiment layered --runs 2 --generations 3 --threads 2 --quiet --no-plot --no-report"
                             " --set stages.0.retests.0.trials=5 --set stages.1.retests.0.trials=5"
                             " --set stages.1.retests.1.trials=5 --set stages.2.retests.0.trials=5";
    ASSERT_EQ(run(dir, kEvolve + tiny + " --seed 1 --out a").status, 0);
    ASSERT_EQ(run(dir, kEvolve + tiny + " --seed 2 --out b").status, 0);
    const Result r = run(dir, kReport + " a b -o compare.html --trials 1");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("compare.html"), std::string::npos);
    const std::string html = slurp(dir / "compare.html");
    EXPECT_NE(html.find("\"comparison\":{"), std::string::npos);
    // Two folders' stage charts, plus the overlay per stage.
    expectWorkingPage(dir, dir / "compare.html", 3 * 2 * 2 + 3);
}

TEST(ReportBrowser, AStudyPageShowsLabelsDifferencesStripPlotsAndCorrectedTests)
{
    // A study folder as the study command writes it: study.json and one evolve job per condition (tiny runs).
    const fs::path dir = scratch("study");
    const std::string tiny = " --runs 3 --generations 3 --threads 2 --quiet --no-plot --no-report";
    const std::string layered =
        " --experiment layered --set stages.0.retests.0.trials=5 --set stages.1.retests.0.trials=5"
        " --set stages.1.retests.1.trials=5 --set stages.2.retests.0.trials=5";
    ASSERT_EQ(run(dir, kEvolve + layered + tiny + " --out study/E5").status, 0);
    ASSERT_EQ(run(dir, kEvolve + layered + tiny + " --set ga.mutationRate=0.1 --out study/E5-fast").status, 0);
    ASSERT_EQ(
        run(dir, kEvolve + " --experiment monolithic --set stages.0.retests.0.trials=5" + tiny + " --out study/E1")
            .status,
        0);
    spit(dir / "study" / "study.json",
         R"({"format": "layered-evolution-study", "version": 1, "name": "browser", "control": "E5",
             "jobs": [{"label": "E5", "folder": "E5"}, {"label": "E5 mutationRate=0.1", "folder": "E5-fast"},
                      {"label": "E1", "folder": "E1"}]})");
    const Result r = run(dir, kReport + " study --trials 1 --reference-trials 0");
    ASSERT_EQ(r.status, 0) << r.err;
    const fs::path html = dir / "study" / "report.html";
    // Per folder its stage charts (3 + 3 + 1 stages, two series each), and the overlay per matched stage (3).
    expectWorkingPage(dir, html, 2 * 7 + 3);
    const Page page = open(dir, html, "#selftest");
    const nlohmann::json verdict = selfTest(page.dom);
    ASSERT_FALSE(verdict.is_null());
    // Every run a dot: 4 re-tests of 3 runs for each E5 condition, the learning re-test of E1's 3 runs.
    EXPECT_EQ(verdict["stripDots"], 2 * 4 * 3 + 3) << verdict.dump();
    EXPECT_EQ(verdict["medians"], 2 * 4 + 1);
    EXPECT_GE(verdict["differences"].get<int>(), 2);
    // Against E5: best fitness, final mean and re-tests of E5-fast's 3 stages (1 + 2 + 1 re-tests), and E1's
    // learning stage (3 metrics).
    EXPECT_EQ(verdict["holmValues"], 3 * 2 + 4 + 3) << verdict.dump();
    for (const char* text :
         {"Study browser: 3 conditions", "E5 mutationRate=0.1", "ga.mutationRate", "0.05 → 0.1", "p (Holm)",
          "Holm-corrected over all 13 tests", "Stages, matched by name and task", "not in E1"})
        EXPECT_NE(page.dom.find(text), std::string::npos) << text;
}

TEST(ReportBrowser, ATenRunJobsPageStaysUnderItsStatedSize)
{
    const fs::path dir = scratch("ten");
    // Full-length trials (the page's size depends on them), one generation and tiny re-tests (it does not).
    const Result r = run(dir,
                         kEvolve +
                             " --experiment layered --runs 10 --generations 1 --threads 2 --quiet --no-plot"
                             " --set stages.0.retests.0.trials=5 --set stages.1.retests.0.trials=5"
                             " --set stages.1.retests.1.trials=5 --set stages.2.retests.0.trials=5 --out job");
    ASSERT_EQ(r.status, 0) << r.err;
    const std::size_t size = fs::file_size(dir / "job" / "report.html");
    EXPECT_LT(size, kTenRunPageLimit);
    EXPECT_GT(size, 200'000u) << "20 replays are in it";
    RecordProperty("report_html_bytes", std::to_string(size));
}

}  // namespace
