// The kernel cache's folder rule, its private fallback, and the builds' own folders (kernel_cache.hpp).
#include "kernel_cache.hpp"

#include <dirent.h>
#include <elf.h>
#include <fcntl.h>
#include <pwd.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <vector>

#include "punchline/codegen.hpp"
#include "punchline/errors.hpp"
#include "punchline/output.hpp"

namespace punchline {

namespace fs = std::filesystem;

namespace {

// Temporaries of earlier versions (kernels-KEY.PID-N.EXT beside the cache's files) had no lock:
// theirs are removed once their process is gone and they are an hour old.
constexpr std::time_t stale_legacy_seconds = 3600;

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// "nobody, uid 65534" (or the uid alone where it has no name)
std::string user_name(uid_t uid) {
    struct passwd pw {};
    struct passwd* found = nullptr;
    std::vector<char> buf(16384);
    const std::string id = "uid " + std::to_string(uid);
    if (::getpwuid_r(uid, &pw, buf.data(), buf.size(), &found) == 0 && found)
        return std::string(found->pw_name) + ", " + id;
    return id;
}

std::string octal_mode(mode_t m) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "0%03o", static_cast<unsigned>(m & 07777));
    return buf;
}

// Who other than the owner may change entries of a folder with mode `m`, or "".
std::string other_writers(mode_t m) {
    if (m & S_IWOTH) return "every user";
    if (m & S_IWGRP) return "its group";
    return "";
}

// Each missing folder of `dir` made with mode 0700 (the XDG rule for ~/.cache, and ours): "" or why not.
std::string make_private_folders(const fs::path& dir) {
    std::error_code ec;
    fs::path p = fs::absolute(dir, ec).lexically_normal();
    if (ec) return ec.message();
    if (!p.has_filename()) p = p.parent_path();
    std::vector<fs::path> missing;
    for (; fs::symlink_status(p, ec).type() == fs::file_type::not_found && p != p.parent_path(); p = p.parent_path())
        missing.push_back(p);
    for (auto it = missing.rbegin(); it != missing.rend(); ++it)
        if (::mkdir(it->c_str(), 0700) != 0 && errno != EEXIST) return std::strerror(errno);
    return "";
}

// "" when a file can be made in `dir`, else why not.
std::string write_probe(const fs::path& dir) {
    const fs::path probe = dir / (".probe-" + std::to_string(::getpid()));
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0) return std::strerror(errno);
    ::close(fd);
    ::unlink(probe.c_str());
    return "";
}

std::time_t age_seconds(const struct stat& st) { return std::time(nullptr) - st.st_mtime; }

