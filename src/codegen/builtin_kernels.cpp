// The registry of kernels compiled into libpunchline (the shipped profiles, generated at build
// time), and the generator of their sources.
#include <dlfcn.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <sstream>

#include "kernel_generator.hpp"
#include "punchline/codegen.hpp"
#include "punchline/errors.hpp"
#include "punchline/number_format.hpp"

namespace punchline {

namespace {

// function-local statics: the generated registrars run during static initialisation, in any order
std::map<std::string, BuiltinKernels>& registry() {
    static std::map<std::string, BuiltinKernels> r;
    return r;
}
std::mutex& registry_mutex() {
    static std::mutex m;
    return m;
}

// A C string literal of any text: printable ASCII as is, everything else as octal escapes.
std::string c_literal(const std::string& s) {
    std::string out = "\"";
    for (const unsigned char c : s) {
        if (c == '"' || c == '\\' || c == '?') {
            out += '\\';
            out += static_cast<char>(c);
        } else if (c >= 0x20 && c < 0x7f) {
            out += static_cast<char>(c);
        } else {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\%03o", c);
            out += buf;
        }
    }
    return out + "\"";
}

// On a processor with a SIMD set beyond the baseline, the built-in kernels compiled for it: a module
// beside libpunchline (the build folder) or in its punchline/ folder (installed), whose registrars
// replace the baseline kernels (more lanes win). dlopen with RTLD_LOCAL, as the run-time kernels:
// libpunchline never binds to the module's symbols, and the module (hidden visibility) calls its
// own SIMD copies of the runtime's inline functions, libpunchline only for what it exports (the
// registry, 2F1).
void load_simd_kernels() {
    static std::once_flag once;
    std::call_once(once, [] {
        const SimdIsa isa = simd_isa();
        if (isa.name.empty()) return;
        Dl_info info{};
        if (!::dladdr(reinterpret_cast<void*>(&register_builtin_kernels), &info) || !info.dli_fname) return;
        const std::filesystem::path dir = std::filesystem::path(info.dli_fname).parent_path();
        const std::string file = "punchline-kernels-" + isa.name + ".so";
        for (const auto& p : {dir / file, dir / "punchline" / file}) {
            std::error_code ec;
            if (!std::filesystem::exists(p, ec)) continue;
            if (!::dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL))
                warn("the " + isa.name + " built-in kernels did not load (" + ::dlerror() +
                     "): using the baseline ones");
            return;
        }
    });
}

}  // namespace

const std::vector<FieldKind> kernel_fields = {FieldKind::force,      FieldKind::dforce,     FieldKind::pressure,
                                              FieldKind::edge_left,  FieldKind::edge_right, FieldKind::potential,
                                              FieldKind::dpotential, FieldKind::gap};

std::string kernel_profile_key(const Derivation& d) {
    // the text alone is not enough: a scene's material turns a 'let A' into a parameter, which
    // the parameter list shows (printed expressions would not do: GiNaC orders terms by symbol
    // creation, which differs between processes)
    std::string key = d.profile().text + "\nparameters";
    for (const ParamDecl& p : d.profile().params) key += " " + p.name;
    key += "\n";
    if (d.routes() == Routes::quadrature) key += "routes quadrature\n";
    for (const auto& [name, v] : d.fixed_parameters()) key += "fixed " + name + "=" + format_number(v, 40) + "\n";
    return key;
}

void register_builtin_kernels(const std::string& profile_key, BuiltinKernels kernels) {
    std::lock_guard<std::mutex> lock(registry_mutex());
    auto it = registry().find(profile_key);
    if (it == registry().end() || it->second.lanes < kernels.lanes) registry()[profile_key] = std::move(kernels);
}

const BuiltinKernels* find_builtin_kernels(const std::string& profile_key) {
    load_simd_kernels();
    std::lock_guard<std::mutex> lock(registry_mutex());
    auto it = registry().find(profile_key);
    return it == registry().end() ? nullptr : &it->second;
}

std::vector<std::string> builtin_kernel_profiles() {
    load_simd_kernels();
    std::lock_guard<std::mutex> lock(registry_mutex());
    std::vector<std::string> names;
    for (const auto& [key, k] : registry()) names.push_back(k.profile);
    return names;
}

std::string generate_builtin_kernels(Derivation& d, const std::string& profile_name) {
    std::ostringstream o;
    o << "// Built-in kernels of the shipped profile " << profile_name << ", generated at build time by\n"
      << "// punchline-generate (" << generator_version << "): do not edit.\n"
      << "#include \"punchline/codegen.hpp\"\n#include \"runtime/simd_double.hpp\"\n"
      << "#include \"runtime/cauchy_double.hpp\"\n#include \"runtime/hyp2f1_arb.hpp\"\n\n"
      << "namespace {\n\n"
      << cpp_runtime_wrappers(true) << "\n"
      << lane_entry_points("static") << "\n"
      << kernel_functions(d, kernel_fields, "static") << block_functions(d, kernel_fields, "static")
      << "struct Registrar {\n    Registrar() {\n        punchline::BuiltinKernels k;\n"
      << "        k.profile = " << c_literal(profile_name) << ";\n"
      << "        k.lanes = punchline_runtime::lanes;\n"
      << "        k.symbols = {";
    std::vector<std::string> symbols = kernel_symbols(d, kernel_fields);
    symbols.insert(symbols.end(), lane_entry_names().begin(), lane_entry_names().end());
    for (size_t i = 0; i < symbols.size(); ++i)
        o << (i ? ",\n                     " : "") << "{\"" << symbols[i] << "\", reinterpret_cast<void*>(&"
          << symbols[i] << ")}";
    o << "};\n        punchline::register_builtin_kernels(" << c_literal(kernel_profile_key(d)) << ", std::move(k));\n"
      << "    }\n} registrar;\n\n}  // namespace\n";
    return o.str();
}

}  // namespace punchline
