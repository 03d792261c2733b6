#include "CaseReader.hpp"
#include "NumberText.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

namespace tlsph
{
namespace
{
std::size_t editDistance(std::string const& a, std::string const& b)
{
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
    {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

// A text as a message quotes it: at most 60 characters (a pasted 5 MB value is not echoed).
std::string shortened(std::string const& text)
{
    if (text.size() <= 60)
        return text;
    return text.substr(0, 60) + "... (" + std::to_string(text.size()) + " characters)";
}

std::string describeNode(YAML::Node const& n)
{
    if (!n.IsDefined() || n.IsNull())
        return "nothing";
    if (n.IsScalar())
        return "'" + shortened(n.Scalar()) + "'";
    if (n.IsSequence())
        return "a list of " + std::to_string(n.size()) + " items";
    return "a map";
}

std::string formatNumber(double v)
{
    std::ostringstream os;
    os << v;
    return os.str();
}
} // namespace

std::string didYouMean(std::string const& word, std::vector<std::string> const& candidates)
{
    std::string best;
    std::size_t bestDistance = std::string::npos;
    for (auto const& c : candidates)
    {
        std::size_t const d = editDistance(word, c);
        if (d < bestDistance)
        {
            bestDistance = d;
            best = c;
        }
    }
    std::size_t const limit = std::max<std::size_t>(2, word.size() / 3);
    return bestDistance <= limit ? best : "";
}

namespace
{
std::string lineOf(YAML::Node const& n)
{
    return std::to_string(n.Mark().line + 1);
}

std::string lineAndColumnOf(YAML::Node const& n)
{
    return "line " + lineOf(n) + ", column " + std::to_string(n.Mark().column + 1);
}

// yaml-cpp keeps every entry of a map with a repeated key (lookups return the first), so a
// repeated key is found by walking the tree. Reported at the second occurrence.
void rejectDuplicateKeys(YAML::Node const& n, std::string const& file, std::string const& path)
{
    if (n.IsSequence())
        for (std::size_t i = 0; i < n.size(); ++i)
            rejectDuplicateKeys(n[i], file, path + "[" + std::to_string(i) + "]");
    if (!n.IsMap())
        return;
    std::map<std::string, YAML::Node> seen;
    for (auto it = n.begin(); it != n.end(); ++it)
    {
        if (!it->first.IsScalar()) // a complex key such as `[a, b]: 1`: never a case key
        {
            rejectDuplicateKeys(it->second, file, path);
            continue;
        }
        std::string const key = it->first.Scalar();
        std::string const keyPath = path.empty() ? key : path + "." + key;
        auto const [first, inserted] = seen.emplace(key, it->first);
        if (!inserted)
        {
            auto const m = it->first.Mark();
            throw CaseError(file + ":" + std::to_string(m.line + 1) + ":" +
                            std::to_string(m.column + 1) + ": key '" + keyPath +
                            "' appears twice in the same map (first at " +
                            lineAndColumnOf(first->second) +
                            "): found a duplicate key, expected each key at most once (remove "
                            "one of them)");
        }
        rejectDuplicateKeys(it->second, file, keyPath);
    }
}

// The line (1-based) where the second document of `file` begins: its '---' marker, or else
// the first line of its content.
int secondDocumentLine(std::string const& file, YAML::Node const& second)
{
    std::ifstream in(file);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);)
        lines.push_back(l);
    int const content = std::min(int(lines.size()) - 1, std::max(0, second.Mark().line));
    for (int l = content; l >= 0; --l)
    {
        std::string const& text = lines[std::size_t(l)];
        if (text.rfind("---", 0) == 0)
            return l + 1;
        bool const blank = text.find_first_not_of(" \t\r") == std::string::npos;
        if (l != content && !blank && text[text.find_first_not_of(" \t")] != '#')
            break;
    }
    return content + 1;
}
} // namespace

namespace
{
// YAML aliases (*name) are read with a budget: the key checks walk the tree with every alias
// expanded, and 12 nested levels of aliases in a 1 kB file expand to 10^12 values (the checks
// hung). The events of a parse give each anchor's expanded size, so the sum is known in one pass
// over the text, before any tree is walked.
struct AliasBudget : YAML::EventHandler
{
    static constexpr double limit = 1e6; // values, aliases expanded
    struct Exceeded // thrown out of the parser: yaml-cpp made 10^7 events of one fuzzed 2 kB file
    {
    };

