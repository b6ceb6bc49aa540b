// storage/user_file.h: the one read of a file a user hands a tool, refused above its kind's size before parsing.
#pragma once

#include <cstddef>
#include <string>

namespace storage {

/// The kinds of file the tools read as a whole and parse, each with the largest size it may have.
enum class FileKind {
    Experiment,  ///< `--config`, an experiment file
    World,       ///< `--world FILE`, a world profile
    Controller,  ///< `stage-<k>-best.json`, `best.json`
    Layer,       ///< `layer-<name>.json`, `--base-layers`
    Checkpoint,  ///< `run-<r>/checkpoint.json`
    Manifest,    ///< `manifest.json`
    Summary,     ///< `summary.json`
    StudyPlan,   ///< `assets/studies/*.json`
    Layout,      ///< `assets/layouts/*.json`, a stage's "layout": "FILE"
};

/// "experiment", "layer", ...: how messages name the kind.
const char* toString(FileKind kind);

/// The largest file of `kind` readUserFile takes. 16 MiB for most, far above any real one (a controller
/// file is a few KB, a manifest with base layers tens of KB); 256 MiB for a checkpoint (the population,
/// up to 10^5 genomes: a 30-genome checkpoint is 27 KB). Parsing takes about 8 bytes of memory per byte of
/// text (a 91 MB layer file took 716 MB), so these also bound what a file can make a tool allocate.
std::size_t maxFileBytes(FileKind kind);

/// Reads the file at `path` of kind `kind`. A regular file larger than maxFileBytes(kind) is refused before
/// a byte is read: common::Error "PATH: N bytes, more than the M a KIND file may have". Anything else (a
/// FIFO, a device) is read up to that many bytes, then refused (readFile's message).
std::string readUserFile(const std::string& path, FileKind kind);

}  // namespace storage
