// study/src/fitness_plot.cpp: averaging generations.csv over runs and scripting gnuplot.
#include "study/fitness_plot.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <string_view>
#include <system_error>

#include <fcntl.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "evolution/summary.h"
#include "storage/atomic_file.h"
#include "storage/csv.h"
#include "storage/folders.h"
#include "storage/generations_csv.h"
#include "storage/output_folder.h"
#include "study/child_process.h"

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

// Whether text[i...] starts a well-formed UTF-8 sequence of a printable code point (U+00A0 and above, not a
// surrogate); returns its length, 0 if not.
std::size_t printableUtf8(const std::string& text, std::size_t i)
{
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(i);
    const std::size_t length = lead >= 0xf0 && lead <= 0xf4 ? 4
        : lead >= 0xe0                                      ? 3
        : lead >= 0xc2 && lead < 0xe0                       ? 2
                                                            : 0;
    if (length == 0 || i + length > text.size()) return 0;
    unsigned long code = lead & (length == 2 ? 0x1f : length == 3 ? 0x0f : 0x07);
    for (std::size_t k = 1; k < length; ++k) {
        if ((byte(i + k) & 0xc0) != 0x80) return 0;
        code = (code << 6) | (byte(i + k) & 0x3f);
    }
    const unsigned long smallest = length == 2 ? 0xa0 : length == 3 ? 0x800 : 0x10000;
    if (code < smallest || (code >= 0xd800 && code <= 0xdfff) || code > 0x10ffff) return 0;
    return length;
}

}  // namespace

std::string gnuplotText(const std::string& text)
{
    // A name from a file (stage names, id, paperSection, generations.csv, a folder name) reaches the script as
    // data only: gnuplot performs no back-quote (command) or @macro substitution inside single quotes and no
    // escape processing, and every byte kept is from this list, so nothing can end the string or mean code.
    // Letters and digits, a space and harmless punctuation (no quote, back-quote, backslash, @, $, ;, nor the
    // <, > and & an SVG would carry), and well-formed UTF-8 letters; anything else (a control character, a
    // newline) becomes '?'. The terminals are noenhanced, so _ ^ { } are shown as typed.
    static constexpr std::string_view kSafe = " -_.,:()[]+/#%=*!?~^{}|";
    std::string quoted = "'";
    for (std::size_t i = 0; i < text.size();) {
        const char c = text[i];
        const bool alphanumeric = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
        if (alphanumeric || kSafe.find(c) != std::string_view::npos) {
            quoted += c;
            ++i;
        } else if (const std::size_t length = printableUtf8(text, i); length > 0) {
            quoted += text.substr(i, length);
            i += length;
        } else {
            quoted += '?';
            ++i;
        }
    }
    return quoted + "'";
}

