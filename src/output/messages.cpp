// Messages: warnings, requests to stop, and the nearest allowed name for "did you mean".
#include <algorithm>
#include <atomic>
#include <cctype>
#include <iostream>
#include <mutex>
#include <vector>

#include "punchline/errors.hpp"

namespace punchline {

namespace {
void to_stderr(const std::string& message) { std::cerr << "punchline: warning: " << message << "\n"; }
void (*handler)(const std::string&) = to_stderr;
std::mutex mutex;
}  // namespace

void warn(const std::string& message) {
    std::lock_guard<std::mutex> lock(mutex);
    handler(message);
}

namespace {
std::atomic<bool> stop_requested{false};
}  // namespace

void request_interrupt(bool stop) { stop_requested = stop; }

void check_interrupt() {
    if (stop_requested.load(std::memory_order_relaxed)) throw Interrupted();
}

void set_warning_handler(void (*h)(const std::string&)) {
    std::lock_guard<std::mutex> lock(mutex);
    handler = h ? h : to_stderr;
}

namespace {
// insertions, deletions and substitutions, case ignored
size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t up = row[j];
            const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                              std::tolower(static_cast<unsigned char>(b[j - 1]));
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}
}  // namespace

std::string nearest_name(const std::string& name, const std::vector<std::string>& allowed) {
    std::string best;
    size_t d = std::max<size_t>(2, name.size() / 3) + 1;  // close: at most max(2, a third) edits
    for (const std::string& a : allowed)
        if (const size_t e = edit_distance(name, a); e < d) d = e, best = a;
    return best;
}

}  // namespace punchline
