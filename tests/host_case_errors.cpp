// Malformed case files (tests/data/bad_cases/*.yaml): each must be rejected with one message that
// names the file, the line (marked "#<<" in the file), the key, and what was expected. The first
// line of each file, "# expect: a | b | ...", lists substrings the message must hold.
#include "CaseModel.hpp"
#include "CaseBuild.hpp"
#include "CaseReader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace
{
namespace fs = std::filesystem;

struct Expectation
{
    int line = -1;
    std::vector<std::string> substrings;
};

Expectation expectationsOf(std::string const& path)
{
    Expectation e;
    std::ifstream in(path);
    std::string line;
    int number = 0;
    while (std::getline(in, line))
    {
        ++number;
        if (number == 1 && line.rfind("# expect: ", 0) == 0)
        {
            std::string rest = line.substr(10);
            std::size_t pos = 0;
            while (pos <= rest.size())
            {
                auto const bar = std::min(rest.find(" | ", pos), rest.size());
                e.substrings.push_back(rest.substr(pos, bar - pos));
                pos = bar + 3;
            }
        }
        if (line.find("#<<") != std::string::npos)
            e.line = number;
    }
    return e;
}

// What `tlsph run` and `tlsph check` do before running: load, problem, parse, build, validate.
std::string errorOf(std::string const& path)
{
    try
    {
        auto const root = tlsph::CaseNode::load(path);
        root.getChoice("problem", {"dynamics", "gradient_1d"}, std::string("dynamics"));
        auto const c = tlsph::parseDynamicsCase(root);
        tlsph::buildParticles(c);
    }
    catch (tlsph::CaseError const& e)
    {
        return e.what();
    }
    return "";
}

TEST(CaseErrors, EveryBadCaseIsRejectedWithFileLineKeyAndExpectation)
{
    std::string const dir = std::string(TLSPH_SOURCE_DIR) + "/tests/data/bad_cases";
    std::vector<std::string> files;
    for (auto const& entry : fs::directory_iterator(dir))
        if (entry.path().extension() == ".yaml")
            files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
    ASSERT_GE(files.size(), 30u);
    for (auto const& file : files)
    {
        SCOPED_TRACE(file);
        auto const expect = expectationsOf(file);
        ASSERT_GT(expect.line, 0) << "no #<< marker";
        ASSERT_FALSE(expect.substrings.empty()) << "no '# expect:' line";
        std::string const message = errorOf(file);
        ASSERT_FALSE(message.empty()) << "accepted a bad case";
        std::printf("[bad case] %s\n", message.c_str());
        std::string const where = file + ":" + std::to_string(expect.line) + ":";
        EXPECT_EQ(message.rfind(where, 0), 0u) << message << "\n  should start with " << where;
        for (auto const& s : expect.substrings)
            EXPECT_NE(message.find(s), std::string::npos) << message << "\n  should contain: " << s;
        if (message.find("YAML syntax error") == std::string::npos)
        {
            EXPECT_NE(message.find("key '"), std::string::npos) << message;
            EXPECT_TRUE(message.find("expected") != std::string::npos ||
                        message.find("did you mean") != std::string::npos ||
                        message.find("allowed") != std::string::npos)
                << message;
        }
        EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    }
}
} // namespace
