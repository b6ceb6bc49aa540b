// storage/src/manifest.cpp: the manifest, written and parsed with the strict reader.
#include "storage/manifest.h"

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "json_reader.h"
#include "storage/atomic_file.h"
#include "storage/controller_file.h"
#include "storage/json_text.h"
#include "storage/user_file.h"

namespace storage {

using namespace detail;

namespace {

constexpr const char* kManifestFormat = "evolve-manifest";

/// A command line has no small natural bound (one --set per setting), so only the list type is checked.
std::vector<std::string> readCommandLine(const Reader& r, const json& j, const std::string& path)
{
    const json& list = asList(r, j, path, std::numeric_limits<std::size_t>::max());
    std::vector<std::string> out;
    for (std::size_t i = 0; i < list.size(); ++i) out.push_back(asString(r, list[i], item(path, i)));
    return out;
}

/// Each resume is checked, and kept as written (so rewriting the manifest keeps its bytes).
void checkResumes(const Reader& r, const json& j)
{
    const json& list = asList(r, j, "resumes", std::numeric_limits<std::size_t>::max());
    for (std::size_t i = 0; i < list.size(); ++i) {
        const Object o(r, list[i], item("resumes", i), {"time", "threads", "ranks", "commandLine"});
        asString(r, o.require("time"), o.path("time"));
        asInt(r, o.require("threads"), o.path("threads"), 1, 1024);
        // Absent when the resume ran as one process, and in older manifests.
        if (const json* ranks = o.find("ranks")) asInt(r, *ranks, o.path("ranks"), 1);
        readCommandLine(r, o.require("commandLine"), o.path("commandLine"));
    }
}

}  // namespace

nlohmann::json toJson(const Manifest& manifest)
{
    nlohmann::json json;
    json["format"] = kManifestFormat;
    json["formatVersion"] = kManifestFormatVersion;
    json["programVersion"] = manifest.version;
    json["gitCommit"] = manifest.gitCommit;
    json["startTime"] = manifest.startTime;
    json["endTime"] = manifest.endTime.empty() ? nlohmann::json(nullptr) : nlohmann::json(manifest.endTime);
    json["threads"] = manifest.threads;
    json["ranks"] = manifest.ranks;
    json["commandLine"] = manifest.commandLine;
    json["resumes"] = manifest.resumes;
    json["runSeeds"] = manifest.runSeeds;
    json["baseLayers"] = toJson(manifest.baseLayers);
    json["experiment"] = manifest.experiment;
    return json;
}

Manifest manifestFromJson(const nlohmann::json& document, const std::string& source)
{
    const Reader r = fileReader(source, Writer::User, kManifestKind);
    const Object o(r, document, "",
                   {"format", "formatVersion", "programVersion", "gitCommit", "startTime", "endTime", "threads",
                    "ranks", "commandLine", "resumes", "runSeeds", "baseLayers", "experiment"});
    const json& format = o.require("format");
    if (!format.is_string() || format.get_ref<const std::string&>() != kManifestFormat) {
        r.fail("format",
               "expected \"" + std::string(kManifestFormat) + "\", got " + describe(format) +
                   " (not a file of this kind)");
    }
    const int version = asInt(r, o.require("formatVersion"), "formatVersion");
    if (version != kManifestFormatVersion) {
        r.fail("formatVersion",
               "unsupported version " + std::to_string(version) + "; this build reads version " +
                   std::to_string(kManifestFormatVersion));
    }
    Manifest manifest;
    // Kept as written: whoever resumes parses it with experimentFromJson (errors naming "...: experiment").
    const json& experiment = o.require("experiment");
    if (!experiment.is_object()) r.fail("experiment", "expected an object, got " + describe(experiment));
    manifest.experiment = experiment;
    if (const json* layers = o.find("baseLayers"); layers != nullptr && !layers->is_null()) {
        const json& list = asList(r, *layers, "baseLayers", kMaxListEntries);
        for (std::size_t i = 0; i < list.size(); ++i) {
            const std::string path = item("baseLayers", i);
            const Object lo(r, list[i], path, {"source", "layer"});
            BaseLayer layer;
            layer.source = asString(r, lo.require("source"), lo.path("source"));
            layer.layer = layerFromJson(lo.require("layer"), source + ": " + lo.path("layer"));
            manifest.baseLayers.push_back(std::move(layer));
        }
    }
    manifest.runSeeds = asUint64List(r, o.require("runSeeds"), "runSeeds");
    manifest.version = asString(r, o.require("programVersion"), "programVersion");
    manifest.gitCommit = asString(r, o.require("gitCommit"), "gitCommit");
    manifest.startTime = asString(r, o.require("startTime"), "startTime");
    // null until the job has finished.
    if (const json* end = o.find("endTime"); end != nullptr && !end->is_null()) {
        if (!end->is_string()) r.fail("endTime", "expected a string or null, got " + describe(*end));
        manifest.endTime = end->get<std::string>();
    }
    // --threads' range: the report of a folder starts this many threads for its reference scores.
    manifest.threads = asInt(r, o.require("threads"), "threads", 1, 1024);
    read(o, "ranks", manifest.ranks, 1);  // absent in manifests written before MPI runs
    manifest.commandLine = readCommandLine(r, o.require("commandLine"), "commandLine");
    if (const json* resumes = o.find("resumes")) {
        checkResumes(r, *resumes);
        manifest.resumes = *resumes;
    }
    return manifest;
}

void saveManifest(const std::string& dir, const Manifest& manifest)
{
    writeFileAtomic((std::filesystem::path(dir) / "manifest.json").string(), toJson(manifest).dump(2) + "\n");
}

Manifest loadManifest(const std::string& dir)
{
    const std::string path = (std::filesystem::path(dir) / "manifest.json").string();
    return manifestFromJson(parseJsonText(readUserFile(path, FileKind::Manifest), path), path);
}

}  // namespace storage
