#pragma once
// Reading a YAML case file with errors a user can act on: every message names the file, the
// line and column, the key (as a dotted path), what was found and what was expected.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tlsph
{
class CaseError : public std::runtime_error
{
  public:
    using std::runtime_error::runtime_error;
};

// Closest candidate by edit distance, if close enough to be a plausible typo ("" otherwise).
std::string didYouMean(std::string const& word, std::vector<std::string> const& candidates);

class CaseNode
{
  public:
    // Loads and parses `file`; YAML syntax errors become CaseErrors with the position. The file
    // must be a regular file of at most maxCaseFileBytes, of at most 1e7 values with its YAML
    // aliases expanded.
    static CaseNode load(std::string const& file);
    static constexpr unsigned long long maxCaseFileBytes = 16ull << 20;

    CaseNode(YAML::Node node, std::string file, std::string path);

    std::string const& file() const { return file_; }
    std::string const& path() const { return path_; }
    YAML::Node const& yaml() const { return node_; }
    std::string where() const; // "file:line:col"

    bool has(std::string const& key) const;
    CaseNode child(std::string const& key) const;         // required map entry
    std::optional<CaseNode> optionalChild(std::string const& key) const;
    std::vector<CaseNode> sequence(std::string const& key) const; // required sequence
    std::vector<CaseNode> elements() const;                        // this node as a sequence

    // Rejects keys not in `allowed`, suggesting the closest allowed one.
    void allowOnly(std::vector<std::string> const& allowed) const;

    std::string getString(std::string const& key) const;
    std::string getString(std::string const& key, std::string const& fallback) const;
    std::string getChoice(std::string const& key, std::vector<std::string> const& choices,
                          std::optional<std::string> fallback = std::nullopt) const;
    bool getBool(std::string const& key, bool fallback) const;

    // Numbers with an allowed interval; `lo`/`hi` are inclusive unless the *Open flags say so.
    struct Range
    {
        double lo = -1e308, hi = 1e308;
        bool loOpen = false, hiOpen = false;
        std::string describe() const;
    };
    static Range positive() { return {0.0, 1e308, true, false}; }
    static Range nonNegative() { return {0.0, 1e308, false, false}; }
    static Range between(double lo, double hi) { return {lo, hi, false, false}; }
    static Range any() { return {}; }

    double getDouble(std::string const& key, Range range = any()) const;
    double getDouble(std::string const& key, double fallback, Range range) const;
    long getInt(std::string const& key, long lo, long hi) const;
    long getInt(std::string const& key, long fallback, long lo, long hi) const;
    std::vector<double> getVector(std::string const& key, std::size_t size, Range range = any()) const;
    std::vector<double> getVector(std::string const& key, std::vector<double> const& fallback,
                                  Range range = any()) const;

    // The value of this node itself.
    double asDouble(Range range = any()) const;

    [[noreturn]] void fail(std::string const& key, std::string const& found,
                           std::string const& expected) const;
    [[noreturn]] void failHere(std::string const& message) const;

  private:
    // `key:` with no value (YAML null) is an error at the key's line, never the key left out.
    [[noreturn]] void failNoValue(std::string const& key) const;
    std::string keyPath(std::string const& key) const;
    std::string whereOf(YAML::Node const& n) const;
    YAML::Node node_;
    std::string file_;
    std::string path_;
};
} // namespace tlsph
