// libFuzzer target: the scene reader (src/scene/scene_reader.cpp, TOML through toml++). Each
// input is written as a scene file next to copies of the shipped profiles (a scene names its
// profile relative to itself). Any input must give a scene or a ProfileError with a place, or a
// UsageError; anything else is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "punchline/scene.hpp"
#include "punchline/output.hpp"
#include "punchline/special.hpp"

namespace {

// The scratch folder, removed when the process exits (libFuzzer ends a run by exit()); a crash
// leaves it, named by the pid, for the finding's replay.
std::filesystem::path& scratch_path() {
    static std::filesystem::path p;
    return p;
}

void remove_scratch() {
    std::error_code ec;
    if (!scratch_path().empty()) std::filesystem::remove_all(scratch_path(), ec);
}

std::filesystem::path scratch() {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("punchline-fuzz-scene-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    scratch_path() = dir;
    std::atexit(remove_scratch);
    for (const auto& f : fs::directory_iterator(PUNCHLINE_SOURCE_DIR "/profiles"))
        if (f.path().extension() == ".prof")
            fs::copy_file(f.path(), dir / f.path().filename(), fs::copy_options::skip_existing);
    return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::filesystem::path dir = [] {
        punchline::register_special_functions();
        return scratch();
    }();
    if (size > punchline::max_input_bytes) return 0;  // what punchline reads of an input file at most
    const std::filesystem::path file = dir / "fuzz.scene";
    std::ofstream(file, std::ios::binary)
        .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    try {
        punchline::load_scene(file.string());
    } catch (const punchline::ProfileError&) {
    } catch (const punchline::UsageError&) {}
    return 0;
}
