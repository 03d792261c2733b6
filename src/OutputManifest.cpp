#include "OutputManifest.hpp"

#include "AtomicFile.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <fstream>

#include <fcntl.h>
#include <unistd.h>

namespace tlsph
{
namespace fs = std::filesystem;

namespace
{
std::string const header = "# files written by tlsph in this folder; --overwrite and restarts remove only these\n";

bool plainName(std::string const& n)
{
    return !n.empty() && n[0] != '#' && n != "." && n != ".." && n.find('/') == std::string::npos;
}
} // namespace

OutputManifest::OutputManifest(std::string folder) : folder_(std::move(folder))
{
    std::ifstream in(path(fileName));
    std::string line;
    while (std::getline(in, line))
        if (plainName(line) && listed_.insert(line).second)
            names_.push_back(line);
}

std::string OutputManifest::path(std::string const& name) const
{
    return (fs::path(folder_) / name).string();
}

bool OutputManifest::lists(std::string const& name) const
{
    return listed_.count(name) > 0;
}

void OutputManifest::add(std::string const& name)
{
    if (lists(name))
        return;
    std::string const list = path(fileName);
    bool const fresh = !fs::exists(list);
    int const fd = ::open(list.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0)
        throwIoError("open", list, errno);
    std::string const text = (fresh ? header : std::string()) + name + "\n";
    ssize_t const w = ::write(fd, text.data(), text.size());
    int const err = errno;
    ::close(fd);
    if (w != ssize_t(text.size()))
        throwIoError("append to", list, w < 0 ? err : ENOSPC);
    names_.push_back(name);
    listed_.insert(name);
}

void OutputManifest::remove(std::vector<std::string> const& names)
{
    std::error_code ignored;
    std::size_t removed = 0;
    for (auto const& name : names)
        if (listed_.erase(name) > 0)
        {
            if (!fs::is_directory(path(name), ignored))
                fs::remove(path(name), ignored);
            ++removed;
        }
    if (removed == 0)
        return;
    names_.erase(std::remove_if(names_.begin(), names_.end(), [&](std::string const& n) { return !lists(n); }),
                 names_.end());
    rewrite();
}

std::vector<std::string> OutputManifest::removeAll()
{
    std::error_code ignored;
    for (auto const& n : names_)
        for (std::string const& f : {n, n + ".tmp"}) // and its interrupted rewrite
            if (!fs::is_directory(path(f), ignored))
                fs::remove(path(f), ignored);
    names_.clear();
    listed_.clear();
    fs::remove(path(fileName), ignored);
    std::vector<std::string> kept;
    if (fs::is_directory(folder_))
        for (auto const& e : fs::directory_iterator(folder_))
        {
            std::string const n = e.path().filename().string();
            // A frame or checkpoint write that was interrupted: a name only tlsph writes.
            if (e.is_regular_file(ignored) &&
                (stepInName(n, "particles_", ".h5.tmp") >= 0 || stepInName(n, "checkpoint_", ".h5.tmp") >= 0))
                fs::remove(e.path(), ignored);
            else
                kept.push_back(n);
        }
    std::sort(kept.begin(), kept.end());
    return kept;
}

void OutputManifest::rewrite() const
{
    std::string text = header;
    for (auto const& n : names_)
        text += n + "\n";
    writeFileAtomically(path(fileName), text);
}

long stepInName(std::string const& name, std::string const& prefix, std::string const& suffix)
{
    if (name.size() < prefix.size() + suffix.size() + 9 || name.rfind(prefix, 0) != 0 ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
        return -1;
    std::string const digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    if (digits.size() > 18 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return -1;
    long const step = std::stol(digits);
    return fmt::format("{}{:09d}{}", prefix, step, suffix) == name ? step : -1;
}
} // namespace tlsph
