// Outputs written to temporaries and renamed into place, with the destination rule of output.hpp.
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "punchline/errors.hpp"
#include "punchline/output.hpp"

extern char** environ;

namespace punchline {

namespace fs = std::filesystem;

namespace {

// --- what the signal cleanup removes -----------------------------------------------------------

std::mutex& registry_mutex() {
    static std::mutex m;
    return m;
}
std::set<std::string>& temporaries() {
    static std::set<std::string> t;
    return t;
}
std::set<int>& children() {
    static std::set<int> c;
    return c;
}

// SIGINT, SIGTERM and SIGHUP, but those this process ignores: a signal ignored when it started (nohup,
// a background job of a script) stays ignored, here and in its children.
sigset_t cleanup_signals() {
    sigset_t s;
    sigemptyset(&s);
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
        struct sigaction now {};
        if (::sigaction(sig, nullptr, &now) == 0 && now.sa_handler == SIG_IGN) continue;
        sigaddset(&s, sig);
    }
    return s;
}

// --- paths ---------------------------------------------------------------------------------------

std::string system_reason() { return std::strerror(errno); }

// The destination as an absolute path without '.', '..' or a trailing separator, its folder's
// links resolved (the destination itself is not followed: a link there is refused).
fs::path normal_destination(const std::string& destination) {
    if (destination.empty()) throw UsageError("an empty output path");
    fs::path p = fs::absolute(destination).lexically_normal();
    if (!p.has_filename()) p = p.parent_path();
    if (p == p.root_path()) throw UsageError("output '" + destination + "': the root folder is never an output");
    return fs::weakly_canonical(p.parent_path()) / p.filename();
}

bool contains(const fs::path& folder, const fs::path& p) {
    const fs::path rel = p.lexically_relative(folder);
    return !rel.empty() && *rel.begin() != "..";
}

std::string in_quotes(const fs::path& p) { return "'" + p.string() + "'"; }

std::vector<std::string> unaccounted_entries(const fs::path& folder);
std::string listing(const std::vector<std::string>& names);
std::vector<std::string> subfolders(const fs::path& folder);

// The destination rule for a folder output (output.hpp). Returns whether something is there to replace.
bool check_folder_destination(const fs::path& dest, const std::string& given, bool force,
                              const std::vector<std::string>& inputs) {
    const fs::path cwd = fs::canonical(fs::current_path());
    if (dest == cwd || contains(dest, cwd))
        throw UsageError("output folder '" + given +
                         "' is the current folder or contains it: give a new folder, such as '" + given + "/run.out'");
    for (const std::string& in : inputs)
        if (!in.empty() && contains(dest, fs::weakly_canonical(fs::absolute(in))))
            throw UsageError("output folder '" + given + "' contains the input " + in_quotes(in) +
                             ": give another folder");
    const fs::file_status st = fs::symlink_status(dest);
    if (st.type() == fs::file_type::not_found) return false;
    if (st.type() != fs::file_type::directory)
        throw UsageError("output folder '" + given +
                         "' exists and is not a folder: punchline never replaces it (give a new name)");
    const std::vector<std::string> foreign = unaccounted_entries(dest);
    if (foreign.empty()) return true;  // a previous punchline output
    // --force replaces a flat folder of files (what an output is), never a tree such as a project
    const std::vector<std::string> trees = subfolders(dest);
    if (force && trees.empty()) return true;
    if (force)
        throw UsageError("output folder '" + given + "' holds subfolders (" + listing(trees) +
                         "): punchline does not replace it, even with --force");
    throw UsageError("output folder '" + given + "' exists and is not a punchline output (it holds " +
                     listing(foreign) + "): give a new folder, or --force to replace it");
}

// The destination rule for a file output. Returns whether something is there to replace.
bool check_file_destination(const fs::path& dest, const std::string& given, bool force,
                            const std::vector<std::string>& inputs, bool marked) {
    for (const std::string& in : inputs)
        if (!in.empty() && fs::weakly_canonical(fs::absolute(in)) == fs::weakly_canonical(dest))
            throw UsageError("output file '" + given + "' is the input " + in_quotes(in) + ": give another file");
    const fs::file_status st = fs::symlink_status(dest);
    if (st.type() == fs::file_type::not_found) return false;
    if (st.type() != fs::file_type::regular)
        throw UsageError("output file '" + given + "' exists and is not a regular file: punchline never replaces it");
    if (force || (marked && is_punchline_output_file(dest))) return true;
    if (!marked)  // a CSV carries no mark of who wrote it
        throw UsageError("output file '" + given + "' exists: give a new name, or --force to replace it");
    throw UsageError("output file '" + given +
                     "' exists and was not written by punchline: give a new name, or --force to "
                     "replace it");
}

std::string random_tag() {
    static std::mt19937_64 gen(std::random_device{}() ^ static_cast<unsigned long>(::getpid()));
    static std::mutex m;
    std::lock_guard<std::mutex> lock(m);
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(gen()));
    return buf;
}