namespace {

// The plot commands of all panels (emitted once per terminal).
std::string panels(const std::map<int, StageSeries>& stages, int runs)
{
    std::string text;
    for (const auto& [stage, series] : stages) {
        const std::string data = gnuplotText("fitness-stage-" + std::to_string(stage) + ".dat");
        const std::string band = "min-max over " + std::to_string(runs) + " run" + (runs == 1 ? "" : "s");
        const int generations = series.byGeneration.empty() ? 1 : series.byGeneration.rbegin()->first + 1;
        text += "set xtics " + std::to_string(std::max(1, generations / 5)) + "\n";
        text += "set title " + gnuplotText("stage " + std::to_string(stage) + ": " + series.name) + "\n";
        text += "plot " + data +
            " using 1:4:5 with filledcurves fc rgb '#1f4e9c' fs transparent solid 0.18 noborder title " +
            gnuplotText("best, " + band) + ", \\\n";
        text += "     " + data +
            " using 1:7:8 with filledcurves fc rgb '#c0392b' fs transparent solid 0.18 noborder title " +
            gnuplotText("mean, " + band) + ", \\\n";
        text += "     " + data + " using 1:3 with lines lw 2 lc rgb '#1f4e9c' title 'best (averaged over runs)', \\\n";
        text += "     " + data +
            " using 1:6 with lines lw 2 lc rgb '#c0392b' title 'population mean (averaged over runs)'\n";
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

// "" once `path`'s content is on disk (fsync), else why not.
std::string syncFile(const std::string& path)
{
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) return "cannot open " + path + ": " + std::strerror(errno);
    const bool synced = ::fsync(fd) == 0;
    const int error = errno;
    ::close(fd);
    return synced ? "" : "cannot flush " + path + ": " + std::strerror(error);
}

void syncFolder(const fs::path& folder)
{
    const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

struct InstallOutcome {
    std::string error;           ///< empty: both installed
    bool halfInstalled = false;  ///< the first is installed, the second not, and the old first could not be put back
};

// Renames `firstNew` over `first` and `secondNew` over `second`, both or neither. The first is swapped in
// (renameat2 RENAME_EXCHANGE), so until the second is in place the old first is kept under firstNew's name and
// is swapped back if the second cannot be installed. A process killed between the two renames (microseconds)
// leaves the new first beside the old second, and the old first as a temporary a resume removes; a resume draws
// both again. On a file system without RENAME_EXCHANGE the first is renamed over the old one, which then
// cannot be put back: halfInstalled says so if the second fails.
InstallOutcome installPair(const fs::path& firstNew, const fs::path& first, const fs::path& secondNew,
                           const fs::path& second)
{
    InstallOutcome outcome;
    // A link, folder or device where the first goes would be swapped out and then removed: refused. (A rename over
    // the second replaces a link or device without following it, and fails on a folder: then the first is undone.)
    struct stat info {};
    if (::lstat(first.c_str(), &info) == 0 && !S_ISREG(info.st_mode)) {
        outcome.error = "cannot install " + first.string() + ": it exists and is not a regular file";
        return outcome;
    }
    enum class Old {
        Swapped,
        Absent,
        Replaced
    } old = Old::Swapped;
    if (::renameat2(AT_FDCWD, firstNew.c_str(), AT_FDCWD, first.c_str(), RENAME_EXCHANGE) != 0) {
        const int error = errno;
        const bool noOld = error == ENOENT && ::access(firstNew.c_str(), F_OK) == 0;
        if (!noOld && error != EINVAL && error != ENOSYS && error != EOPNOTSUPP) {
            outcome.error = "cannot install " + first.string() + ": " + std::strerror(error);
            return outcome;
        }
        if (::rename(firstNew.c_str(), first.c_str()) != 0) {
            outcome.error = "cannot install " + first.string() + ": " + std::strerror(errno);
            return outcome;
        }
        old = noOld ? Old::Absent : Old::Replaced;
    }
    if (::rename(secondNew.c_str(), second.c_str()) != 0) {
        const int error = errno;
        const bool undone = old == Old::Swapped
            ? ::renameat2(AT_FDCWD, firstNew.c_str(), AT_FDCWD, first.c_str(), RENAME_EXCHANGE) == 0
            : old == Old::Absent ? ::rename(first.c_str(), firstNew.c_str()) == 0
                                 : false;
        outcome.error = "cannot install " + second.string() + ": " + std::strerror(error);
        outcome.halfInstalled = !undone;
        return outcome;
    }
    std::error_code ec;
    if (old == Old::Swapped) fs::remove(firstNew, ec);  // the old first, swapped out
    syncFolder(first.parent_path());
    return outcome;
}

}  // namespace

PlotResult plotFitness(const std::string& dir, const PlotOptions& options)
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
        if (!name.empty())
            title = name + (id.empty() ? "" : " (" + id + (section.empty() ? "" : ", paper section " + section) + ")");
    } catch (const common::Error&) {
        // A folder without a manifest still plots; only the title is poorer.
    } catch (const nlohmann::json::exception&) {
        // So does one whose name, id or paperSection is not a string.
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
        std::string data = "# generation runs best_mean best_min best_max mean_mean mean_min mean_max best_q1 best_q3 "
                           "mean_q1 mean_q3\n";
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
    const std::string layout = "set multiplot layout " + std::to_string((count + 2) / 3) + "," +
        std::to_string(std::min(count, 3)) + " title " + gnuplotText(title) + "\n";
    // The output names are variables, so the script run by hand draws fitness.png and .svg, and plot has gnuplot
    // write to temporaries; both are checked whole and then renamed into place together.
    std::string script = "# fitness.gp: written by evolve/plot; run in this folder with `gnuplot fitness.gp`.\n"
                         "if (!exists('pngfile')) pngfile = 'fitness.png'\n"
                         "if (!exists('svgfile')) svgfile = 'fitness.svg'\n"
                         "set datafile missing 'nan'\nset key bottom right font ',8'\nset grid\n"
                         "set xlabel 'generation'\nset ylabel 'fitness'\n";
    script += "set terminal pngcairo noenhanced size " + std::to_string(width) + "," + std::to_string(height) +
        " font 'Sans,10'\n";
    script += "set output pngfile\n" + layout + panels(stages, runs) + "unset multiplot\nset output\n";
    script += "set terminal svg noenhanced size " + std::to_string(width) + "," + std::to_string(height) +
        " font 'Sans,10'\n";
    script += "set output svgfile\n" + layout + panels(stages, runs) + "unset multiplot\nset output\n";
    const std::string scriptPath = (figures / "fitness.gp").string();
    writeFileAtomic(scriptPath, script);
    result.files.push_back(scriptPath);

    const std::optional<std::string> gnuplot = findOnPath("gnuplot");
    if (!gnuplot) {
        result.message =
            "gnuplot not found on PATH: figures skipped (the .dat and .gp files are in " + figures.string() + ")";
        return result;
    }
    // gnuplot writes writeFileAtomic's temporary names, so a killed job's are removed by the next --resume.
    const std::string suffix = ".tmp." + std::to_string(static_cast<long long>(::getpid()));
    const fs::path pngTemporary = figures / ("fitness.png" + suffix), svgTemporary = figures / ("fitness.svg" + suffix);
    const fs::path png = figures / "fitness.png", svg = figures / "fitness.svg";
    const auto removeTemporaries = [&] {
        for (const fs::path& temporary : {pngTemporary, svgTemporary}) fs::remove(temporary, ec);
    };
    const auto fail = [&](const std::string& why) {
        removeTemporaries();
        result.failed = true;
        result.message =
            "figures: " + why + "; no figure was installed (draw them again with `plot " + shellWord(dir) + "`)";
        return result;
    };
    removeTemporaries();  // gnuplot opens its outputs following links: one planted at a temporary's name goes first
    // No shell: the arguments are fixed text and this process's pid.
    const ChildResult run = runChild(
        *gnuplot, {"-e", "pngfile='fitness.png" + suffix + "'; svgfile='fitness.svg" + suffix + "'", "fitness.gp"},
        figures.string(), options.stopRequest);
    if (run.end == ChildResult::End::Interrupted) {
        removeTemporaries();
        result.interrupted = true;
        result.signal = run.code;
        result.message = "figures: interrupted by signal " + std::to_string(run.code) + "; no figure was installed";
        return result;
    }
    if (run.end != ChildResult::End::Exited || run.code != 0) {
        const std::string first = run.output.substr(0, run.output.find('\n'));
        return fail("gnuplot " + describeEnd(run) + (first.empty() ? "" : ": " + first));
    }
    for (const fs::path& written : {pngTemporary, svgTemporary}) {
        const std::string name =
            written.filename().string().substr(0, written.filename().string().size() - suffix.size());
        std::string bytes;
        try {
            bytes = readFile(written.string());
        } catch (const common::Error& e) {
            return fail("gnuplot wrote no " + name + " (" + e.what() + ")");
        }
        if (!isWholeFigure(name, bytes))
            return fail("gnuplot's " + name + " is incomplete (" + std::to_string(bytes.size()) +
                        " bytes; a full disk?)");
        if (const std::string why = syncFile(written.string()); !why.empty()) return fail(why);
    }
    // Both are whole and on disk: both are installed or neither (installPair).
    if (const InstallOutcome installed = installPair(pngTemporary, png, svgTemporary, svg); !installed.error.empty()) {
        if (!installed.halfInstalled) return fail(installed.error);
        removeTemporaries();
        result.failed = true;
        result.message = "figures: " + installed.error +
            "; the new fitness.png is installed beside the old fitness.svg (draw them again with `plot " +
            shellWord(dir) + "`)";
        return result;
    }
    result.files.push_back(png.string());
    result.files.push_back(svg.string());
    result.plotted = true;
    result.message = "figures: " + png.string() + " and " + svg.string();
    return result;
}

}  // namespace study
