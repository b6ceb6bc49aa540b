// study/src/fitness_plot.cpp: averaging generations.csv over runs and scripting gnuplot.
#include "study/fitness_plot.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <system_error>

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "evolution/summary.h"
#include "storage/atomic_file.h"
#include "storage/csv.h"
#include "storage/generations_csv.h"
#include "storage/output_folder.h"
#include "storage/folders.h"

namespace study {

using namespace evolution;
using namespace storage;

namespace fs = std::filesystem;

namespace {

// Per stage, per generation, per run: (best, mean).
struct StageSeries {
    std::string name;
    std::map<int, std::vector<std::pair<double, double>>> byGeneration;
};

void readGenerations(const std::string& path, std::map<int, StageSeries>& stages)
{
    for (const GenerationRow& row : parseGenerationsCsv(readFile(path, kMaxReadBytes, PathOrigin::JobFolder), path)) {
        StageSeries& series = stages[row.stage];
        series.name = row.stageName;
        series.byGeneration[row.generation].emplace_back(row.best, row.mean);
    }
}

std::string quoteForShell(const std::string& text)
{
    std::string quoted = "'";
    for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

std::string quoteForGnuplot(const std::string& text)
{
    std::string quoted = "\"";
    for (char c : text) {
        if (c == '"' || c == '\\') quoted += '\\';
        quoted += c;
    }
    return quoted + "\"";
}

// The plot commands of all panels (emitted once per terminal).
std::string panels(const std::map<int, StageSeries>& stages, int runs)
{
    std::string text;
    for (const auto& [stage, series] : stages) {
        const std::string data = quoteForGnuplot("fitness-stage-" + std::to_string(stage) + ".dat");
        const std::string band = "min-max over " + std::to_string(runs) + " run" + (runs == 1 ? "" : "s");
        const int generations = series.byGeneration.empty() ? 1 : series.byGeneration.rbegin()->first + 1;
        text += "set xtics " + std::to_string(std::max(1, generations / 5)) + "\n";
        text += "set title " + quoteForGnuplot("stage " + std::to_string(stage) + ": " + series.name) + "\n";
        text += "plot " + data + " using 1:4:5 with filledcurves fc rgb '#1f4e9c' fs transparent solid 0.18 noborder title " +
                quoteForGnuplot("best, " + band) + ", \\\n";
        text += "     " + data + " using 1:7:8 with filledcurves fc rgb '#c0392b' fs transparent solid 0.18 noborder title " +
                quoteForGnuplot("mean, " + band) + ", \\\n";
        text += "     " + data + " using 1:3 with lines lw 2 lc rgb '#1f4e9c' title 'best (averaged over runs)', \\\n";
        text += "     " + data + " using 1:6 with lines lw 2 lc rgb '#c0392b' title 'population mean (averaged over runs)'\n";
    }
    return text;
}

// What a whole figure ends with: a PNG its IEND chunk (length 0, "IEND", CRC), an SVG its closing tag. A
// figure cut short by a full disk does not (gnuplot's cairo terminals may exit 0 after a failed write).
bool isWholeFigure(const std::string& name, const std::string& bytes)
{
    if (name == "fitness.png") {
        static constexpr char kSignature[] = "\x89PNG\r\n\x1a\n";
        static constexpr char kEnd[] = "\0\0\0\0IEND\xae\x42\x60\x82";
        return bytes.size() > 20 && bytes.compare(0, 8, kSignature, 8) == 0 &&
               bytes.compare(bytes.size() - 12, 12, kEnd, 12) == 0;
    }
    const std::size_t end = bytes.find_last_not_of(" \t\r\n");
    return bytes.find("<svg") != std::string::npos && end != std::string::npos && end >= 5 &&
           bytes.compare(end - 5, 6, "</svg>") == 0;
}

} // namespace

PlotResult plotFitness(const std::string& dir)
{
    std::vector<std::string> csvFiles;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw common::Error("plot " + dir + ": not a folder");
    for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        if (entry.is_directory() && name.rfind("run-", 0) == 0 && fs::exists(entry.path() / "generations.csv"))
            csvFiles.push_back((entry.path() / "generations.csv").string());
    }
    std::sort(csvFiles.begin(), csvFiles.end());
    if (csvFiles.empty()) throw common::Error("plot " + dir + ": no run-*/generations.csv");

    std::map<int, StageSeries> stages;
    for (const std::string& path : csvFiles) readGenerations(path, stages);
    if (stages.empty()) {
        // Every stage skipped (evolve --base-layers left nothing to evolve): a figure without a curve says nothing.
        PlotResult none;
        none.message = "figures: none (no generation was run: every stage was skipped)";
        return none;
    }
    std::string title = fs::path(dir).filename().string();
    try {
        const Manifest manifest = loadManifest(dir);
        const std::string name = manifest.experiment.value("name", std::string());
        const std::string id = manifest.experiment.value("id", std::string());
        const std::string section = manifest.experiment.value("paperSection", std::string());
        if (!name.empty()) title = name + (id.empty() ? "" : " (" + id + (section.empty() ? "" : ", paper section " + section) + ")");
    } catch (const common::Error&) {
        // A folder without a manifest still plots; only the title is poorer.
    }
    const int runs = static_cast<int>(csvFiles.size());

