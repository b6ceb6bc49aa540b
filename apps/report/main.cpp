// apps/report/main.cpp: `report DIR [DIR...] [-o FILE]` writes one self-contained HTML page (report/page.h):
// a folder's manifest, fitness curves, tables and animated replays; several folders, or a study, compared.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include <boost/program_options.hpp>

#include "cli/command_line.h"
#include "cli/version.h"
#include "common/error.h"
#include "report/inputs.h"
#include "report/page.h"

namespace {

namespace po = boost::program_options;

const char* kUsage =
    "usage: report DIR [DIR...] [-o FILE] [--label TEXT]... [--control LABEL] [--trials N]\n"
    "              [--controller FILE]... [--reference NAME]... [--reference-trials N] [--threads N]\n"
    "       report STUDY_DIR [-o FILE] [--control LABEL] ...\n"
    "       report --version\n"
    "  writes one self-contained HTML file (no network access when opened) for evolve output folders:\n"
    "  manifest, fitness curves per stage with chance and ceiling lines, summary and re-tests, animated replays\n"
    "  of every run's final best. Several folders (or a study folder's jobs, labelled by its study.json): stages\n"
    "  matched by name and task, what each differs in, every run's re-test values, curves overlaid, and rank tests\n"
    "  against the control (--control LABEL; default the study's, else the first folder) with Holm's correction.\n"
    "  Default FILE: DIR/report.html for one folder or a study folder, report.html for several.\n";

int run(int argc, const char* const* argv)
{
    std::vector<std::string> dirs;
    std::vector<std::string> labels;
    std::string control;
    std::string out;
    report::ReportOptions options;
    options.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    po::options_description flags("report");
    flags.add_options()("help,h", "this text")("version", cli::kVersionHelp)(
        "out,o", po::value<std::string>(&out)->value_name("FILE"),
        "the HTML file to write")("trials", po::value<int>(&options.trialsPerRun)->value_name("N"),
                                  "replays per run: the final best on its first N trials (default 2)")(
        "controller", po::value<std::vector<std::string>>(&options.controllers)->value_name("FILE"),
        "also replay this controller file (repeatable)")(
        "reference", po::value<std::vector<std::string>>(&options.references)->value_name("NAME"),
        "also replay this reference controller on fresh learning trials (repeatable; e.g. learner)")(
        "reference-trials", po::value<int>(&options.referenceTrials)->value_name("N"),
        "trials per reference for the chance and ceiling lines (default 20; 0: none)")(
        "threads", po::value<int>(&options.threads)->value_name("N"),
        "threads for the reference scores (default: all cores)")(
        "label", po::value<std::vector<std::string>>(&labels)->value_name("TEXT"),
        "the next folder's label on the page (repeatable: one per folder, in their order)")(
        "control", po::value<std::string>(&control)->value_name("LABEL"),
        "the label of the folder the others are rank-tested against (default: the study's, else the first)")(
        "dir", po::value<std::vector<std::string>>(&dirs)->value_name("DIR"), "output folders");
    po::positional_options_description positional;
    positional.add("dir", -1);
    po::variables_map vm;
    try {
        cli::store(argc, argv, flags, vm, positional);
        if (vm.count("help")) {
            std::printf("%s", kUsage);
            return 0;
        }
        if (vm.count("version")) {
            std::printf("%s", cli::versionText("report").c_str());
            return 0;
        }
        po::notify(vm);
    } catch (const po::error& e) {
        throw common::Error(e.what());
    }
    if (dirs.empty()) throw common::Error("expected at least one evolve output folder (report DIR [DIR...] [-o FILE])");
    if (options.trialsPerRun < 0 || options.trialsPerRun > 100)
        throw common::Error("--trials " + std::to_string(options.trialsPerRun) + ": expected 0 to 100");
    if (options.referenceTrials < 0 || options.referenceTrials > 100000)
        throw common::Error("--reference-trials " + std::to_string(options.referenceTrials) + ": expected 0 to 100000");
    if (options.threads < 1 || options.threads > 1024)
        throw common::Error("--threads " + std::to_string(options.threads) + ": expected 1 to 1024");
    const report::ReportInputs inputs = report::resolveInputs(dirs, labels, control);
    options.labels = inputs.labels;
    options.control = inputs.control;
    options.study = inputs.study;
    // A path the user typed is followed like the shell's `>`; the default, inside an output folder, never is.
    const bool single = !inputs.studyDir.empty() || inputs.dirs.size() == 1;
    const storage::PathOrigin origin =
        out.empty() && single ? storage::PathOrigin::JobFolder : storage::PathOrigin::UserNamed;
    if (out.empty()) out = single ? (std::filesystem::path(dirs[0]) / "report.html").string() : "report.html";
    std::vector<std::string> leftOut;
    const std::size_t bytes = report::writeReport(inputs.dirs, out, options, origin, &leftOut);
    for (const std::string& why : leftOut) std::fprintf(stderr, "report: %s\n", why.c_str());
    std::printf("report: %s (%.2f MB)\n", out.c_str(), static_cast<double>(bytes) / 1e6);
    return 0;
}

int mainBody(int argc, char** argv)
{
    try {
        return run(argc, argv);
    } catch (const common::Error& e) {
        std::fprintf(stderr, "report: %s\n", e.what());
    } catch (const std::bad_alloc&) {
        return cli::outOfMemory("report");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "report: %s\n", e.what());
    }
    return 2;
}

}  // namespace

int main(int argc, char** argv) { return cli::withStandardOutputChecked("report", mainBody(argc, argv)); }
