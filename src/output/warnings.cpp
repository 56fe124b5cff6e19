#include <iostream>
#include <mutex>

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

void set_warning_handler(void (*h)(const std::string&)) {
    std::lock_guard<std::mutex> lock(mutex);
    handler = h ? h : to_stderr;
}

}  // namespace punchline
