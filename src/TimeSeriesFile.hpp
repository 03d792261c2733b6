#pragma once
// The time series (timeseries.csv): rows appended in memory and written out at flush() (every
// 64 KiB, at checkpoints and at the end). The file only ever ends with complete rows: a write
// that fails (a full disk, a file-size limit) cuts the file back to its last complete row and
// throws an IoError with the path and the reason.
#include <string>

namespace tlsph
{
class TimeSeriesFile
{
  public:
    // Creates the file with `header` (a new run), or opens it to append after keeping the rows
    // with a step <= keepUpToStep (a restart in the same folder).
    static TimeSeriesFile create(std::string const& path, std::string const& header);
    static TimeSeriesFile resume(std::string const& path, std::string const& header,
                                 long keepUpToStep);
    TimeSeriesFile(TimeSeriesFile&& o) noexcept;
    TimeSeriesFile& operator=(TimeSeriesFile&&) = delete;
    TimeSeriesFile(TimeSeriesFile const&) = delete;
    ~TimeSeriesFile();

    void append(std::string const& row); // one line, without its newline
    void flush();
    std::string const& path() const { return path_; }

  private:
    TimeSeriesFile(std::string path, int fd, long size);
    std::string path_;
    int fd_ = -1;
    long committed_ = 0; // bytes on disk, all complete rows
    std::string buffer_;
};
} // namespace tlsph
