// The run-time kernel cache's folder and its files: what makes a folder safe to load code from,
// and the private folder each build works in. Internal to src/codegen (kernel_library.cpp).
//
// The rule (docs/reference.md, "Backends"): a library is loaded only from a folder that no one but
// this user (and root) can change. The cache folder must be this user's and writable by no one
// else; every folder above it this user's or root's, writable by no one else unless sticky (as
// /tmp, where others cannot rename or remove what is not theirs). Then no other user can place a
// file in it, nor swap the folder or a folder above it between the check and the load, and every
// later step may use plain paths. A folder that fails is refused, with a warning, for a private
// temporary cache of this process.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "punchline/output.hpp"

namespace punchline {

// Why the folder `dir` may not hold code this process loads (the rule above), or nullopt.
std::optional<std::string> untrusted_folder(const std::filesystem::path& dir);
// Why the file `file` may not be loaded (not a regular file, not this user's, writable by others),
// or nullopt.
std::optional<std::string> untrusted_file(const std::filesystem::path& file);

// Why the library `file` would not load whole, or nullopt: not an ELF library, or shorter than its
// headers say (a disk that filled up, a copy cut short). dlopen maps a truncated library without
// complaint, and the first touch of its missing pages is a SIGBUS.
std::optional<std::string> damaged_library(const std::filesystem::path& file);

// The cache folder, chosen on first use of each KernelLibrary::cache_dir() (a program or test may
// change $PUNCHLINE_CACHE), and again when it was removed since: that folder, created (mode 0700)
// where missing, when it keeps the rule and can be written; else a private temporary folder,
// removed at exit, with a warning that says why. Leftovers of processes that died in a build are
// removed from it then. Throws OutputError when no folder can be had.
std::filesystem::path kernel_cache_folder();

// A folder of one build's files (request, source, library, log) inside the cache, locked while it
// lives (output.hpp's LiveLock): one that is abandoned() belongs to a process that died, and the
// next process removes it. Removed with its contents on destruction and by the signal cleanup.
class BuildFolder {
public:
    explicit BuildFolder(const std::filesystem::path& cache);
    ~BuildFolder();
    BuildFolder(const BuildFolder&) = delete;
    BuildFolder& operator=(const BuildFolder&) = delete;
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
    LiveLock alive_;
};

// How much room the folder's disk has, as text for a message when it is short ("" when ample).
std::string disk_room_note(const std::filesystem::path& dir);

}  // namespace punchline