    PlotResult result;
    const fs::path figures = fs::path(dir) / "figures";
    try {
        storage::createJobSubfolder(figures.string());  // a link named figures/ is refused, never written through
    } catch (const common::Error& e) {
        throw common::Error(std::string("plot: ") + e.what());
    }
    for (const auto& [stage, series] : stages) {
        std::string data = "# generation runs best_mean best_min best_max mean_mean mean_min mean_max best_q1 best_q3 mean_q1 mean_q3\n";
        for (const auto& [generation, values] : series.byGeneration) {
            std::vector<double> best, mean;
            for (const auto& [b, m] : values) {
                best.push_back(b);
                mean.push_back(m);
            }
            const Summary sb = summarizeFinite(best), sm = summarizeFinite(mean);
            data += std::to_string(generation) + " " + std::to_string(values.size());
            for (double v : {sb.mean, sb.min, sb.max, sm.mean, sm.min, sm.max, sb.q1, sb.q3, sm.q1, sm.q3}) {
                data += ' ';
                data += formatNumber(v);
            }
            data += "\n";
        }
        const std::string path = (figures / ("fitness-stage-" + std::to_string(stage) + ".dat")).string();
        writeFileAtomic(path, data);
        result.files.push_back(path);
    }

    const int count = static_cast<int>(stages.size());
    const int width = 480 * std::min(count, 3), height = 360 * ((count + 2) / 3);
    const std::string layout = "set multiplot layout " + std::to_string((count + 2) / 3) + "," + std::to_string(std::min(count, 3)) +
                               " title " + quoteForGnuplot(title) + "\n";
    // The output names are variables, so the script run by hand draws fitness.png and .svg, and plot has gnuplot
    // write to temporaries (writeFileAtomic's names, so a killed job's are removed on resume); each figure is
    // checked whole and then written like every other file, so a figure is never seen half-written.
    std::string script = "# fitness.gp: written by evolve/plot; run in this folder with `gnuplot fitness.gp`.\n"
                         "if (!exists('pngfile')) pngfile = 'fitness.png'\n"
                         "if (!exists('svgfile')) svgfile = 'fitness.svg'\n"
                         "set datafile missing 'nan'\nset key bottom right font ',8'\nset grid\n"
                         "set xlabel 'generation'\nset ylabel 'fitness'\n";
    script += "set terminal pngcairo size " + std::to_string(width) + "," + std::to_string(height) + " font 'Sans,10'\n";
    script += "set output pngfile\n" + layout + panels(stages, runs) + "unset multiplot\nset output\n";
    script += "set terminal svg size " + std::to_string(width) + "," + std::to_string(height) + " font 'Sans,10'\n";
    script += "set output svgfile\n" + layout + panels(stages, runs) + "unset multiplot\nset output\n";
    const std::string scriptPath = (figures / "fitness.gp").string();
    writeFileAtomic(scriptPath, script);
    result.files.push_back(scriptPath);

    if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
        result.message = "gnuplot not found on PATH: figures skipped (the .dat and .gp files are in " + figures.string() + ")";
        return result;
    }
    const std::string suffix = ".tmp." + std::to_string(static_cast<long long>(::getpid()));
    const std::string command = "cd " + quoteForShell(figures.string()) + " && gnuplot -e " +
                                quoteForShell("pngfile='fitness.png" + suffix + "'; svgfile='fitness.svg" + suffix + "'") +
                                " fitness.gp 2>&1";
    const auto removeTemporaries = [&] {
        for (const char* name : {"fitness.png", "fitness.svg"}) fs::remove(figures / (name + suffix), ec);
    };
    const auto fail = [&](const std::string& why) {
        removeTemporaries();
        result.failed = true;
        result.message = "figures: " + why + "; no figure was installed (draw them again with `plot " + dir + "`)";
        return result;
    };
    removeTemporaries();  // gnuplot opens its outputs following links: one planted at a temporary's name goes first
    std::string output;
    std::FILE* pipe = popen(command.c_str(), "r");
    if (pipe == nullptr) return fail(std::string("cannot start gnuplot: ") + std::strerror(errno));
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
    const int status = pclose(pipe);
    if (status != 0) {
        const std::string first = output.substr(0, output.find('\n'));
        return fail("gnuplot failed (exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                    (first.empty() ? "" : ": " + first) + ")");
    }
    for (const char* name : {"fitness.png", "fitness.svg"}) {
        const fs::path written = figures / (name + suffix);
        std::string bytes;
        try {
            bytes = readFile(written.string());
        } catch (const common::Error& e) {
            return fail(std::string("gnuplot wrote no ") + name + " (" + e.what() + ")");
        }
        if (!isWholeFigure(name, bytes))
            return fail(std::string("gnuplot's ") + name + " is incomplete (" + std::to_string(bytes.size()) +
                        " bytes; a full disk?)");
        try {
            writeFileAtomic((figures / name).string(), bytes);
        } catch (const common::Error& e) {
            return fail(e.what());
        }
        fs::remove(written, ec);
        result.files.push_back((figures / name).string());
    }
    result.plotted = true;
    result.message = "figures: " + (figures / "fitness.png").string() + " and " + (figures / "fitness.svg").string();
    return result;
}

} // namespace study