    void OnDocumentStart(YAML::Mark const&) override {}
    void OnDocumentEnd() override {}
    void OnNull(YAML::Mark const& mark, YAML::anchor_t anchor) override { leaf(mark, anchor); }
    void OnAlias(YAML::Mark const& mark, YAML::anchor_t anchor) override
    {
        progress(mark);
        sawAlias = true;
        for (auto const& o : open)
            if (o.first == anchor) // inside the node it names: a cycle (the tree walks recursed for ever)
            {
                cycle = true;
                where = mark;
                throw Exceeded{};
            }
        auto const it = sizes.find(anchor);
        add(mark, it == sizes.end() ? 1.0 : it->second);
    }
    void OnScalar(YAML::Mark const& mark, std::string const&, YAML::anchor_t anchor, std::string const&) override
    {
        leaf(mark, anchor);
    }
    void OnSequenceStart(YAML::Mark const& mark, std::string const&, YAML::anchor_t anchor,
                         YAML::EmitterStyle::value) override
    {
        progress(mark);
        open.push_back({anchor, 1.0});
    }
    void OnSequenceEnd() override { close(); }
    void OnMapStart(YAML::Mark const& mark, std::string const&, YAML::anchor_t anchor,
                    YAML::EmitterStyle::value) override
    {
        progress(mark);
        open.push_back({anchor, 1.0});
    }
    void OnMapEnd() override { close(); }

    bool exceeded = false, sawAlias = false, cycle = false, stalled = false;
    YAML::Mark where; // the value that passed the limit
    double total = 0.0;

  private:
    void leaf(YAML::Mark const& mark, YAML::anchor_t anchor)
    {
        progress(mark);
        if (anchor)
            sizes[anchor] = 1.0;
        add(mark, 1.0);
    }
    void close()
    {
        auto const [anchor, n] = open.back();
        open.pop_back();
        if (anchor)
            sizes[anchor] = n;
        if (open.empty())
            total += n;
        else
            open.back().second += n;
    }
    void add(YAML::Mark const& mark, double n)
    {
        (open.empty() ? total : open.back().second) += n;
        double sum = total;
        for (auto const& o : open)
            sum += o.second;
        if (sum > limit && !exceeded)
        {
            exceeded = true;
            where = mark;
            throw Exceeded{};
        }
    }
    // yaml-cpp repeats some malformed flow collections without reading on: every value takes at
    // least one character, so 10^4 events at one place are such a loop (under the fuzzer's
    // sanitizers the 10^6 values of the budget took 14 s to reach).
    void progress(YAML::Mark const& mark)
    {
        if (mark.pos != lastPos)
        {
            lastPos = mark.pos;
            samePlace = 0;
        }
        else if (++samePlace > 10000)
        {
            stalled = true;
            where = mark;
            throw Exceeded{};
        }
    }
    std::vector<std::pair<YAML::anchor_t, double>> open;
    std::map<YAML::anchor_t, double> sizes;
    int lastPos = -1;
    long samePlace = 0;
};

// The case file's text: a regular file (a FIFO blocked for ever) of at most maxCaseFileBytes.
std::string readCaseText(std::string const& file)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    auto const status = fs::status(file, ec);
    if (ec || !fs::exists(status))
        throw CaseError(file + ": cannot open the case file (" + (ec ? ec.message() : "no such file") + ")");
    if (!fs::is_regular_file(status))
        throw CaseError(file + ": the case file is not a regular file (a folder, a pipe or a device), expected a "
                               "YAML file");
    auto const size = fs::file_size(file, ec);
    if (ec)
        throw CaseError(file + ": cannot read the case file's size (" + ec.message() + ")");
    if (size > CaseNode::maxCaseFileBytes)
        throw CaseError(file + ": the case file has " + std::to_string(size) + " bytes, expected at most " +
                        std::to_string(CaseNode::maxCaseFileBytes) +
                        " (16 MiB): particle positions belong in a particle file (shape: file), surfaces in a mesh");
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw CaseError(file + ": cannot open the case file (" + std::strerror(errno) + ")");
    std::string text(std::size_t(size), '\0');
    in.read(text.data(), std::streamsize(size));
    text.resize(std::size_t(in.gcount()));
    return text;
}
} // namespace