// The name of a temporary beside `name`: PREFIX NAME SUFFIX, the name cut (at a UTF-8 character's
// start) so that the whole fits a file name's 255 bytes: a 240-character destination was refused
// because its temporary's name was too long.
std::string temporary_name(const std::string& prefix, const std::string& name, const std::string& suffix) {
    constexpr size_t name_max = 255;
    size_t keep = std::min(name.size(), name_max - prefix.size() - suffix.size());
    while (keep > 0 && keep < name.size() && (static_cast<unsigned char>(name[keep]) & 0xC0) == 0x80) --keep;
    return prefix + name.substr(0, keep) + suffix;
}

// The mode a replacement gets: the mode of what it replaces (a 600 file stays 600), else the
// default of a new file or folder under the umask.
mode_t mode_for(const fs::path& destination, mode_t full) {
    struct stat st {};
    if (::lstat(destination.c_str(), &st) == 0) return st.st_mode & 07777;
    const mode_t mask = ::umask(0);
    ::umask(mask);
    return full & ~mask;
}

void write_text(const fs::path& file, const std::string& text, const std::string& shown, bool append = false) {
    std::ofstream f(file, std::ios::binary | (append ? std::ios::app : std::ios::trunc));
    if (f) f << text;
    if (f) f.close();
    if (!f) throw OutputError("cannot write " + shown + ": " + system_reason());
}

// Renames `from` onto `to`: without replacing anything (`replace` false), or exchanging the two
// (`replace` true; `from` then holds the old content). Falls back to plain renames where the file
// system has no renameat2 flags.
void rename_into_place(const fs::path& from, const fs::path& to, bool replace, const std::string& shown) {
#ifdef RENAME_NOREPLACE
    const unsigned flags = replace ? RENAME_EXCHANGE : RENAME_NOREPLACE;
    if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), flags) == 0) return;
    if (errno == EEXIST) throw UsageError(shown + " appeared while punchline was writing it: not replaced");
    if (errno != EINVAL && errno != ENOSYS) throw OutputError("cannot rename into " + shown + ": " + system_reason());
#endif
    if (replace) {  // move the old one aside, the new one in, the old one back where `from` was
        const fs::path aside = from.string() + ".old";
        if (::rename(to.c_str(), aside.c_str()) != 0 || ::rename(from.c_str(), to.c_str()) != 0 ||
            ::rename(aside.c_str(), from.c_str()) != 0)
            throw OutputError("cannot rename into " + shown + ": " + system_reason());
        return;
    }
    if (fs::exists(fs::symlink_status(to))) throw UsageError(shown + " appeared while punchline was writing it");
    if (::rename(from.c_str(), to.c_str()) != 0)
        throw OutputError("cannot rename into " + shown + ": " + system_reason());
}

void remove_quietly(const fs::path& p) {
    std::error_code ec;
    for (int attempt = 0; attempt < 3 && fs::exists(fs::symlink_status(p, ec)); ++attempt) fs::remove_all(p, ec);
}

std::set<std::string> listed_files(const nlohmann::json& manifest) {
    std::set<std::string> names = {"manifest.json"};
    auto add = [&](const nlohmann::json& v) {
        if (v.is_string()) names.insert(v.get<std::string>());
    };
    if (manifest.contains("files") && manifest["files"].is_array())
        for (const auto& f : manifest["files"]) add(f);
    if (manifest.contains("outputs") && manifest["outputs"].is_array())
        for (const auto& o : manifest["outputs"])
            if (o.is_object() && o.contains("file")) add(o["file"]);
    return names;
}

// A manifest written by punchline: "generator": "punchline", or one from before that key (a scene,
// outputs and derived fields).
bool punchline_manifest(const nlohmann::json& j) {
    if (!j.is_object()) return false;
    if (j.contains("generator")) return j["generator"] == output_generator;
    return j.contains("scene") && j.contains("outputs") && j["outputs"].is_array() && j.contains("derived_fields");
}

