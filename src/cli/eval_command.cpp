// `punchline eval FILE --field F --at LIST`: CSV of one field at a list of points.
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "punchline/number_format.hpp"

namespace punchline::cli {

using namespace GiNaC;

namespace {

struct Options {
    std::string file, field, at, backend = "exact";
    std::vector<std::string> sets;
    int digits = 20;
};

struct FieldSpec {
    const char* name;
    bool point;  // items are x:z pairs
    const char* inputs;
    const char* outputs;
};

const std::vector<FieldSpec>& fields() {
    static const std::vector<FieldSpec> f = {
        {"dforce", false, "s", "dforce"},          {"force", false, "a", "force"},
        {"pressure", false, "x", "pressure"},      {"edge", false, "a", "k_left,k_right"},
        {"potential", true, "x,z", "re_phi,im_phi"}, {"dpotential", true, "x,z", "re_dphi,im_dphi"},
    };
    return f;
}

struct Item {
    std::string text;  // as given, echoed in the input column(s)
    std::vector<numeric> values;
};

std::vector<Item> parse_items(const std::string& list, bool pairs) {
    std::vector<Item> items;
    std::stringstream ss(list);
    std::string tok;
    while (std::getline(ss, tok, ',')) {
        Item it;
        it.text = tok;
        std::vector<std::string> parts;
        if (pairs) {
            const size_t c = tok.find(':');
            if (c == std::string::npos) throw UsageError("bad --at item '" + tok + "': expected x:z");
            parts = {tok.substr(0, c), tok.substr(c + 1)};
        } else {
            parts = {tok};
        }
        for (const std::string& p : parts) {
            const auto v = parse_exact_number(p);
            if (!v) throw UsageError("bad --at item '" + tok + "': '" + p + "' is not a number");
            it.values.push_back(*v);
        }
        items.push_back(it);
    }
    if (items.empty()) throw UsageError("--at needs at least one item");
    return items;
}

// A value, or inf/nan where the field is singular at the point.
std::string cell(const std::function<numeric()>& f, int digits) {
    try {
        return format_number(f(), digits);
    } catch (const pole_error&) {
        return "inf";
    }
}

int run(const Options& o) {
    const FieldSpec* spec = nullptr;
    for (const FieldSpec& f : fields())
        if (o.field == f.name) spec = &f;
    if (!spec) throw UsageError("unknown --field '" + o.field + "'");
    if (o.backend != "exact")
        throw UsageError("unknown --backend '" + o.backend + "' (available: exact)");
    if (o.digits < 1 || o.digits > 2000) throw UsageError("--digits must be between 1 and 2000");
    const std::vector<Item> items = parse_items(o.at, spec->point);

    const Profile p = load_profile(o.file);
    const ValueMap values = parse_sets(p, o.sets);
    Derivation d(p, values);
    ExactBackend backend(d, values, o.digits);
    const int shown = std::max(o.digits, 17);
    const std::string f = spec->name;

    // Admissibility first, so that no partial output is written.
    if (f == "force" || f == "edge") {
        numeric amax = 0;
        for (const Item& it : items) amax = std::max(amax, it.values[0]);
        if (!amax.is_positive()) throw UsageError(f + ": a must be > 0");
        backend.check_admissible(amax);
    } else if (f != "dforce") {
        backend.check_admissible(backend.contact_length());
    }

    std::ostringstream out;
    out << spec->inputs << "," << spec->outputs << "\n";
    for (const Item& it : items) {
        out << (spec->point ? it.text.substr(0, it.text.find(':')) + "," + it.text.substr(it.text.find(':') + 1)
                            : it.text);
        const numeric& v0 = it.values[0];
        if (f == "dforce") out << "," << cell([&] { return backend.dforce(v0); }, shown);
        else if (f == "force") out << "," << cell([&] { return backend.force(v0); }, shown);
        else if (f == "pressure") out << "," << cell([&] { return backend.pressure(v0); }, shown);
        else if (f == "edge") {
            const auto k = backend.edge_factors(v0);
            out << "," << format_number(k.first, shown) << "," << format_number(k.second, shown);
        } else {
            const numeric v = f == "potential" ? backend.potential(v0, it.values[1]) : backend.dpotential(v0, it.values[1]);
            out << "," << format_number(v.real(), shown) << "," << format_number(v.imag(), shown);
        }
        out << "\n";
    }
    std::cout << out.str();
    return 0;
}

}  // namespace

std::function<int()> add_eval(CLI::App& app) {
    auto o = std::make_shared<Options>();
    CLI::App* c = app.add_subcommand("eval", "Evaluate one derived field at a list of points (CSV on stdout)");
    c->add_option("file", o->file, "Profile file (.prof)")->required();
    c->add_option("--set", o->sets, "Override a parameter: NAME=VALUE (repeatable); a=VALUE sets the contact length");
    c->add_option("--field", o->field, "dforce | force | pressure | edge | potential | dpotential")->required();
    c->add_option("--at", o->at,
                  "Comma-separated points: s, a or x (punch frame) values, or x:z pairs for potentials; "
                  "use --at=LIST when the list starts with '-'")
        ->required()
        ->allow_extra_args(false);
    c->add_option("--backend", o->backend, "exact (GiNaC/CLN)");
    c->add_option("--digits", o->digits, "Significant digits (default 20; at least 17 are printed)");
    return [o, c]() { return c->parsed() ? run(*o) : -1; };
}

}  // namespace punchline::cli
