// Text meant to be kept (derive's, export's) from a fresh generator process (codegen.hpp's
// TextRequest): the record, the generator's side, and the caller's, which checks the request
// itself first so that its errors are its own.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "punchline/codegen.hpp"
#include "punchline/errors.hpp"
#include "punchline/evaluation.hpp"
#include "punchline/output.hpp"

namespace punchline {

namespace fs = std::filesystem;

namespace {

const char* header = "punchline-text-request 1";

// Every value is written as KEY LENGTH, a newline, then LENGTH bytes and a newline: file names and
// profile texts may hold anything.
void put(std::ostringstream& o, const std::string& key, const std::string& value) {
    o << key << " " << value.size() << "\n" << value << "\n";
}

bool take(std::istream& in, std::string& key, std::string& value) {
    std::string line;
    if (!std::getline(in, line)) return false;
    const size_t space = line.find(' ');
    if (space == std::string::npos) throw std::invalid_argument("text request: bad line '" + line + "'");
    key = line.substr(0, space);
    const unsigned long n = std::stoul(line.substr(space + 1));
    value.assign(n, '\0');
    if (!in.read(value.data(), static_cast<std::streamsize>(n)) || in.get() != '\n')
        throw std::invalid_argument("text request: '" + key + "' cut short");
    return true;
}

// The child's message back as the exception it was there: exit status 2, 3 (FILE:LINE:COL:
// message, FILE the request's), 4; anything else is this program's failure.
[[noreturn]] void rethrow_child(const TextRequest& r, int status, std::string message) {
    while (!message.empty() && message.back() == '\n') message.pop_back();
    if (status == 2) throw UsageError(message);
    if (status == 4) throw AdmissibilityError(message);
    if (status == 3 && message.compare(0, r.file.size() + 1, r.file + ":") == 0) {
        std::istringstream at(message.substr(r.file.size() + 1));
        int line = 0, column = 0;
        char colon1 = 0, colon2 = 0;
        if (at >> line >> colon1 >> column >> colon2 && colon1 == ':' && colon2 == ':') {
            std::string rest;
            std::getline(at, rest);
            throw ProfileError({r.file, line, column}, rest.empty() ? rest : rest.substr(1));
        }
    }
    throw std::runtime_error("the generator failed on the text request (exit status " + std::to_string(status) +
                             "): " + message);
}

}  // namespace

std::string TextRequest::text() const {
    std::ostringstream o;
    o << header << "\n";
    put(o, "kind", kind == Kind::derive ? "derive" : "export");
    put(o, "to", exported.to);
    put(o, "namespace", exported.name_space);
    put(o, "standalone", exported.standalone ? "1" : "0");
    for (const std::string& f : exported.fields) put(o, "field", f);
    for (const std::string& s : sets) put(o, "set", s);
    put(o, "file", file);
    put(o, "profile", profile_text);
    return o.str();
}

TextRequest TextRequest::parse(const std::string& text) {
    std::istringstream in(text);
    std::string line, key, value;
    if (!std::getline(in, line) || line != header) throw std::invalid_argument("not a text request");
    TextRequest r;
    while (take(in, key, value)) {
        if (key == "kind") r.kind = value == "derive" ? Kind::derive : Kind::export_;
        else if (key == "to") r.exported.to = value;
        else if (key == "namespace") r.exported.name_space = value;
        else if (key == "standalone") r.exported.standalone = value == "1";
        else if (key == "field") r.exported.fields.push_back(value);
        else if (key == "set") r.sets.push_back(value);
        else if (key == "file") r.file = value;
        else if (key == "profile") r.profile_text = value;
        else throw std::invalid_argument("text request: unknown key '" + key + "'");
    }
    return r;
}

std::string produce_text(const TextRequest& r) {
    const Profile p = parse_profile(r.profile_text, r.file);
    const ValueMap values = parse_sets(p, r.sets);
    if (r.kind == TextRequest::Kind::export_) check_export(r.exported);
    Derivation d(p, values);
    return r.kind == TextRequest::Kind::derive ? derivation_text(p, d) : export_closed_forms(p, d, values, r.exported);
}

std::string kept_text(const TextRequest& r) {
    {  // the request checked here (cheap: the fields are derived in the child), its errors ours
        const Profile p = parse_profile(r.profile_text, r.file);
        const ValueMap values = parse_sets(p, r.sets);
        if (r.kind == TextRequest::Kind::export_) check_export(r.exported);
        Derivation d(p, values);
    }
    std::string folder = (fs::temp_directory_path() / "punchline-text-XXXXXX").string();
    if (!::mkdtemp(folder.data())) return produce_text(r);  // no room for the exchange: this process's text
    register_temporary(folder);
    struct Cleanup {
        fs::path path;
        ~Cleanup() {
            std::error_code ec;
            fs::remove_all(path, ec);
            unregister_temporary(path);
        }
    } cleanup{folder};
    const fs::path request = cleanup.path / "request", out = cleanup.path / "text", log = cleanup.path / "log";
    {
        std::ofstream f(request, std::ios::binary);
        f << r.text();
        if (!f.flush()) return produce_text(r);
    }
    const std::string gen = KernelLibrary::generator();
    const ChildResult c =
        run_child_process({gen, "--text", request.string(), out.string()}, log, KernelLibrary::timeout_seconds());
    if (c.state == ChildResult::not_started) {
        warn("cannot run the generator '" + gen + "' (" + c.error +
             "): the text comes from this process, whose term order may differ from call to call");
        return produce_text(r);
    }
    if (c.state == ChildResult::timed_out)
        throw CompileError("the generator did not finish the text within " +
                           std::to_string(static_cast<long>(KernelLibrary::timeout_seconds())) +
                           " s ($PUNCHLINE_COMPILE_TIMEOUT sets the limit)");
    if (c.status != 0) rethrow_child(r, c.status, read_text(log));
    return read_text(out);
}

}  // namespace punchline