CaseNode CaseNode::load(std::string const& file)
{
    std::string const text = readCaseText(file);
    try
    {
        {
            std::istringstream events(text);
            YAML::Parser parser(events);
            AliasBudget budget;
            try
            {
                while (parser.HandleNextDocument(budget))
                {
                }
            }
            catch (AliasBudget::Exceeded const&)
            {
            }
            std::string const at = file + ":" + std::to_string(budget.where.line + 1) + ":" +
                                   std::to_string(budget.where.column + 1);
            if (budget.cycle)
                throw CaseError(at + ": YAML syntax error: found a YAML alias (*name) inside the node its anchor (&name) names, "
                                     "expected an alias after the end of the node it repeats");
            if (budget.stalled)
                throw CaseError(at + ": YAML syntax error: the parser repeats here without reading on (a malformed "
                                     "flow collection), expected YAML that parses");
            if (budget.exceeded && budget.sawAlias)
                throw CaseError(at + ": found YAML aliases (*name) that expand the case to more than 1e6 values, "
                                     "expected a case of at most 1e6 values with its aliases written out");
            if (budget.exceeded)
                throw CaseError(at + ": YAML syntax error: more than 1e6 values by this line (the parser repeats some "
                                     "malformed flow collections), expected a case of at most 1e6 values");
        }
        std::istringstream in(text);
        std::vector<YAML::Node> const documents = YAML::LoadAll(in);
        YAML::Node const root = documents.empty() ? YAML::Node() : documents.front();
        if (!root.IsMap())
            throw CaseError(file + ":1:1: the case file must be a YAML map of keys (found " +
                            describeNode(root) + ")");
        if (documents.size() > 1)
        {
            YAML::Node const& second = documents[1];
            std::string const held = second.IsMap() && second.size() > 0
                                         ? "holding key '" + second.begin()->first.Scalar() +
                                               "' at line " + lineOf(second.begin()->first)
                                         : "holding " + describeNode(second);
            throw CaseError(file + ":" + std::to_string(secondDocumentLine(file, second)) +
                            ":1: found a second YAML document (" + held +
                            ", which would be ignored), expected one document per case file: "
                            "remove this '---' line and merge the keys into the first document");
        }
        rejectDuplicateKeys(root, file, "");
        return CaseNode(root, file, "");
    }
    catch (YAML::Exception const& e)
    {
        throw CaseError(file + ":" + std::to_string(e.mark.line + 1) + ":" +
                        std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
    }
}

CaseNode::CaseNode(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path))
{
}