// The entries of `folder` (relative paths) that no punchline manifest.json in it lists: all of
// them when there is no such manifest.
std::vector<std::string> unaccounted_entries(const fs::path& folder) {
    std::set<std::string> names;
    try {
        std::ifstream in(folder / "manifest.json");
        const nlohmann::json j = nlohmann::json::parse(in);
        if (fs::symlink_status(folder / "manifest.json").type() == fs::file_type::regular && punchline_manifest(j))
            names = listed_files(j);
    } catch (const std::exception&) {}
    std::vector<std::string> unaccounted;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(folder, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
        const std::string rel = it->path().lexically_relative(folder).generic_string();
        const fs::file_type t = it->symlink_status().type();
        const bool listed = t == fs::file_type::directory
                                ? std::any_of(names.begin(), names.end(),
                                              [&](const std::string& n) { return n.rfind(rel + "/", 0) == 0; })
                                : t == fs::file_type::regular && names.count(rel);
        if (!listed) unaccounted.push_back(rel);
        if (!listed && t == fs::file_type::directory) it.disable_recursion_pending();
    }
    if (ec) unaccounted.push_back("(unreadable: " + ec.message() + ")");
    std::sort(unaccounted.begin(), unaccounted.end());
    return unaccounted;
}

std::string listing(const std::vector<std::string>& names) {
    if (names.empty()) return "nothing";
    std::string s;
    for (size_t i = 0; i < names.size() && i < 3; ++i) s += (i ? ", " : "") + names[i];
    return names.size() > 3 ? s + " and " + std::to_string(names.size() - 3) + " more" : s;
}

std::vector<std::string> subfolders(const fs::path& folder) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(folder, ec))
        if (e.symlink_status().type() == fs::file_type::directory) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

}  // namespace

bool is_punchline_output_folder(const fs::path& folder) {
    return fs::symlink_status(folder).type() == fs::file_type::directory && unaccounted_entries(folder).empty();
}

std::string content_hash(const std::string& bytes) {
    std::uint64_t h = 1469598103934665603ULL;
    for (const unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ULL;
    }
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

namespace {
const std::string mark_token = "punchline-output:";
}

std::string marked_text(const std::string& text, bool json) {
    const size_t end = text.find('\n');
    const std::string first = text.substr(0, end), rest = end == std::string::npos ? "" : text.substr(end + 1);
    const std::string mark = mark_token + content_hash(rest);
    if (json) {  // "{" alone on the first line: the mark its first member
        if (first != "{" || rest.empty() || rest[0] == '}')
            throw std::logic_error("marked_text: not a JSON object of several lines");
        return "{\"punchline_output\": \"" + mark + "\",\n" + rest;
    }
    return first + " [" + mark + "]\n" + rest;
}

bool is_punchline_output_file(const fs::path& file) {
    constexpr std::uintmax_t largest = 1u << 30;  // an export of punchline's is some megabytes
    std::error_code ec;
    if (fs::symlink_status(file, ec).type() != fs::file_type::regular || fs::file_size(file, ec) > largest || ec)
        return false;
    const std::string text = read_text(file);
    const size_t end = text.find('\n');
    if (end == std::string::npos) return false;
    const size_t at = text.rfind(mark_token, end);
    if (at == std::string::npos || at + mark_token.size() + 16 > end) return false;
    return text.compare(at + mark_token.size(), 16, content_hash(text.substr(end + 1))) == 0;
}

// --- OutputFolder ----------------------------------------------------------------------------------

OutputFolder::OutputFolder(const std::string& destination, bool force, const std::vector<std::string>& inputs)
    : given_(destination), destination_(normal_destination(destination)), force_(force), inputs_(inputs) {
    check_folder_destination(destination_, given_, force_, inputs_);
    std::error_code ec;
    fs::create_directories(destination_.parent_path(), ec);
    if (ec)
        throw OutputError("cannot create the folder " + in_quotes(destination_.parent_path()) + ": " + ec.message());
    const std::string prefix = temporary_name("", destination_.filename().string(), ".tmp-XXXXXX");
    remove_abandoned(destination_.parent_path(), prefix.substr(0, prefix.size() - 6));
    std::string templ = (destination_.parent_path() / prefix).string();
    std::lock_guard<std::mutex> lock(registry_mutex());
    if (!::mkdtemp(templ.data()))
        throw OutputError("cannot write to the folder " + in_quotes(destination_.parent_path()) + ": " +
                          system_reason());
    tmp_ = templ;
    alive_ = LiveLock(tmp_);
    temporaries().insert(tmp_.string());
}

OutputFolder::~OutputFolder() {
    if (committed_ || tmp_.empty()) return;
    std::lock_guard<std::mutex> lock(registry_mutex());
    remove_quietly(tmp_);
    temporaries().erase(tmp_.string());
}

void OutputFolder::write(const std::string& name, const std::string& text) const {
    write_text(tmp_ / name, text, in_quotes(destination_ / name));
}

void OutputFolder::append(const std::string& name, const std::string& text) const {
    write_text(tmp_ / name, text, in_quotes(destination_ / name), true);
}

void OutputFolder::commit() {
    std::lock_guard<std::mutex> lock(registry_mutex());
    // the destination may have changed while the job ran: the same rule, again
    const bool replace = check_folder_destination(destination_, given_, force_, inputs_);
    if (::chmod(tmp_.c_str(), mode_for(destination_, 0777)) != 0)
        throw OutputError("cannot set the permissions of " + in_quotes(tmp_) + ": " + system_reason());
    rename_into_place(tmp_, destination_, replace, in_quotes(destination_));
    if (replace) remove_quietly(tmp_);  // now the previous output
    temporaries().erase(tmp_.string());
    committed_ = true;
}

// --- OutputFile ------------------------------------------------------------------------------------

OutputFile::OutputFile(const std::string& destination, bool force, const std::vector<std::string>& inputs, bool marked)
    : given_(destination),
      destination_(normal_destination(destination)),
      force_(force),
      marked_(marked),
      inputs_(inputs) {
    check_file_destination(destination_, given_, force_, inputs_, marked_);
    const fs::path dir = destination_.parent_path();
    if (fs::symlink_status(dir).type() != fs::file_type::directory)
        throw OutputError("cannot write " + in_quotes(destination_) + ": no folder " + in_quotes(dir));
    const std::string prefix = temporary_name(".", destination_.filename().string(), ".tmp-" + random_tag());
    remove_abandoned(dir, prefix.substr(0, prefix.size() - 16));
    std::lock_guard<std::mutex> lock(registry_mutex());
    tmp_ = dir / prefix;
    const int fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
        const std::string why = system_reason();
        tmp_.clear();
        throw OutputError("cannot write to the folder " + in_quotes(dir) + ": " + why);
    }
    ::close(fd);
    alive_ = LiveLock(tmp_);
    temporaries().insert(tmp_.string());
}

