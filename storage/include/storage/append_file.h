// storage/append_file.h: a file that grows by appends, each flushed to disk before it returns.
#pragma once

#include <cstddef>
#include <string>

namespace storage {

/// An existing file open for appending (generations.csv: one row a generation, whatever the run's age).
/// `append` writes its whole text at the end and fsyncs the file before returning, so a crash keeps every
/// append that returned; one cut short by a crash leaves a partial last line, which the owner cuts back
/// on resume (the constructor's `size`). Move-only; closes the file on destruction.
class AppendFile {
public:
    AppendFile() = default;
    /// Opens the existing file `path` and cuts it to its first `size` bytes (fsynced), where appends then go.
    /// Throws common::Error "cannot write PATH: reason" (missing file, unwritable, `size` beyond its end).
    AppendFile(std::string path, std::size_t size);
    ~AppendFile();
    AppendFile(AppendFile&& other) noexcept;
    AppendFile& operator=(AppendFile&& other) noexcept;
    AppendFile(const AppendFile&) = delete;
    AppendFile& operator=(const AppendFile&) = delete;

    /// Writes `text` at the end and fsyncs. On failure (full disk) the file is cut back to its size before
    /// the call, as far as the OS allows, and common::Error "cannot write PATH: reason" is thrown.
    void append(const std::string& text);
    /// False for a default-constructed or moved-from file.
    bool isOpen() const { return m_fd >= 0; }
    /// The file's size in bytes (what it held after the constructor plus every append).
    std::size_t size() const { return m_size; }

private:
    void close();

    std::string m_path;
    int m_fd = -1;
    std::size_t m_size = 0;
};

}  // namespace storage
