#include "MeshFormats.hpp"

#include "NumberText.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>

namespace tlsph
{
namespace
{
using Point = std::array<double, 3>;

[[noreturn]] void fail(std::string const& what)
{
    throw std::runtime_error(what);
}

std::string readWhole(std::string const& file)
{
    std::error_code ec;
    double const bytes = double(std::filesystem::file_size(file, ec));
    if (ec)
        fail("cannot be read: " + ec.message());
    if (bytes > maxMeshFileBytes)
        fail(fmt::format("has {:.0f} bytes, more than the {:.0f} a mesh file may have", bytes, maxMeshFileBytes));
    std::string data(std::size_t(bytes), '\0');
    std::ifstream in(file, std::ios::binary);
    in.read(data.data(), std::streamsize(data.size()));
    if (std::size_t(in.gcount()) != data.size())
        fail("could not be read whole");
    return data;
}

// The lines of a text file, numbered from 1, without "\r" and without what follows `comment`.
class Lines
{
  public:
    Lines(std::string_view text, char comment) : text_(text), comment_(comment) {}
    bool next(std::string_view& line)
    {
        if (pos_ >= text_.size())
            return false;
        std::size_t end = text_.find('\n', pos_);
        if (end == std::string_view::npos)
            end = text_.size();
        line = text_.substr(pos_, end - pos_);
        pos_ = end + 1;
        ++number_;
        if (comment_ != '\0' && line.find(comment_) != std::string_view::npos)
            line = line.substr(0, line.find(comment_));
        if (!line.empty() && line.back() == '\r')
            line.remove_suffix(1);
        return true;
    }
    long number() const { return number_; }
    std::size_t offset() const { return std::min(pos_, text_.size()); } // after the last line read