bool process_gone(const std::string& pid_text) {
    char* end = nullptr;
    const long pid = std::strtol(pid_text.c_str(), &end, 10);
    return end && *end == '\0' && pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// An earlier version's temporary, kernels-KEY.PID-N.EXT or kernels-KEY.cpp.tmp, of a process gone.
bool dead_legacy_temporary(const fs::path& file, const std::string& name) {
    struct stat st {};
    if (::lstat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || age_seconds(st) < stale_legacy_seconds) return false;
    if (name.size() > 8 && name.compare(name.size() - 8, 8, ".cpp.tmp") == 0) return true;
    const size_t dot = name.find('.'), dash = name.find('-', dot == std::string::npos ? 0 : dot);
    return dot != std::string::npos && dash != std::string::npos && process_gone(name.substr(dot + 1, dash - dot - 1));
}

void remove_dead_builds(const fs::path& cache) {
    std::error_code ec;
    std::vector<fs::path> dead;
    for (fs::directory_iterator it(cache, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        const bool build = name.rfind("build-", 0) == 0, legacy = name.rfind("kernels-", 0) == 0;
        if ((build && abandoned(it->path())) || (legacy && dead_legacy_temporary(it->path(), name)))
            dead.push_back(it->path());
    }
    for (const fs::path& p : dead) fs::remove_all(p, ec);
}

// The process's private caches: made by mkdtemp (this user's, mode 0700), removed at exit.
struct PrivateCaches {
    std::vector<fs::path> paths;
    ~PrivateCaches() {
        std::error_code e;
        for (const fs::path& p : paths) fs::remove_all(p, e);
    }
};

fs::path private_cache(const fs::path& refused, const std::string& why) {
    static PrivateCaches made;
    std::string templ = (fs::temp_directory_path() / "punchline-cache-XXXXXX").string();
    if (!::mkdtemp(templ.data()))
        throw OutputError("the kernel cache " + refused.string() + " " + why + ", and no temporary one can be made (" +
                          std::strerror(errno) + ")");
    const fs::path path = fs::canonical(templ);
    made.paths.push_back(path);
    register_temporary(path);
    if (const auto bad = untrusted_folder(path))
        throw OutputError("the kernel cache " + refused.string() + " " + why + ", and the temporary one " +
                          path.string() + " is refused too: " + *bad);
    warn("the kernel cache " + refused.string() + " " + why + ": using " + path.string() +
         " for this run ($PUNCHLINE_CACHE sets the cache)");
    return path;
}

fs::path choose_cache_folder(const fs::path& dir) {
    if (std::string why = make_private_folders(dir); !why.empty())
        return private_cache(dir, "cannot be written (" + why + ")");
    if (const auto bad = untrusted_folder(dir))
        return private_cache(dir, "is refused (" + *bad + "; a kernel cache must be yours alone)");
    const fs::path real = fs::canonical(dir);
    if (std::string why = write_probe(real); !why.empty()) return private_cache(dir, "cannot be written (" + why + ")");
    remove_dead_builds(real);
    return real;
}

}  // namespace

std::optional<std::string> untrusted_folder(const fs::path& dir) {
    std::error_code ec;
    const fs::path real = fs::canonical(dir, ec);  // links resolved: each folder checked is the real one
    if (ec) return quoted(dir) + " cannot be resolved: " + ec.message();
    const uid_t me = ::geteuid();
    for (fs::path p = real;; p = p.parent_path()) {
        struct stat st {};
        if (::lstat(p.c_str(), &st) != 0) return quoted(p) + " cannot be read: " + std::strerror(errno);
        const bool leaf = p == real;
        if (!S_ISDIR(st.st_mode)) return quoted(p) + " is not a folder";
        if (st.st_uid != me && (leaf || st.st_uid != 0))
            return quoted(p) + " belongs to another user (" + user_name(st.st_uid) + "), not to you (" + user_name(me) +
                   ")";
        const std::string writers = other_writers(st.st_mode);
        if (!writers.empty() && (leaf || !(st.st_mode & S_ISVTX)))
            return quoted(p) + " can be changed by " + writers + " (mode " + octal_mode(st.st_mode) + ")";
        if (p == p.parent_path()) break;
    }
    return std::nullopt;
}

std::optional<std::string> untrusted_file(const fs::path& file) {
    struct stat st {};
    if (::lstat(file.c_str(), &st) != 0) return quoted(file) + " cannot be read: " + std::strerror(errno);
    if (!S_ISREG(st.st_mode)) return quoted(file) + " is not a regular file";
    if (st.st_uid != ::geteuid())
        return quoted(file) + " belongs to another user (" + user_name(st.st_uid) + "), not to you";
    if (const std::string w = other_writers(st.st_mode); !w.empty())
        return quoted(file) + " can be changed by " + w + " (mode " + octal_mode(st.st_mode) + ")";
    return std::nullopt;
}

std::optional<std::string> damaged_library(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(file, ec);
    Elf64_Ehdr h{};
    if (ec || !in.read(reinterpret_cast<char*>(&h), sizeof h) || std::memcmp(h.e_ident, ELFMAG, SELFMAG) != 0 ||
        h.e_ident[EI_CLASS] != ELFCLASS64)
        return std::string("not a 64-bit ELF library");
    auto within = [&](std::uint64_t offset, std::uint64_t length) { return offset <= size && length <= size - offset; };
    if (!within(h.e_shoff, std::uint64_t(h.e_shnum) * h.e_shentsize) ||
        !within(h.e_phoff, std::uint64_t(h.e_phnum) * h.e_phentsize) || h.e_phentsize != sizeof(Elf64_Phdr))
        return "its headers reach past its end: truncated (" + std::to_string(size) + " bytes)";
    in.seekg(static_cast<std::streamoff>(h.e_phoff));
    for (int k = 0; k < h.e_phnum; ++k) {
        Elf64_Phdr ph{};
        if (!in.read(reinterpret_cast<char*>(&ph), sizeof ph)) return std::string("its program headers cannot be read");
        if (ph.p_type == PT_LOAD && !within(ph.p_offset, ph.p_filesz))
            return "a segment reaches past its end: truncated (" + std::to_string(size) + " bytes)";
    }
    return std::nullopt;
}

fs::path kernel_cache_folder() {
    static std::mutex mutex;
    static std::map<std::string, fs::path> chosen;  // by the folder asked for ($PUNCHLINE_CACHE may change)
    const std::lock_guard<std::mutex> lock(mutex);
    const std::string asked = KernelLibrary::cache_dir();
    const auto it = chosen.find(asked);
    std::error_code ec;
    if (it != chosen.end() && fs::is_directory(fs::symlink_status(it->second, ec))) return it->second;
    return chosen[asked] = choose_cache_folder(asked);  // first use, or the folder was removed since
}

BuildFolder::BuildFolder(const fs::path& cache) {
    static std::mt19937_64 random(std::random_device{}());
    char tag[17];
    std::snprintf(tag, sizeof tag, "%016llx", static_cast<unsigned long long>(random()));
    path_ = cache / ("build-" + std::to_string(::getpid()) + "-" + tag);
    if (::mkdir(path_.c_str(), 0700) != 0)
        throw OutputError("cannot write to the kernel cache " + cache.string() + ": " + std::strerror(errno) +
                          disk_room_note(cache));
    register_temporary(path_);
    alive_ = LiveLock(path_);
}

BuildFolder::~BuildFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
    unregister_temporary(path_);
}

std::string disk_room_note(const fs::path& dir) {
    struct statvfs vfs {};
    if (::statvfs(dir.c_str(), &vfs) != 0) return "";
    const double room = static_cast<double>(vfs.f_bavail) * static_cast<double>(vfs.f_frsize);
    constexpr double needed = 100.0 * 1024 * 1024;  // a library and its source take some megabytes
    if (room >= needed) return "";
    return " (the disk of " + dir.string() + " has " + std::to_string(static_cast<long long>(room / 1024)) +
           " KiB free)";
}

}  // namespace punchline
