#include "TimeSeriesFile.hpp"

#include "AtomicFile.hpp"

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

namespace tlsph
{
TimeSeriesFile::TimeSeriesFile(std::string path, int fd, long size)
    : path_(std::move(path)), fd_(fd), committed_(size)
{
}

TimeSeriesFile::TimeSeriesFile(TimeSeriesFile&& o) noexcept
    : path_(std::move(o.path_)), fd_(o.fd_), committed_(o.committed_), buffer_(std::move(o.buffer_))
{
    o.fd_ = -1;
}

TimeSeriesFile::~TimeSeriesFile()
{
    if (fd_ >= 0)
    {
        try
        {
            flush();
        }
        catch (...)
        {
            // the run already failed or is failing: its error is the one reported
        }
        ::close(fd_);
    }
}

TimeSeriesFile TimeSeriesFile::create(std::string const& path, std::string const& header)
{
    int const fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0)
        throwIoError("create", path, errno);
    TimeSeriesFile f(path, fd, 0);
    f.append(header);
    f.flush();
    return f;
}

TimeSeriesFile TimeSeriesFile::resume(std::string const& path, std::string const& header,
                                      long keepUpToStep)
{
    std::vector<std::string> keep;
    {
        std::ifstream in(path);
        if (!in)
            return create(path, header);
        std::string line;
        bool first = true;
        auto const fields = std::count(header.begin(), header.end(), ',');
        while (std::getline(in, line))
        {
            if (first)
            {
                first = false;
                if (line != header)
                    throw std::runtime_error("'" + path +
                                             "' has other columns than this case writes; restart "
                                             "into another output folder (--output)");
                continue;
            }
            auto const comma = line.find(',');
            if (comma == std::string::npos || std::count(line.begin(), line.end(), ',') != fields)
                continue; // not a complete row
            try
            {
                if (std::stol(line.substr(0, comma)) <= keepUpToStep)
                    keep.push_back(line);
            }
            catch (std::exception const&)
            {
                // not a row of this program
            }
        }
    }
    TimeSeriesFile f = create(path, header);
    for (auto const& l : keep)
        f.append(l);
    f.flush();
    return f;
}

void TimeSeriesFile::append(std::string const& row)
{
    buffer_ += row;
    buffer_ += '\n';
    if (buffer_.size() >= 65536)
        flush();
}

void TimeSeriesFile::flush()
{
    char const* data = buffer_.data();
    std::size_t left = buffer_.size();
    while (left > 0)
    {
        ssize_t const w = ::write(fd_, data, left);
        if (w < 0 && errno == EINTR)
            continue;
        if (w < 0)
        {
            int const err = errno;
            buffer_.clear();
            // Back to the last complete row (and the write position with it).
            if (::ftruncate(fd_, off_t(committed_)) == 0)
                ::lseek(fd_, off_t(committed_), SEEK_SET);
            throwIoError("write", path_, err);
        }
        data += w;
        left -= std::size_t(w);
    }
    committed_ += long(buffer_.size());
    buffer_.clear();
}
} // namespace tlsph
