// Outputs that never destroy what the user did not ask to replace (every `-o` of the CLI).
//
// An output is written whole into a temporary next to its destination and renamed into place by
// commit(); until then the destination is untouched, and a failure, an exception or a signal
// (with install_signal_cleanup()) removes the temporary. The destination rule, checked before any
// work and again at commit():
//   - absent: created (missing parent folders too);
//   - an existing folder (for a folder output): replaced only when it is a previous punchline
//     output (its manifest.json says so) holding nothing but the files that manifest lists (or
//     empty), or with `force` when it holds no subfolder; never the current folder or one
//     containing it, nor one containing an input;
//   - an existing regular file (for a file output): replaced only when punchline wrote it (its
//     first line or JSON "generator" says so; CSV has no such mark) or with `force`; never an input;
//   - anything else (a file where a folder goes, a folder where a file goes, a device, a link):
//     refused, `force` or not.
// Refusals are UsageError (exit 2); I/O failures are OutputError (exit 5).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace punchline {

// A temporary's life: an flock held on it while the process that made it lives (the lock dies with
// the process, whatever kills it). A temporary of punchline's whose lock can be taken and that is a
// minute old (the lock is taken a moment after it is made) belongs to a process that died: the next
// process that writes beside it removes it (outputs' temporaries, kernel builds' folders).
class LiveLock {
public:
    LiveLock() = default;
    explicit LiveLock(const std::filesystem::path& temporary);
    ~LiveLock();
    LiveLock(const LiveLock&) = delete;
    LiveLock& operator=(const LiveLock&) = delete;
    LiveLock(LiveLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
    LiveLock& operator=(LiveLock&& other) noexcept;

private:
    int fd_ = -1;
};
// Whether `temporary` (a file or folder of this user's) is a dead process's, by the rule above.
bool abandoned(const std::filesystem::path& temporary);
// The entries of `folder` whose names start with `prefix` and that are abandoned(), removed.
void remove_abandoned(const std::filesystem::path& folder, const std::string& prefix);

// A temporary folder that becomes `destination` at commit().
class OutputFolder {
public:
    // `inputs`: files the job reads (scene, profile), which the destination must not contain.
    OutputFolder(const std::string& destination, bool force, const std::vector<std::string>& inputs = {});
    ~OutputFolder();
    OutputFolder(const OutputFolder&) = delete;
    OutputFolder& operator=(const OutputFolder&) = delete;

    const std::filesystem::path& path() const { return tmp_; }            // write here
    void write(const std::string& name, const std::string& text) const;   // one file, checked
    void append(const std::string& name, const std::string& text) const;  // to it, in parts
    void commit();

private:
    std::string given_;  // as the user wrote it, for messages
    std::filesystem::path destination_, tmp_;
    bool force_, committed_ = false;
    std::vector<std::string> inputs_;
    LiveLock alive_;
};

// A temporary file that becomes `destination` at commit().
class OutputFile {
public:
    // `marked`: the content names punchline as its writer (exports), so a file punchline wrote is
    // recognised and replaced; unmarked outputs (CSV) replace an existing file only with `force`.
    OutputFile(const std::string& destination, bool force, const std::vector<std::string>& inputs = {},
               bool marked = true);
    ~OutputFile();
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;

    void write(const std::string& text);  // the whole content
    void commit();

private:
    std::string given_;
    std::filesystem::path destination_, tmp_;
    bool force_, marked_, committed_ = false;
    std::vector<std::string> inputs_;
    LiveLock alive_;
};

// Whether `folder` is a previous punchline output: manifest.json written by punchline, and no
// entry but manifest.json and the files it lists.
bool is_punchline_output_folder(const std::filesystem::path& folder);
// Whether the regular file `file` was written by punchline and is as it wrote it (its mark).
bool is_punchline_output_file(const std::filesystem::path& file);

// The JSON manifests' and JSON export's "generator" value.
constexpr const char* output_generator = "punchline";

// 64-bit FNV-1a of `bytes` as 16 hex digits: kernel cache keys, and the mark of punchline's files.
std::string content_hash(const std::string& bytes);
// A file that punchline writes to be recognised (exports, a sweep's sidecar) carries its mark in its
// first line: "punchline-output:HASH", HASH the content_hash of everything after that line. A file
// of the user's that mentions punchline, a JSON of theirs with "generator": "punchline", or an export
// edited since it was written, has no such mark and is replaced only with --force. marked_text()
// appends the mark to the first line of `text` (`json`: `text` is an object, and the mark becomes
// its first member, "punchline_output").
std::string marked_text(const std::string& text, bool json = false);

// A file's whole text ("" when it cannot be read): a child's log, an output read back.
std::string read_text(const std::filesystem::path& p);

// The whole text of an input the user named (a profile, a scene), `what` in messages: a regular
// file only (a folder, a device such as /dev/zero or a pipe is refused before it is read) of at
// most `limit` bytes. A missing, irregular or too large file is a UsageError (exit 2); one the
// system will not let us read (no permission, an I/O error) an OutputError (exit 5); each names
// the path.
constexpr std::size_t max_input_bytes = 4u << 20;  // 4 MiB: a profile is a few lines, a scene some pages
std::string read_input_file(const std::string& path, const std::string& what, std::size_t limit = max_input_bytes);
// text split at each `by`, empty parts kept ("a,,b," is "a", "", "b", ""): CSV rows, --at lists.
std::vector<std::string> split_text(const std::string& text, char by);

// SIGINT, SIGTERM and SIGHUP remove the pending temporaries (outputs, kernel-cache files) and
// stop the running compiler before the process dies of the signal; one the process ignored when it
// started (nohup, a background job of a script) stays ignored, in its children too. Call once,
// first thing in main, before any thread starts (it blocks those signals and waits for them in its
// own thread).
void install_signal_cleanup();

// Temporaries and child processes the signal cleanup takes care of (used by the classes above
// and by the kernel cache; a child is the leader of a process group of its own).
void register_temporary(const std::filesystem::path& p);
void unregister_temporary(const std::filesystem::path& p);
void register_child(int pid);
void unregister_child(int pid);

// Runs argv (found on PATH) with stdout and stderr into `log`, signals unblocked (the CLI blocks
// them for its cleanup thread), in a process group of its own that the signal cleanup stops, and
// killed after `timeout_seconds`, in the folder `cwd` (empty: this one): the kernel generator and
// compiler, gnuplot.
struct ChildResult {
    enum State { finished, not_started, timed_out } state;
    int status;         // finished: the exit status (128 + N for signal N)
    std::string error;  // not_started: why
};
ChildResult run_child_process(const std::vector<std::string>& argv, const std::filesystem::path& log,
                              double timeout_seconds, const std::filesystem::path& cwd = {});

}  // namespace punchline
