#include "CasePhysics.hpp"

#include "CaseModel.hpp"
#include "Checksum.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace tlsph
{
namespace
{
// Numbers in one form, so that 1.0e-3 and 0.001 are the same value.
std::string canonical(std::string const& scalar)
{
    char* end = nullptr;
    double const v = std::strtod(scalar.c_str(), &end);
    if (!scalar.empty() && end == scalar.c_str() + scalar.size() && std::isfinite(v))
        return fmt::format("{}", v); // shortest form that reads back to the same double
    return scalar;
}

bool excluded(std::string const& path)
{
    for (auto const& k : restartMayChange())
        if (path == k || path.rfind(k + ".", 0) == 0 || path.rfind(k + "[", 0) == 0)
            return true;
    return false;
}

void flatten(YAML::Node const& n, std::string const& path, std::vector<std::string>& lines)
{
    if (excluded(path))
        return;
    if (n.IsMap())
    {
        // Sorted by key through indices: assigning a YAML::Node (as std::sort would) assigns
        // the node it refers to, which would rewrite the case's own tree.
        std::vector<std::pair<std::string, YAML::Node>> entries;
        for (auto const& kv : n)
            entries.emplace_back(kv.first.Scalar(), kv.second);
        std::vector<std::size_t> order(entries.size());
        for (std::size_t k = 0; k < order.size(); ++k)
            order[k] = k;
        std::sort(order.begin(), order.end(),
                  [&](std::size_t a, std::size_t b) { return entries[a].first < entries[b].first; });
        for (std::size_t k : order)
            flatten(entries[k].second,
                    path.empty() ? entries[k].first : path + "." + entries[k].first, lines);
    }
    else if (n.IsSequence())
    {
        for (std::size_t k = 0; k < n.size(); ++k)
            flatten(n[k], path + "[" + std::to_string(k) + "]", lines);
        if (n.size() == 0)
            lines.push_back(path + " = []");
    }
    else if (n.IsScalar())
        lines.push_back(path + " = " + canonical(n.Scalar()));
    else
        lines.push_back(path + " = ~");
}

std::map<std::string, std::string> parse(std::string const& text)
{
    std::map<std::string, std::string> m;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
    {
        auto const eq = line.find(" = ");
        if (eq != std::string::npos)
            m[line.substr(0, eq)] = line.substr(eq + 3);
    }
    return m;
}
} // namespace

std::vector<std::string> restartMayChange()
{
    return {"description", "time.end_time", "time.max_steps", "output", "checkpoint", "probes"};
}

std::string casePhysics(CaseNode const& root, DynamicsCase const& c)
{
    std::vector<std::string> lines;
    flatten(root.yaml(), "", lines);
    for (std::size_t b = 0; b < c.bodies.size(); ++b)
        if (!c.bodies[b].file.empty())
        {
            std::ifstream in(c.bodies[b].file, std::ios::binary);
            std::stringstream ss;
            ss << in.rdbuf();
            Fnv1a f;
            f.add(ss.str());
            lines.push_back(fmt::format("bodies[{}].file contents = checksum {}", b, f.hex()));
        }
    std::string out;
    for (auto const& l : lines)
        out += l + "\n";
    return out;
}

std::vector<std::string> physicsDifferences(std::string const& saved, std::string const& now)
{
    auto const a = parse(saved), b = parse(now);
    std::vector<std::string> out;
    for (auto const& [k, v] : a)
    {
        auto const it = b.find(k);
        if (it == b.end())
            out.push_back(k + ": " + v + " -> (not given)");
        else if (it->second != v)
            out.push_back(k + ": " + v + " -> " + it->second);
    }
    for (auto const& [k, v] : b)
        if (!a.count(k))
            out.push_back(k + ": (not given) -> " + v);
    return out;
}
} // namespace tlsph
