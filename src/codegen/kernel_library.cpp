// Run-time compilation of generated kernels into a content-hashed cache, loaded with dlopen.
#include <dlfcn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "punchline/codegen.hpp"

namespace punchline {

namespace fs = std::filesystem;

namespace {

const char* flags = "-std=c++17 -O2 -fPIC -shared";

std::string fnv1a(const std::string& s) {
    std::uint64_t h = 1469598103934665603ULL;
    for (const unsigned char c : s) {
        h ^= c;
        h *= 1099511628211ULL;
    }
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

std::string KernelLibrary::cache_dir() {
    if (const char* c = std::getenv("PUNCHLINE_CACHE"); c && *c) return c;
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/punchline";
    if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/punchline";
    return (fs::temp_directory_path() / "punchline-cache").string();
}

std::string KernelLibrary::compiler() {
    if (const char* c = std::getenv("PUNCHLINE_CXX"); c && *c) return c;
    return "c++";
}

KernelLibrary::KernelLibrary(const std::string& what, const std::function<std::string()>& generate) {
    const std::string cxx = compiler();
    const std::string key = fnv1a(std::string(generator_version) + "\n" + cxx + "\n" + flags + "\n" + what);
    const fs::path dir = cache_dir();
    fs::create_directories(dir);
    const fs::path lib = dir / ("kernels-" + key + ".so");
    path_ = lib.string();
    from_cache_ = fs::exists(lib);
    if (!from_cache_) {
        // unique temporaries, renamed into place: concurrent processes cannot see a partial file
        const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(std::rand());
        const fs::path src = dir / ("kernels-" + key + "." + tag + ".cpp");
        const fs::path tmp = dir / ("kernels-" + key + "." + tag + ".so");
        const fs::path err = dir / ("kernels-" + key + "." + tag + ".log");
        std::ofstream(src) << generate();
        const std::string cmd = "'" + cxx + "' " + flags + " -o '" + tmp.string() + "' '" + src.string() + "' 2> '" +
                                err.string() + "'";
        const int rc = std::system(cmd.c_str());
        const std::string log = read(err);
        fs::remove(src);
        fs::remove(err);
        if (rc != 0 || !fs::exists(tmp)) {
            fs::remove(tmp);
            throw std::runtime_error("compiling the generated kernels failed (" + cxx + ", exit status " +
                                     std::to_string(WIFEXITED(rc) ? WEXITSTATUS(rc) : rc) + ")" +
                                     (log.empty() ? std::string() : ":\n" + log));
        }
        fs::rename(tmp, lib);
    }
    handle_ = ::dlopen(path_.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle_) throw std::runtime_error(std::string("loading the generated kernels failed: ") + ::dlerror());
}

KernelLibrary::~KernelLibrary() {
    if (handle_) ::dlclose(handle_);
}

void* KernelLibrary::symbol(const char* name) const {
    if (builtin_) {
        auto it = builtin_->symbols.find(name);
        return it == builtin_->symbols.end() ? nullptr : it->second;
    }
    return ::dlsym(handle_, name);
}

}  // namespace punchline
