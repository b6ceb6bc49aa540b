// storage/src/append_file.cpp: appends that are on disk when they return.
#include "storage/append_file.h"

#include <cerrno>
#include <cstring>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/error.h"
#include "storage/atomic_file.h"

namespace storage {

namespace {

[[noreturn]] void failWrite(const std::string& path, int error)
{
    throw common::Error("cannot write " + path + ": " + std::strerror(error));
}

}  // namespace

AppendFile::AppendFile(std::string path, std::size_t size) : m_path(std::move(path))
{
    // Never through a link or into a FIFO planted in the folder: refused by name (openJobFile).
    const int fd = openJobFile(m_path, O_WRONLY | O_APPEND, "write");
    struct stat info {};
    int error = 0;
    if (::fstat(fd, &info) != 0)
        error = errno;
    else if (static_cast<std::size_t>(info.st_size) < size)
        error = EINVAL;  // the caller measured another file
    else if (static_cast<std::size_t>(info.st_size) > size && ::ftruncate(fd, static_cast<off_t>(size)) != 0)
        error = errno;
    if (error == 0 && ::fsync(fd) != 0) error = errno;
    if (error != 0) {
        ::close(fd);
        failWrite(m_path, error);
    }
    m_fd = fd;
    m_size = size;
}

AppendFile::~AppendFile() { close(); }

AppendFile::AppendFile(AppendFile&& other) noexcept
    : m_path(std::move(other.m_path)), m_fd(std::exchange(other.m_fd, -1)), m_size(other.m_size)
{}

AppendFile& AppendFile::operator=(AppendFile&& other) noexcept
{
    if (this != &other) {
        close();
        m_path = std::move(other.m_path);
        m_fd = std::exchange(other.m_fd, -1);
        m_size = other.m_size;
    }
    return *this;
}

void AppendFile::close()
{
    if (m_fd >= 0) ::close(m_fd);
    m_fd = -1;
}

void AppendFile::append(const std::string& text)
{
    const char* data = text.data();
    std::size_t left = text.size();
    int error = 0;
    while (left > 0) {
        const ssize_t wrote = ::write(m_fd, data, left);
        if (wrote < 0) {
            if (errno == EINTR) continue;
            error = errno;
            break;
        }
        data += wrote;
        left -= static_cast<std::size_t>(wrote);
    }
    if (error == 0 && ::fsync(m_fd) != 0) error = errno;
    if (error != 0) {
        // Whole lines only: a partial row would be cut back on resume anyway, but a reader meanwhile sees none.
        if (::ftruncate(m_fd, static_cast<off_t>(m_size)) == 0) (void)::fsync(m_fd);
        failWrite(m_path, error);
    }
    m_size += text.size();
}

}  // namespace storage