std::string CaseNode::whereOf(YAML::Node const& n) const
{
    auto const m = n.Mark();
    if (m.line < 0)
        return where();
    return file_ + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::string CaseNode::where() const
{
    auto const m = node_.Mark();
    if (m.line < 0)
        return file_;
    return file_ + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::string CaseNode::keyPath(std::string const& key) const
{
    return path_.empty() ? key : path_ + "." + key;
}

void CaseNode::fail(std::string const& key, std::string const& found, std::string const& expected) const
{
    YAML::Node const n = node_.IsMap() ? node_[key] : YAML::Node();
    std::string const loc = n.IsDefined() ? whereOf(n) : where();
    throw CaseError(loc + ": key '" + keyPath(key) + "': found " + found + ", expected " + expected);
}

void CaseNode::failHere(std::string const& message) const
{
    throw CaseError(where() + ": " + (path_.empty() ? "" : "key '" + path_ + "': ") + message);
}

bool CaseNode::has(std::string const& key) const
{
    if (!node_.IsMap())
        return false;
    YAML::Node const n = node_[key];
    if (!n.IsDefined())
        return false;
    // `key:` with nothing after it is not the key left out: an empty `contact:` read as absent
    // turned contact off, where `contact: {}` turns it on.
    if (n.IsNull())
        failNoValue(key);
    return true;
}

void CaseNode::failNoValue(std::string const& key) const
{
    // At the key's line: an empty value's own mark is where the next line starts.
    std::string loc = where();
    for (auto it = node_.begin(); it != node_.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == key)
            loc = whereOf(it->first);
    throw CaseError(loc + ": key '" + keyPath(key) +
                    "': found nothing (the key has no value), expected a value, or the key left out for its default");
}

CaseNode CaseNode::child(std::string const& key) const
{
    if (!has(key))
        fail(key, "nothing (the key is missing)", "a value for this required key");
    return CaseNode(node_[key], file_, keyPath(key));
}

std::optional<CaseNode> CaseNode::optionalChild(std::string const& key) const
{
    if (!has(key))
        return std::nullopt;
    return CaseNode(node_[key], file_, keyPath(key));
}

std::vector<CaseNode> CaseNode::elements() const
{
    if (!node_.IsSequence())
        failHere("found " + describeNode(node_) + ", expected a list");
    std::vector<CaseNode> out;
    for (std::size_t i = 0; i < node_.size(); ++i)
        out.emplace_back(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
    return out;
}

std::vector<CaseNode> CaseNode::sequence(std::string const& key) const
{
    auto c = child(key);
    if (!c.node_.IsSequence())
        fail(key, describeNode(c.node_), "a list");
    return c.elements();
}

void CaseNode::allowOnly(std::vector<std::string> const& allowed) const
{
    if (!node_.IsMap())
        failHere("found " + describeNode(node_) + ", expected a map of keys");
    for (auto it = node_.begin(); it != node_.end(); ++it)
    {
        if (!it->first.IsScalar())
            throw CaseError(whereOf(it->first) + ": key '" + keyPath("?") + "': found " + describeNode(it->first) +
                            " as a key, expected a name");
        std::string const key = it->first.Scalar();
        if (std::find(allowed.begin(), allowed.end(), key) != allowed.end())
        {
            if (it->second.IsNull())
                failNoValue(key);
            continue;
        }
        std::string const suggestion = didYouMean(key, allowed);
        std::string list;
        for (auto const& a : allowed)
            list += (list.empty() ? "" : ", ") + a;
        throw CaseError(whereOf(it->first) + ": unknown key '" + keyPath(shortened(key)) + "'" +
                        (suggestion.empty() ? "" : " (did you mean '" + suggestion + "'?)") +
                        "; allowed here: " + list);
    }
}

std::string CaseNode::getString(std::string const& key) const
{
    auto const c = child(key);
    if (!c.node_.IsScalar())
        fail(key, describeNode(c.node_), "a single word or string");
    return c.node_.Scalar();
}

std::string CaseNode::getString(std::string const& key, std::string const& fallback) const
{
    return has(key) ? getString(key) : fallback;
}

std::string CaseNode::getChoice(std::string const& key, std::vector<std::string> const& choices,
                                std::optional<std::string> fallback) const
{
    if (!has(key) && fallback)
        return *fallback;
    std::string const v = getString(key);
    if (std::find(choices.begin(), choices.end(), v) != choices.end())
        return v;
    std::string list;
    for (auto const& c : choices)
        list += (list.empty() ? "" : ", ") + c;
    std::string const s = didYouMean(v, choices);
    fail(key, "'" + v + "'" + (s.empty() ? "" : " (did you mean '" + s + "'?)"), "one of: " + list);
}

bool CaseNode::getBool(std::string const& key, bool fallback) const
{
    if (!has(key))
        return fallback;
    std::string const v = getString(key);
    if (v == "true" || v == "yes" || v == "on")
        return true;
    if (v == "false" || v == "no" || v == "off")
        return false;
    fail(key, "'" + v + "'", "true or false");
}

std::string CaseNode::Range::describe() const
{
    bool const noLo = lo <= -1e308, noHi = hi >= 1e308;
    if (noLo && noHi)
        return "a number";
    if (noHi)
        return std::string("a number ") + (loOpen ? "> " : ">= ") + formatNumber(lo);
    if (noLo)
        return std::string("a number ") + (hiOpen ? "< " : "<= ") + formatNumber(hi);
    return std::string("a number in ") + (loOpen ? "(" : "[") + formatNumber(lo) + ", " +
           formatNumber(hi) + (hiOpen ? ")" : "]");
}

namespace
{
bool parseNumber(std::string const& s, double& v) { return readNumber(s, v) == NumberText::Number; }

// What a scalar that is not a number holds, for a message: 'text' (why).
std::string describeNotANumber(YAML::Node const& n)
{
    if (!n.IsScalar())
        return describeNode(n);
    double v = 0.0;
    NumberText const what = readNumber(n.Scalar(), v);
    if (what == NumberText::Number || what == NumberText::NotANumber)
        return describeNode(n);
    return describeNode(n) + " (" + whyNotANumber(n.Scalar(), what) + ")";
}

bool inRange(double v, CaseNode::Range const& r)
{
    bool const okLo = r.loOpen ? v > r.lo : v >= r.lo;
    bool const okHi = r.hiOpen ? v < r.hi : v <= r.hi;
    return okLo && okHi;
}
} // namespace

double CaseNode::asDouble(Range range) const
{
    double v = 0.0;
    if (!node_.IsScalar() || !parseNumber(node_.Scalar(), v))
        failHere("found " + describeNotANumber(node_) + ", expected " + range.describe());
    if (!inRange(v, range))
        failHere("found " + node_.Scalar() + ", expected " + range.describe());
    return v;
}

double CaseNode::getDouble(std::string const& key, Range range) const
{
    auto const c = child(key);
    double v = 0.0;
    if (!c.node_.IsScalar() || !parseNumber(c.node_.Scalar(), v))
        fail(key, describeNotANumber(c.node_), range.describe());
    if (!inRange(v, range))
        fail(key, c.node_.Scalar(), range.describe());
    return v;
}

double CaseNode::getDouble(std::string const& key, double fallback, Range range) const
{
    return has(key) ? getDouble(key, range) : fallback;
}

long CaseNode::getInt(std::string const& key, long lo, long hi) const
{
    auto const c = child(key);
    double v = 0.0;
    std::string const expected = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!c.node_.IsScalar() || !parseNumber(c.node_.Scalar(), v) || v != std::floor(v))
        fail(key, describeNotANumber(c.node_), expected);
    if (v < double(lo) || v > double(hi))
        fail(key, c.node_.Scalar(), expected);
    return long(v);
}

long CaseNode::getInt(std::string const& key, long fallback, long lo, long hi) const
{
    return has(key) ? getInt(key, lo, hi) : fallback;
}

std::vector<double> CaseNode::getVector(std::string const& key, std::size_t size, Range range) const
{
    auto const c = child(key);
    std::string const expected = "a list of " + std::to_string(size) + " numbers";
    if (!c.node_.IsSequence() || c.node_.size() != size)
        fail(key, describeNode(c.node_), expected);
    std::vector<double> out;
    for (auto const& e : c.elements())
        out.push_back(e.asDouble(range));
    return out;
}

std::vector<double> CaseNode::getVector(std::string const& key, std::vector<double> const& fallback,
                                        Range range) const
{
    return has(key) ? getVector(key, fallback.size(), range) : fallback;
}
} // namespace tlsph
