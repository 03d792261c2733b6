#pragma once
// The files tlsph wrote into an output folder, listed in the folder's `tlsph_files.txt` (one name
// a line, appended as each file is completed). `--overwrite`, a restart in place, the checkpoint
// rotation and the XDMF index act only on the files listed there, never on a pattern: a user's
// `particles_my_notes.h5` or `checkpoint_final.h5` in the folder is neither removed nor indexed.
// A lost line (a crash between a file and its line) leaves that file to the user: the safe side.
#include <string>
#include <unordered_set>
#include <vector>

namespace tlsph
{
class OutputManifest
{
  public:
    static constexpr char const* fileName = "tlsph_files.txt";

    // Reads <folder>/tlsph_files.txt if there is one (none: nothing in the folder is tlsph's).
    explicit OutputManifest(std::string folder);

    std::string const& folder() const { return folder_; }
    std::string path(std::string const& name) const; // folder/name
    bool lists(std::string const& name) const;
    std::vector<std::string> const& names() const { return names_; } // in the order first written

    // Lists a file tlsph has just completed (once; a rewritten file keeps its line).
    void add(std::string const& name);
    // Deletes listed files and their lines (the list rewritten once: a restart in place may drop
    // thousands of frames).
    void remove(std::vector<std::string> const& names);
    // Deletes every listed file (and its ".tmp"), the list, and tlsph's interrupted frame and
    // checkpoint writes (--overwrite); returns the names of the folder's other entries, which
    // stay, sorted.
    std::vector<std::string> removeAll();

  private:
    void rewrite() const;
    std::string folder_;
    std::vector<std::string> names_;
    std::unordered_set<std::string> listed_; // names_, for lists(): a frame a step adds one

};

// The step in a name that only tlsph produces: prefix, the step zero-padded to 9 digits (more
// from step 10^9), suffix ("checkpoint_000000120.h5" -> 120); -1 for any other name.
long stepInName(std::string const& name, std::string const& prefix, std::string const& suffix);
} // namespace tlsph