OutputFile::~OutputFile() {
    if (committed_ || tmp_.empty()) return;
    std::lock_guard<std::mutex> lock(registry_mutex());
    remove_quietly(tmp_);
    temporaries().erase(tmp_.string());
}

void OutputFile::write(const std::string& text) { write_text(tmp_, text, in_quotes(destination_)); }

void OutputFile::commit() {
    std::lock_guard<std::mutex> lock(registry_mutex());
    const bool replace = check_file_destination(destination_, given_, force_, inputs_, marked_);
    if (::chmod(tmp_.c_str(), mode_for(destination_, 0666)) != 0)
        throw OutputError("cannot set the permissions of " + in_quotes(tmp_) + ": " + system_reason());
    if (replace) {  // a plain rename replaces a regular file atomically
        if (::rename(tmp_.c_str(), destination_.c_str()) != 0)
            throw OutputError("cannot rename into " + in_quotes(destination_) + ": " + system_reason());
    } else {
        rename_into_place(tmp_, destination_, false, in_quotes(destination_));
    }
    temporaries().erase(tmp_.string());
    committed_ = true;
}

// --- temporaries' lives --------------------------------------------------------------------------

LiveLock::LiveLock(const fs::path& temporary)
    : fd_(::open(temporary.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC)) {  // not inherited by children
    if (fd_ >= 0) ::flock(fd_, LOCK_EX);
}

LiveLock::~LiveLock() {
    if (fd_ >= 0) ::close(fd_);
}

LiveLock& LiveLock::operator=(LiveLock&& other) noexcept {
    if (this != &other) {
        if (fd_ >= 0) ::close(fd_);
        fd_ = other.fd_;
        other.fd_ = -1;
    }
    return *this;
}

bool abandoned(const fs::path& temporary) {
    constexpr std::time_t minute = 60;
    const int fd = ::open(temporary.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) return false;
    struct stat st {};
    const bool dead = ::fstat(fd, &st) == 0 && st.st_uid == ::geteuid() && std::time(nullptr) - st.st_mtime > minute &&
                      ::flock(fd, LOCK_EX | LOCK_NB) == 0;
    ::close(fd);  // and the lock taken for the test with it
    return dead;
}

void remove_abandoned(const fs::path& folder, const std::string& prefix) {
    std::error_code ec;
    std::vector<fs::path> dead;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
        if (it->path().filename().string().rfind(prefix, 0) == 0 && abandoned(it->path())) dead.push_back(it->path());
    for (const fs::path& p : dead) remove_quietly(p);
}

