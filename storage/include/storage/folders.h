// storage/folders.h: folders created durably: each new folder's entry fsynced in its parent.
#pragma once

#include <string>
#include <system_error>

namespace storage {

/// fsyncs the folder `folder`, so the entries created or renamed in it survive a crash. A file system that
/// cannot fsync a folder (EINVAL) counts as done. Returns the OS error, or a cleared code.
std::error_code syncFolder(const std::string& folder);

/// Creates `path` and its missing parents, as std::filesystem::create_directories does, and fsyncs the parent
/// of each folder it creates, so a job's folder, its run-NNN/ and figures/ folders survive a crash like the
/// files written into them (writeFileAtomic fsyncs the folder it renames a file into, not that folder's
/// parent). Sets `error` (ENOTDIR where a file is in the way, the mkdir or fsync error otherwise) and returns
/// false on failure; a folder that already exists is no error.
bool createFolders(const std::string& path, std::error_code& error);

/// Creates (durably, as createFolders) the folder `path` a job keeps inside its output folder (run-<r>/,
/// figures/), whose parent exists. What is already there must be a real folder: a symbolic link (which would
/// take the job's files out of its folder) or a file is refused with common::Error "PATH is a symbolic link,
/// not a folder: remove it"; other failures throw "cannot create PATH: reason".
void createJobSubfolder(const std::string& path);

}  // namespace storage