  private:
    std::string_view text_;
    char comment_;
    std::size_t pos_ = 0;
    long number_ = 0;
};

std::vector<std::string_view> words(std::string_view line)
{
    std::vector<std::string_view> out;
    std::size_t k = 0;
    while (k < line.size())
    {
        while (k < line.size() && std::isspace(static_cast<unsigned char>(line[k])))
            ++k;
        std::size_t const start = k;
        while (k < line.size() && !std::isspace(static_cast<unsigned char>(line[k])))
            ++k;
        if (k > start)
            out.push_back(line.substr(start, k - start));
    }
    return out;
}

std::string shown(std::string_view w)
{
    std::string s(w.substr(0, 40));
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126)
            c = '?';
    return "'" + s + (w.size() > 40 ? "...'" : "'");
}

double coordinate(std::string_view w, long line)
{
    double v = 0.0;
    NumberText const r = readNumber(w, v);
    if (r != NumberText::Number)
        fail(fmt::format("fails at line {}: a coordinate {}: {}", line, shown(w), whyNotANumber(w, r)));
    return v;
}

// A whole non-negative (or, with `sign`, negative) integer of at most 18 digits.
long integer(std::string_view w, long line, bool sign = false)
{
    bool const negative = sign && !w.empty() && w[0] == '-';
    std::string_view const digits = negative ? w.substr(1) : w;
    if (digits.empty() || digits.size() > 18 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
        fail(fmt::format("fails at line {}: {} where a whole number belongs", line, shown(w)));
    long v = 0;
    for (char c : digits)
        v = 10 * v + (c - '0');
    return negative ? -v : v;
}

void addFan(std::vector<MeshTriangle>& out, std::vector<Point> const& v, std::vector<long> const& face)
{
    for (std::size_t k = 1; k + 1 < face.size(); ++k)
        out.push_back({v[std::size_t(face[0])], v[std::size_t(face[k])], v[std::size_t(face[k + 1])]});
}

// ------------------------------------------------------------------------------------------ STL
std::uint32_t littleUint32(char const* p)
{
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k)
        v = (v << 8) | static_cast<unsigned char>(p[k]);
    return v;
}

float littleFloat(char const* p)
{
    std::uint32_t const bits = littleUint32(p);
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

std::vector<MeshTriangle> readStl(std::string const& data)
{
    std::vector<MeshTriangle> out;
    if (data.size() >= 84 && 84.0 + 50.0 * double(littleUint32(data.data() + 80)) == double(data.size()))
    {
        std::size_t const n = littleUint32(data.data() + 80);
        out.reserve(n);
        for (std::size_t t = 0; t < n; ++t)
        {
            char const* p = data.data() + 84 + 50 * t + 12; // after the normal
            MeshTriangle tri;
            for (int c = 0; c < 3; ++c)
                for (int d = 0; d < 3; ++d)
                {
                    tri[c][d] = double(littleFloat(p + 12 * c + 4 * d));
                    if (!std::isfinite(tri[c][d]))
                        fail(fmt::format("has a coordinate that is not finite in triangle {} (byte {})", t + 1,
                                         84 + 50 * t + 12 + 12 * c + 4 * d));
                }
            out.push_back(tri);
        }
        return out;
    }
    std::size_t const first = data.find_first_not_of(" \t\r\n");
    if (first == std::string::npos || data.compare(first, 5, "solid") != 0)
        fail(fmt::format("is neither a binary STL (84 + 50 n bytes, n = {} from bytes 80-83, for {} bytes) nor an "
                         "ASCII STL (starting 'solid')",
                         data.size() >= 84 ? double(littleUint32(data.data() + 80)) : 0.0, data.size()));
    Lines lines(data, '\0');
    std::string_view line;
    MeshTriangle tri{};
    int corners = -1; // outside a loop
    while (lines.next(line))
    {
        auto const w = words(line);
        if (w.empty())
            continue;
        if (w[0] == "outer")
            corners = 0;
        else if (w[0] == "vertex")
        {
            if (corners < 0 || corners >= 3 || w.size() != 4)
                fail(fmt::format("fails at line {}: a vertex outside a loop of three, or without three coordinates",
                                 lines.number()));
            for (int d = 0; d < 3; ++d)
                tri[std::size_t(corners)][std::size_t(d)] = coordinate(w[std::size_t(d) + 1], lines.number());
            ++corners;
        }
        else if (w[0] == "endloop")
        {
            if (corners != 3)
                fail(fmt::format("fails at line {}: a loop of {} vertices, not 3", lines.number(), std::max(corners, 0)));
            out.push_back(tri);
            corners = -1;
        }
        else if (w[0] != "solid" && w[0] != "facet" && w[0] != "endfacet" && w[0] != "endsolid")
            fail(fmt::format("fails at line {}: {} is not a word of ASCII STL", lines.number(), shown(w[0])));
    }
    return out;
}

// ------------------------------------------------------------------------------------------ OBJ
std::vector<MeshTriangle> readObj(std::string const& data)
{
    std::vector<MeshTriangle> out;
    std::vector<Point> v;
    Lines lines(data, '#');
    std::string_view line;
    std::vector<long> face;
    while (lines.next(line))
    {
        auto const w = words(line);
        if (w.empty())
            continue;
        if (w[0] == "v")
        {
            if (w.size() < 4)
                fail(fmt::format("fails at line {}: a vertex with {} coordinates, not 3", lines.number(), w.size() - 1));
            v.push_back({coordinate(w[1], lines.number()), coordinate(w[2], lines.number()),
                         coordinate(w[3], lines.number())});
        }
        else if (w[0] == "f")
        {
            if (w.size() < 4)
                fail(fmt::format("fails at line {}: a face of {} vertices", lines.number(), w.size() - 1));
            face.clear();
            for (std::size_t k = 1; k < w.size(); ++k)
            {
                long i = integer(w[k].substr(0, w[k].find('/')), lines.number(), true);
                long const n = long(v.size());
                if (i == 0 || i > n || i < -n)
                    fail(fmt::format("fails at line {}: a face with vertex {} of the {} before it", lines.number(), i, n));
                face.push_back(i > 0 ? i - 1 : n + i);
            }
            addFan(out, v, face);
        }
        // vt, vn, g, o, s, usemtl, mtllib, l, p: nothing of the surface
    }
    return out;
}

// ------------------------------------------------------------------------------------------ OFF
std::vector<MeshTriangle> readOff(std::string const& data)
{
    Lines lines(data, '#');
    std::string_view line;
    std::vector<std::string_view> w;
    auto nextWords = [&]
    {
        while (lines.next(line))
        {
            w = words(line);
            if (!w.empty())
                return true;
        }
        return false;
    };
    if (!nextWords() || w[0].size() < 3 || w[0].substr(w[0].size() - 3) != "OFF")
        fail("does not start with 'OFF'");
    w.erase(w.begin());
    if (w.empty() && !nextWords())
        fail(fmt::format("fails at line {}: no counts of vertices and faces", lines.number()));
    if (w.size() < 2)
        fail(fmt::format("fails at line {}: no counts of vertices and faces", lines.number()));
    long const nv = integer(w[0], lines.number()), nf = integer(w[1], lines.number());
    // Each vertex takes at least "0 0 0\n", each face "3 0 1 2\n".
    if (6.0 * double(nv) + 8.0 * double(nf) > double(data.size()))
        fail(fmt::format("has an OFF header that announces {} vertices and {} faces, at least {:.4g} bytes, in a file of "
                         "{} bytes",
                         nv, nf, 6.0 * double(nv) + 8.0 * double(nf), data.size()));
    std::vector<Point> v;
    v.reserve(std::size_t(nv));
    for (long k = 0; k < nv; ++k)
    {
        if (!nextWords() || w.size() < 3)
            fail(fmt::format("fails at line {}: vertex {} of {} is missing or has fewer than 3 coordinates", lines.number(), k + 1,
                             nv));
        v.push_back({coordinate(w[0], lines.number()), coordinate(w[1], lines.number()),
                     coordinate(w[2], lines.number())});
    }
    std::vector<MeshTriangle> out;
    std::vector<long> face;
    for (long k = 0; k < nf; ++k)
    {
        if (!nextWords())
            fail(fmt::format("fails at line {}: face {} of {} is missing", lines.number(), k + 1, nf));
        long const n = integer(w[0], lines.number());
        if (n < 3 || std::size_t(n) + 1 > w.size())
            fail(fmt::format("fails at line {}: a face of {} vertices with {} given", lines.number(), n, w.size() - 1));
        face.clear();
        for (long i = 1; i <= n; ++i)
        {
            long const index = integer(w[std::size_t(i)], lines.number());
            if (index >= nv)
                fail(fmt::format("fails at line {}: a face with vertex {} of {}", lines.number(), index, nv));
            face.push_back(index);
        }
        addFan(out, v, face);
    }
    return out;
}

// ------------------------------------------------------------------------------------------ PLY
struct PlyProperty
{
    std::string name;
    int bytes = 0;            // the value's type (binary size)
    bool isSigned = false, isFloat = false;
    int countBytes = 0;       // a list: its count's type (0: a scalar)
    bool countSigned = false;
};

struct PlyElement
{
    std::string name;
    long count = 0;
    std::vector<PlyProperty> properties;
};

bool plyType(std::string_view t, int& bytes, bool& isSigned, bool& isFloat)
{
    struct Type
    {
        char const* name;
        int bytes;
        bool isSigned, isFloat;
    };
    static Type const types[] = {{"char", 1, true, false},    {"int8", 1, true, false},     {"uchar", 1, false, false},
                                 {"uint8", 1, false, false},  {"short", 2, true, false},    {"int16", 2, true, false},
                                 {"ushort", 2, false, false}, {"uint16", 2, false, false},  {"int", 4, true, false},
                                 {"int32", 4, true, false},   {"uint", 4, false, false},    {"uint32", 4, false, false},
                                 {"float", 4, true, true},    {"float32", 4, true, true},   {"double", 8, true, true},
                                 {"float64", 8, true, true}};
    for (auto const& type : types)
        if (t == type.name)
        {
            bytes = type.bytes;
            isSigned = type.isSigned;
            isFloat = type.isFloat;
            return true;
        }
    return false;
}

// The values of the PLY body, one at a time: ASCII words across lines, or binary of either order.
class PlyBody
{
  public:
    PlyBody(std::string const& data, std::size_t start, bool ascii, bool bigEndian, long firstLine)
        : data_(data), pos_(start), ascii_(ascii), big_(bigEndian), lines_(std::string_view(data).substr(start), '\0'),
          line_(firstLine)
    {
    }
    double value(int bytes, bool isSigned, bool isFloat)
    {
        if (ascii_)
        {
            while (next_ >= words_.size())
            {
                std::string_view l;
                if (!lines_.next(l))
                    fail(fmt::format("ends early: after line {}, more values were announced", line_));
                ++line_;
                words_ = words(l);
                next_ = 0;
            }
            std::string_view const w = words_[next_++];
            return isFloat ? coordinate(w, line_) : double(integer(w, line_, true));
        }
        if (pos_ + std::size_t(bytes) > data_.size())
            fail(fmt::format("ends early at byte {}: more values were announced", data_.size()));
        std::uint64_t u = 0; // most significant byte first
        for (int k = 0; k < bytes; ++k)
            u = (u << 8) | static_cast<unsigned char>(data_[pos_ + std::size_t(big_ ? k : bytes - 1 - k)]);
        pos_ += std::size_t(bytes);
        if (isFloat)
        {
            if (bytes == 4)
            {
                std::uint32_t const bits = std::uint32_t(u);
                float f;
                std::memcpy(&f, &bits, 4);
                return double(f);
            }
            double d;
            std::memcpy(&d, &u, 8);
            return d;
        }
        if (isSigned && bytes < 8 && (u >> (8 * bytes - 1)) & 1u)
            return double(std::int64_t(u) - (std::int64_t(1) << (8 * bytes)));
        return double(u);
    }
    std::string where() const { return ascii_ ? fmt::format("line {}", line_) : fmt::format("byte {}", pos_); }

  private:
    std::string const& data_;
    std::size_t pos_;
    bool ascii_, big_;
    Lines lines_;
    long line_;
    std::vector<std::string_view> words_;
    std::size_t next_ = 0;
};

std::vector<MeshTriangle> readPly(std::string const& data)
{
    Lines lines(data, '\0');
    std::string_view line;
    if (!lines.next(line) || words(line).empty() || words(line)[0] != "ply")
        fail("does not start with 'ply'");
    bool ascii = true, big = false, ended = false, format = false;
    std::vector<PlyElement> elements;
    while (!ended && lines.next(line))
    {
        auto const w = words(line);
        if (w.empty())
            continue;
        if (w[0] == "format" && w.size() >= 2)
        {
            format = true;
            ascii = w[1] == "ascii";
            big = w[1] == "binary_big_endian";
            if (!ascii && !big && w[1] != "binary_little_endian")
                fail(fmt::format("fails at line {}: the format {} is not ascii or binary", lines.number(), shown(w[1])));
        }
        else if (w[0] == "element" && w.size() == 3)
            elements.push_back({std::string(w[1]), integer(w[2], lines.number()), {}});
        else if (w[0] == "property" && !elements.empty() && w.size() >= 3)
        {
            PlyProperty p;
            bool const list = w[1] == "list";
            if (list && w.size() != 5)
                fail(fmt::format("fails at line {}: a list property needs a count type, a value type and a name", lines.number()));
            bool countFloat = false;
            if (list && (!plyType(w[2], p.countBytes, p.countSigned, countFloat) || countFloat))
                fail(fmt::format("fails at line {}: {} is not a PLY integer type", lines.number(), shown(w[2])));
            std::string_view const type = list ? w[3] : w[1];
            if (!plyType(type, p.bytes, p.isSigned, p.isFloat))
                fail(fmt::format("fails at line {}: {} is not a PLY type", lines.number(), shown(type)));
            p.name = std::string(list ? w[4] : w[2]);
            elements.back().properties.push_back(p);
        }
        else if (w[0] == "end_header")
            ended = true;
        else if (w[0] != "comment" && w[0] != "obj_info")
            fail(fmt::format("fails at line {}: {} is not a line of a PLY header", lines.number(), shown(line)));
    }
    if (!ended || !format)
        fail("has no PLY header (a 'format' line and 'end_header')");
    // The least bytes of the body: a scalar's size, a list's count (2 per value in ASCII: "0 ").
    double least = 0.0;
    for (auto const& e : elements)
    {
        double each = 0.0;
        for (auto const& p : e.properties)
            each += ascii ? 2.0 : double(p.countBytes > 0 ? p.countBytes : p.bytes);
        least += double(e.count) * std::max(each, 1.0);
    }
    std::size_t const start = lines.offset();
    if (double(start) + least > double(data.size()))
        fail(fmt::format("has a PLY header that announces at least {:.4g} bytes of data, in a file of {} bytes", least,
                         data.size()));
    PlyBody body(data, start, ascii, big, lines.number());
    std::vector<Point> v;
    std::vector<std::vector<long>> faces;
    for (auto const& e : elements)
    {
        int x = -1, y = -1, z = -1, indices = -1;
        for (std::size_t k = 0; k < e.properties.size(); ++k)
        {
            auto const& p = e.properties[k];
            if (p.countBytes == 0 && p.name == "x")
                x = int(k);
            else if (p.countBytes == 0 && p.name == "y")
                y = int(k);
            else if (p.countBytes == 0 && p.name == "z")
                z = int(k);
            else if (p.countBytes > 0 && (p.name == "vertex_indices" || p.name == "vertex_index"))
                indices = int(k);
        }
        bool const vertices = e.name == "vertex", facesHere = e.name == "face";
        if (vertices && (x < 0 || y < 0 || z < 0))
            fail("has a PLY vertex element without x, y and z");
        if (facesHere && (indices < 0 || e.properties[std::size_t(indices)].countBytes == 0))
            fail("has a PLY face element without a vertex_indices list");
        for (long n = 0; n < e.count; ++n)
        {
            Point point{};
            std::vector<long> face;
            for (std::size_t k = 0; k < e.properties.size(); ++k)
            {
                auto const& p = e.properties[k];
                if (p.countBytes > 0)
                {
                    double const count = body.value(p.countBytes, p.countSigned, false);
                    if (!(count >= 0.0 && count <= double(data.size())))
                        fail(fmt::format("fails at {}: a list of {} values", body.where(), count));
                    for (long i = 0; i < long(count); ++i)
                    {
                        double const value = body.value(p.bytes, p.isSigned, p.isFloat);
                        if (facesHere && int(k) == indices)
                        {
                            if (!(value >= 0.0 && value == std::floor(value) && value < 9.0e18))
                                fail(fmt::format("fails at {}: a face with vertex {}", body.where(), value));
                            face.push_back(long(value));
                        }
                    }
                    continue;
                }
                double const value = body.value(p.bytes, p.isSigned, p.isFloat);
                if (vertices && (int(k) == x || int(k) == y || int(k) == z))
                {
                    if (!std::isfinite(value))
                        fail(fmt::format("fails at {}: a coordinate that is not finite", body.where()));
                    point[int(k) == x ? 0 : int(k) == y ? 1 : 2] = value;
                }
            }
            if (vertices)
                v.push_back(point);
            if (facesHere)
            {
                if (face.size() < 3)
                    fail(fmt::format("fails at {}: a face of {} vertices", body.where(), face.size()));
                faces.push_back(std::move(face));
            }
        }
    }
    std::vector<MeshTriangle> out;
    for (auto const& f : faces)
    {
        for (long i : f)
            if (i >= long(v.size()))
                fail(fmt::format("has a face with vertex {} of {}", i, v.size()));
        addFan(out, v, f);
    }
    return out;
}
} // namespace

std::vector<MeshTriangle> readMeshTriangles(std::string const& file)
{
    std::string ext = std::filesystem::path(file).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext != ".stl" && ext != ".obj" && ext != ".ply" && ext != ".off")
        fail("is not named .stl, .obj, .ply or .off (the formats tlsph reads)");
    std::string const data = readWhole(file);
    return ext == ".stl" ? readStl(data) : ext == ".obj" ? readObj(data) : ext == ".ply" ? readPly(data) : readOff(data);
}
} // namespace tlsph
