#pragma once
// Whole files written so that a file with the final name is always complete: the contents go to
// "<path>.tmp", are flushed to disk, and the temporary file is renamed. A failed write (a full
// disk, a file-size limit) throws an IoError naming the path and the system's reason, and removes
// the temporary file.
#include <stdexcept>
#include <string>

namespace tlsph
{
class IoError : public std::runtime_error
{
  public:
    using std::runtime_error::runtime_error;
};

// "could not <what> '<path>': <strerror(errno)>"
[[noreturn]] void throwIoError(std::string const& what, std::string const& path, int err);

void writeFileAtomically(std::string const& path, std::string const& contents);
// Renames a finished temporary file onto its final name (flushed to disk first).
void commitFile(std::string const& tmp, std::string const& path);
} // namespace tlsph
