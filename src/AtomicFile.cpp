#include "AtomicFile.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fcntl.h>
#include <unistd.h>

namespace tlsph
{
void throwIoError(std::string const& what, std::string const& path, int err)
{
    throw IoError("could not " + what + " '" + path + "': " + std::strerror(err));
}

namespace
{
void writeAll(int fd, char const* data, std::size_t size, std::string const& path)
{
    while (size > 0)
    {
        ssize_t const w = ::write(fd, data, size);
        if (w < 0 && errno == EINTR)
            continue;
        if (w < 0)
            throwIoError("write", path, errno);
        data += w;
        size -= std::size_t(w);
    }
}
} // namespace

void writeFileAtomically(std::string const& path, std::string const& contents)
{
    std::string const tmp = path + ".tmp";
    int const fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0)
        throwIoError("create", tmp, errno);
    try
    {
        writeAll(fd, contents.data(), contents.size(), path);
        if (::fsync(fd) != 0)
            throwIoError("flush", path, errno);
    }
    catch (...)
    {
        ::close(fd);
        ::unlink(tmp.c_str());
        throw;
    }
    if (::close(fd) != 0)
    {
        int const err = errno;
        ::unlink(tmp.c_str());
        throwIoError("close", tmp, err);
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
    {
        int const err = errno;
        ::unlink(tmp.c_str());
        throwIoError("rename '" + tmp + "' to", path, err);
    }
}

void commitFile(std::string const& tmp, std::string const& path)
{
    int const fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
    int err = 0;
    if (fd < 0)
        err = errno;
    else
    {
        if (::fsync(fd) != 0)
            err = errno;
        ::close(fd);
    }
    if (err == 0 && std::rename(tmp.c_str(), path.c_str()) != 0)
        err = errno;
    if (err != 0)
    {
        ::unlink(tmp.c_str());
        throwIoError("finish", path, err);
    }
}
} // namespace tlsph
