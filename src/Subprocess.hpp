#pragma once
// Helper programs (the plotting scripts) started without a shell: the program and its arguments
// are passed as a vector to posix_spawn, so no string from a case file or the command line is ever
// parsed as a command. Standard input is /dev/null; standard output and error go to one log file.
#include <string>
#include <vector>

namespace tlsph
{
// Runs argv[0] (an absolute path, not looked up on PATH) with the arguments argv[1..] and waits for
// it. Its output goes to logPath (created or truncated), or nowhere when logPath is empty.
// Returns the exit status, 128 + the signal that ended it, or -1 when it could not be started.
int runProgram(std::vector<std::string> const& argv, std::string const& logPath);
} // namespace tlsph