// --- signals ---------------------------------------------------------------------------------------

void register_temporary(const fs::path& p) {
    std::lock_guard<std::mutex> lock(registry_mutex());
    temporaries().insert(p.string());
}

void unregister_temporary(const fs::path& p) {
    std::lock_guard<std::mutex> lock(registry_mutex());
    temporaries().erase(p.string());
}

void register_child(int pid) {
    std::lock_guard<std::mutex> lock(registry_mutex());
    children().insert(pid);
}

void unregister_child(int pid) {
    std::lock_guard<std::mutex> lock(registry_mutex());
    children().erase(pid);
}

void install_signal_cleanup() {
    static std::once_flag once;
    std::call_once(once, [] {
        const sigset_t set = cleanup_signals();
        if (sigisemptyset(&set)) return;            // every one ignored: nothing to clean up after
        pthread_sigmask(SIG_BLOCK, &set, nullptr);  // inherited by every thread started later
        std::thread([set] {
            int sig = 0;
            if (sigwait(&set, &sig) != 0) return;
            registry_mutex().lock();  // held until the end: no commit can start after this point
            for (const int pid : children()) ::kill(-pid, SIGTERM);  // each leads a process group
            for (const std::string& t : temporaries()) remove_quietly(t);
            // die of the signal, as without this handler (the shell sees 128 + sig)
            ::signal(sig, SIG_DFL);
            sigset_t one;
            sigemptyset(&one);
            sigaddset(&one, sig);
            pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
            ::raise(sig);
            ::_exit(128 + sig);
        }).detach();
    });
}

ChildResult run_child_process(const std::vector<std::string>& argv, const fs::path& log, double timeout_seconds,
                              const fs::path& cwd) {
    const fs::path log_path = fs::absolute(log);  // opened after the change of folder
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&files, cwd.c_str());
    posix_spawn_file_actions_addopen(&files, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&files, 1, 2);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none;
    sigemptyset(&none);
    sigset_t defaults = cleanup_signals();  // the signals this process takes (not those it ignores)
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setpgroup(&attr, 0);  // a group of its own: a timeout stops the child's children too
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, args[0], &files, &attr, args.data(), environ);
    posix_spawn_file_actions_destroy(&files);
    posix_spawnattr_destroy(&attr);
    if (rc != 0) return {ChildResult::not_started, 0, std::strerror(rc)};
    register_child(pid);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds);
    int status = 0;
    for (;;) {
        const pid_t done = ::waitpid(pid, &status, WNOHANG);
        if (done == pid || (done < 0 && errno != EINTR)) break;
        if (std::chrono::steady_clock::now() > deadline) {
            ::kill(-pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            unregister_child(pid);
            return {ChildResult::timed_out, 0, ""};
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    unregister_child(pid);
    return {ChildResult::finished,
            WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0), ""};
}

std::string read_text(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::string read_input_file(const std::string& path, const std::string& what, std::size_t limit) {
    const std::string named = what + " '" + path + "'";
    // O_NONBLOCK: opening a pipe does not wait for a writer; a regular file ignores it
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
    if (fd < 0) {
        if (errno == ENOENT || errno == ENOTDIR) throw UsageError("cannot open " + named + ": no such file");
        throw OutputError("cannot open " + named + ": " + system_reason());
    }
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0) throw OutputError("cannot read " + named + ": " + system_reason());
    if (S_ISDIR(st.st_mode)) throw UsageError(named + " is a folder, not a file");
    if (!S_ISREG(st.st_mode)) throw UsageError(named + " is not a regular file (a device, a pipe or a socket)");
    const auto too_large = [&] {
        return UsageError(named + " is larger than " + std::to_string(limit >> 20) + " MiB, the limit for an input");
    };
    if (static_cast<std::uintmax_t>(st.st_size) > limit) throw too_large();
    std::string text;
    char buf[65536];
    for (;;) {  // to the end, which may not be where fstat said (a file still being written)
        const ssize_t got = ::read(fd, buf, sizeof buf);
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) throw OutputError("cannot read " + named + ": " + system_reason());
        if (got == 0) break;
        text.append(buf, static_cast<std::size_t>(got));
        if (text.size() > limit) throw too_large();
    }
    return text;
}

std::vector<std::string> split_text(const std::string& text, char by) {
    std::vector<std::string> parts;
    std::stringstream ss(text);
    for (std::string p; std::getline(ss, p, by);) parts.push_back(p);
    if (!text.empty() && text.back() == by) parts.push_back("");
    return parts;
}

}  // namespace punchline
