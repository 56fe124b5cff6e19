// Scene files (TOML, read with toml++): see profiles/jaeger2002_fem.scene for the format.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <toml++/toml.h>

#include "punchline/fields.hpp"
#include "punchline/number_format.hpp"
#include "punchline/output.hpp"
#include "punchline/scene.hpp"

namespace punchline {

using namespace GiNaC;

namespace {

SourceLocation at(const std::string& file, const toml::node& n) {
    return {file, static_cast<int>(n.source().begin.line), static_cast<int>(n.source().begin.column)};
}

class Reader {
public:
    explicit Reader(std::string file) : file_(std::move(file)) {}

    ProfileError error(const toml::node& n, const std::string& msg) const { return ProfileError(at(file_, n), msg); }

    // TOML numbers are doubles (or integers): the shortest decimal that round-trips, read exactly.
    numeric number(const toml::node& n, const std::string& what) const {
        // integers first: toml++'s value<int64_t>() of a float out of range is undefined (fuzzing: 1e37)
        if (n.is_integer()) return numeric(static_cast<long>(n.as_integer()->get()));
        if (auto d = n.value<double>()) {
            if (!std::isfinite(*d)) throw error(n, what + " must be a finite number, not " + std::to_string(*d));
            return shortest_decimal(*d);
        }
        throw error(n, what + " must be a number");
    }

    numeric positive(const toml::node& n, const std::string& what) const {
        const numeric v = number(n, what);
        if (!v.is_positive()) throw error(n, what + " must be > 0, not " + short_number(v));
        return v;
    }

    // Every key of `t` must be one of `allowed` (the scene schema): a misspelt key is an error,
    // with the nearest allowed key when it is close.
    void only(const toml::table& t, const std::vector<std::string>& allowed, const std::string& where) const {
        for (const auto& [k, v] : t) {
            const std::string key(k.str());
            if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
            std::string msg = "unknown key '" + key + "' in " + where;
            if (const std::string near = nearest_name(key, allowed); !near.empty())
                msg += " (did you mean '" + near + "'?)";
            std::string all;
            for (const std::string& a : allowed) all += (all.empty() ? "" : ", ") + a;
            throw ProfileError(
                {file_, static_cast<int>(k.source().begin.line), static_cast<int>(k.source().begin.column)},
                msg + "; the keys there are " + all);
        }
    }

    numeric number(const toml::table& t, const std::string& key, const toml::node& owner) const {
        const toml::node* n = t.get(key);
        if (!n) throw error(owner, "missing '" + key + "'");
        return number(*n, "'" + key + "'");
    }

    std::optional<numeric> optional_number(const toml::table& t, const std::string& key) const {
        const toml::node* n = t.get(key);
        if (!n) return std::nullopt;
        return number(*n, "'" + key + "'");
    }

    const toml::table& table(const toml::node& n, const std::string& what) const {
        if (!n.is_table()) throw error(n, what + " must be a table");
        return *n.as_table();
    }

    std::string file_;
};

// [from, to, count]: count equally spaced exact values.
std::vector<numeric> read_linspace(const Reader& r, const toml::node& n, const std::string& what) {
    const toml::array* a = n.as_array();
    if (!a || a->size() != 3) throw r.error(n, what + " must be [from, to, count]");
    const numeric lo = r.number(*a->get(0), what), hi = r.number(*a->get(1), what), cnt = r.number(*a->get(2), what);
    if (!cnt.is_integer() || cnt < 1 || cnt > 100000)
        throw r.error(n, what + ": count must be an integer in [1, 100000]");
    return equally_spaced(lo, hi, cnt.to_long());
}

std::vector<numeric> read_list(const Reader& r, const toml::node& n, const std::string& what) {
    const toml::array* a = n.as_array();
    if (!a || a->empty()) throw r.error(n, what + " must be a non-empty list of numbers");
    std::vector<numeric> v;
    for (const toml::node& e : *a) v.push_back(r.number(e, what));
    return v;
}

// grid = {x = [from, to, count], z = [from, to, count]}, z in the body
Points read_grid(const Reader& r, const toml::node& grid) {
    const toml::table& g = r.table(grid, "'grid'");
    r.only(g, {"x", "z"}, "'grid'");
    if (!g.get("x") || !g.get("z")) throw r.error(grid, "'grid' needs x = [from, to, count] and z = [from, to, count]");
    Points p{read_linspace(r, *g.get("x"), "'grid.x'"), read_linspace(r, *g.get("z"), "'grid.z'")};
    for (const numeric& z : p.z)
        if (!z.is_negative()) throw r.error(grid, "'grid.z' must lie in the body, z < 0");
    return p;
}

Points read_points(const Reader& r, const toml::table& out, const toml::node& owner) {
    if (const toml::node* line = out.get("line")) return {read_linspace(r, *line, "'line'"), {}};
    if (const toml::node* grid = out.get("grid")) return read_grid(r, *grid);
    if (const toml::node* pts = out.get("x")) return {read_list(r, *pts, "'x'"), {}};
    throw r.error(owner, "an output needs line = [from, to, count], grid = {x = [...], z = [...]} or x = [...]");
}

// [[step]] entries (scene.hpp's LoadStep::Kind::general): each sets the normal load (contact or
// force), the tangential force, or both; what it omits stays as it was.
void read_general_steps(const Reader& r, Scene& s, const toml::node& n) {
    const toml::array* arr = n.as_array();
    if (!arr) throw r.error(n, "'step' must be an array of tables [[step]]");
    for (const toml::node& e : *arr) {
        const toml::table& t = r.table(e, "[[step]]");
        r.only(t, {"contact", "force", "tangential"}, "[[step]]");
        LoadStep st{LoadStep::Kind::general, r.optional_number(t, "contact"), r.optional_number(t, "force"),
                    at(r.file_, e), r.optional_number(t, "tangential")};
        if (st.length && st.force) throw r.error(e, "give at most one of 'contact' and 'force'");
        if (!st.length && !st.force && !st.tangential)
            throw r.error(e, "a [[step]] sets 'contact' or 'force', 'tangential', or both");
        if (st.length) r.positive(*t.get("contact"), "'contact'");
        if (st.force) r.positive(*t.get("force"), "'force'");
        if (s.steps.empty() && !st.length && !st.force)
            throw r.error(e, "the first [[step]] needs a normal load: 'contact' or 'force'");
        s.steps.push_back(st);
    }
}

// The step numbers of a 'steps' list, each in the load history.
std::vector<int> read_steps(const Reader& r, const Scene& s, const toml::node& list) {
    const toml::array* st = list.as_array();
    if (!st || st->empty()) throw r.error(list, "'steps' must be a list of step numbers");
    std::vector<int> steps;
    for (const toml::node& n : *st) {
        const numeric k = r.number(n, "'steps'");
        if (!k.is_integer() || k < 1 || k > static_cast<long>(s.steps.size()))
            throw r.error(
                n, "no step " + short_number(k) + " in the load history (1.." + std::to_string(s.steps.size()) + ")");
        steps.push_back(static_cast<int>(k.to_long()));
    }
    return steps;
}

int read_digits(const Reader& r, const toml::node& d) {
    const numeric v = r.number(d, "'digits'");
    if (!v.is_integer() || v < 1 || v > max_digits)
        throw r.error(d, "'digits' must be an integer in [1, " + std::to_string(max_digits) + "]");
    return static_cast<int>(v.to_long());
}

const std::vector<std::string> output_keys = {"field", "steps", "line", "grid", "x", "xref"};

// One [[output]] (or the data of a [[plot]]): the field, its steps and points, checked.
OutputRequest read_output(const Reader& r, const Scene& s, const toml::table& t, const toml::node& e) {
    OutputRequest o;
    o.where = at(r.file_, e);
    const auto field = t["field"].value<std::string>();
    const FieldSpec* spec = field ? find_field(*field) : nullptr;
    if (!spec || !spec->scene_output) throw r.error(e, "'field' must be one of " + field_names(true));
    o.field = *field;
    const toml::node* st = t.get("steps");
    if (!st) throw r.error(e, "'steps' must be a list of step numbers");
    o.steps = read_steps(r, s, *st);
    for (size_t k = 0; k < o.steps.size(); ++k)
        if (o.field == "traction" && s.steps[size_t(o.steps[k]) - 1].kind == LoadStep::Kind::normal)
            throw r.error(*st->as_array()->get(k), "'" + o.field + "' needs a [[tangential]] step, step " +
                                                       std::to_string(o.steps[k]) + " is normal");
    o.points = read_points(r, t, e);
    if (o.points.x.size() * std::max<size_t>(1, o.points.z.size()) > max_listed_points)
        throw r.error(e, "an output of " + std::to_string(o.points.x.size() * o.points.z.size()) + " points: at most " +
                             std::to_string(max_listed_points));
    if (o.field == "stress" && o.points.z.empty()) throw r.error(e, "'stress' needs grid = {x = [...], z = [...]}");
    if (o.field != "stress" && !o.points.z.empty())
        throw r.error(e, "'" + o.field + "' is a surface field: use line or x");
    o.xref = r.optional_number(t, "xref");
    const bool displacement = o.field == "uz" || o.field == "ux";
    if (displacement && !o.xref) throw r.error(e, "'" + o.field + "' needs 'xref', the datum");
    if (!displacement && o.xref)
        throw r.error(*t.get("xref"), "'xref' (a displacement datum) does not apply to '" + o.field + "'");
    return o;
}

std::string optional_text(const Reader& r, const toml::table& t, const std::string& key) {
    const toml::node* n = t.get(key);
    if (!n) return "";
    if (!n->is_string()) throw r.error(*n, "'" + key + "' must be a string");
    return **n->as_string();
}

// One [[plot]]: an output's keys, then how it is drawn. Its files are NAME.png, NAME.gp and the
// data NAME_stepN.csv, so NAME is a plain file name, and no two plots share one.
PlotRequest read_plot(const Reader& r, const Scene& s, const toml::node& e) {
    const toml::table& t = r.table(e, "[[plot]]");
    PlotRequest p;
    if (const toml::node* kind = t.get("kind")) {  // the Q-delta loop: history.csv's, no fields of its own
        if (optional_text(r, t, "kind") != "loop") throw r.error(*kind, "'kind' must be \"loop\" (the Q-delta loop)");
        r.only(t, {"kind", "name", "title", "xlabel", "ylabel", "size"}, "[[plot]] of kind \"loop\"");
        if (!s.general_history())
            throw r.error(*kind, "a loop plot draws history.csv, which a history of [[step]] entries writes");
        p.loop = true;
        p.data.field = "loop";
    } else {
        std::vector<std::string> keys = output_keys;
        for (const char* k : {"name", "component", "title", "xlabel", "ylabel", "size"}) keys.push_back(k);
        r.only(t, keys, "[[plot]]");
        p.data = read_output(r, s, t, e);
    }
    p.component = optional_text(r, t, "component");
    const std::vector<std::string> components = {"sigma_x", "sigma_z", "tau_xz", "von_mises"};
    if (p.data.field != "stress" && !p.component.empty())
        throw r.error(*t.get("component"), "'component' applies to 'stress' only");
    if (p.data.field == "stress" && p.component.empty()) p.component = "von_mises";
    if (p.data.field == "stress" && std::find(components.begin(), components.end(), p.component) == components.end())
        throw r.error(*t.get("component"), "'component' must be sigma_x, sigma_z, tau_xz or von_mises");
    p.name = optional_text(r, t, "name");
    if (p.name.empty()) {
        p.name = "plot_" + p.data.field;
        for (int k = 2;
             std::any_of(s.plots.begin(), s.plots.end(), [&](const PlotRequest& q) { return q.name == p.name; }); ++k)
            p.name = "plot_" + p.data.field + "_" + std::to_string(k);
    }
    const bool plain = std::all_of(p.name.begin(), p.name.end(),
                                   [](unsigned char c) { return std::isalnum(c) || c == '_' || c == '-'; });
    if (!plain || p.name.size() > 100)
        throw r.error(*t.get("name"), "'name' must be a plain file name: letters, digits, '_' and '-'");
    // its data would be an [[output]]'s file, FIELD_stepN.csv or FIELD_K_stepN.csv
    const size_t cut = p.name.find_last_not_of("0123456789");
    const bool numbered = cut != std::string::npos && cut + 1 < p.name.size() && p.name[cut] == '_';
    if (find_field(p.name) || (numbered && find_field(p.name.substr(0, cut))))
        throw r.error(*t.get("name"), "'name' must not be a field's name (or FIELD_K): '" + p.name + "'");
    for (const PlotRequest& q : s.plots)
        if (q.name == p.name) throw r.error(*t.get("name"), "another [[plot]] is named '" + p.name + "'");
    p.title = optional_text(r, t, "title");
    p.xlabel = optional_text(r, t, "xlabel");
    p.ylabel = optional_text(r, t, "ylabel");
    if (const toml::node* size = t.get("size")) {
        const toml::array* a = size->as_array();
        if (!a || a->size() != 2) throw r.error(*size, "'size' must be [width, height] in pixels");
        for (int k = 0; k < 2; ++k) {
            const numeric v = r.number(*a->get(size_t(k)), "'size'");
            if (!v.is_integer() || v < 100 || v > 10000)
                throw r.error(*a->get(size_t(k)), "'size': pixels must be integers in [100, 10000]");
            (k == 0 ? p.width : p.height) = static_cast<int>(v.to_long());
        }
    }
    return p;
}

// [table]: surface points (x = [...] or line = [from, to, count]), points in the body
// (points = [[x, z], ...] or grid = {x = [...], z = [...]}), steps and digits; all optional.
TableRequest read_table(const Reader& r, const Scene& s, const toml::node& e) {
    const toml::table& t = r.table(e, "[table]");
    r.only(t, {"x", "line", "points", "grid", "steps", "digits"}, "[table]");
    TableRequest q;
    q.where = at(r.file_, e);
    if (t.get("x") && t.get("line")) throw r.error(*t.get("line"), "give 'x' or 'line', not both");
    if (t.get("points") && t.get("grid")) throw r.error(*t.get("grid"), "give 'points' or 'grid', not both");
    if (const toml::node* x = t.get("x")) q.x = read_list(r, *x, "'x'");
    if (const toml::node* line = t.get("line")) q.x = read_linspace(r, *line, "'line'");
    if (const toml::node* g = t.get("grid")) {
        const Points p = read_grid(r, *g);
        for (const numeric& z : p.z)
            for (const numeric& x : p.x) q.body.push_back({x, z});
    }
    if (const toml::node* pts = t.get("points")) {
        const toml::array* a = pts->as_array();
        if (!a || a->empty()) throw r.error(*pts, "'points' must be a list of [x, z] pairs");
        for (const toml::node& n : *a) {
            const toml::array* xz = n.as_array();
            if (!xz || xz->size() != 2) throw r.error(n, "'points': each point is [x, z]");
            const numeric x = r.number(*xz->get(0), "'points'"), z = r.number(*xz->get(1), "'points'");
            if (!z.is_negative()) throw r.error(n, "'points' must lie in the body, z < 0");
            q.body.push_back({x, z});
        }
    }
    if (q.x.size() + q.body.size() > max_table_points)
        throw r.error(e, "a table of at most " + std::to_string(max_table_points) + " points");
    if (const toml::node* st = t.get("steps")) q.steps = read_steps(r, s, *st);
    if (const toml::node* d = t.get("digits")) q.digits = read_digits(r, *d);
    return q;
}

}  // namespace

Scene load_scene(const std::string& path) {
    Reader r(path);
    toml::table doc;
    const std::string text = read_input_file(path, "scene");
    try {
        doc = toml::parse(text, path);
    } catch (const toml::parse_error& e) {
        throw ProfileError({path, static_cast<int>(e.source().begin.line), static_cast<int>(e.source().begin.column)},
                           std::string(e.description()));
    }
    Scene s;
    s.file = path;
    r.only(doc,
           {"profile", "digits", "backend", "parameters", "material", "normal", "tangential", "step", "output", "plot",
            "table", "history"},
           "the scene");
    const toml::node* prof = doc.get("profile");
    if (!prof || !prof->is_string()) throw ProfileError({path, 1, 1}, "missing 'profile = \"FILE.prof\"'");
    const std::filesystem::path ppath = std::filesystem::path(path).parent_path() / **prof->as_string();
    if (!std::filesystem::exists(ppath)) throw r.error(*prof, "profile file '" + ppath.string() + "' not found");
    try {
        s.profile = load_profile(ppath.string());
    } catch (const UsageError& e) {  // not a regular file, too large: the scene's line that names it
        throw r.error(*prof, e.what());
    }
    if (const toml::node* d = doc.get("digits")) s.digits = read_digits(r, *d);
    if (const toml::node* be = doc.get("backend")) {
        const auto v = be->value<std::string>();
        if (v != "exact" && v != "compiled" && v != "quadrature")
            throw r.error(*be, "'backend' must be \"exact\", \"compiled\" or \"quadrature\"");
        s.backend = *v;
    }
    if (const toml::node* params = doc.get("parameters")) {
        for (const auto& [k, v] : r.table(*params, "'parameters'")) {
            const std::string name(k.str());
            if (!s.profile.find_param(name)) {
                std::vector<std::string> names;
                for (const ParamDecl& q : s.profile.params) names.push_back(q.name);
                const std::string near = nearest_name(name, names);
                throw r.error(v, "the profile " + s.profile.file + " has no parameter '" + name + "'" +
                                     (near.empty() ? "" : " (did you mean '" + near + "'?)"));
            }
            s.parameters[name] = r.number(v, "'" + name + "'");
        }
    }
    const toml::node* mat = doc.get("material");
    if (!mat)
        throw ProfileError({path, 1, 1}, "missing [material] (E, nu of the body; rigid_punch or [material.punch])");
    const toml::table& m = r.table(*mat, "[material]");
    r.only(m, {"E", "nu", "plane", "rigid_punch", "punch", "friction"}, "[material]");
    s.material.body = {r.number(m, "E", *mat), r.number(m, "nu", *mat)};
    if (const toml::node* pl = m.get("plane")) {
        const auto v = pl->value<std::string>();
        if (v != "strain" && v != "stress") throw r.error(*pl, "'plane' must be \"strain\" or \"stress\"");
        s.material.plane = *v == "strain" ? Plane::strain : Plane::stress;
    }
    if (const toml::node* pu = m.get("punch")) {
        const toml::table& t = r.table(*pu, "[material.punch]");
        r.only(t, {"E", "nu"}, "[material.punch]");
        s.material.punch = Elastic{r.number(t, "E", *pu), r.number(t, "nu", *pu)};
    } else if (const toml::node* rigid = m.get("rigid_punch"); !rigid || !rigid->value<bool>().value_or(false)) {
        throw r.error(*mat, "say 'rigid_punch = true' or give [material.punch] with E and nu");
    }
    try {
        s.material.validate();
    } catch (const UsageError& e) {
        throw r.error(*mat, e.what());
    }
    if (auto f = r.optional_number(m, "friction")) {
        if (f->is_negative()) throw r.error(*m.get("friction"), "'friction' must be >= 0");
        s.friction = *f;
    }
    auto steps = [&](const char* key, LoadStep::Kind kind, const char* length, const char* force) {
        const toml::node* n = doc.get(key);
        if (!n) return;
        const toml::array* arr = n->as_array();
        if (!arr) throw r.error(*n, std::string("'") + key + "' must be an array of tables [[" + key + "]]");
        for (const toml::node& e : *arr) {
            const toml::table& t = r.table(e, std::string("[[") + key + "]]");
            r.only(t, {length, force}, std::string("[[") + key + "]]");
            LoadStep st{kind, r.optional_number(t, length), r.optional_number(t, force), at(path, e), std::nullopt};
            if (st.length.has_value() == st.force.has_value())
                throw r.error(e, std::string("give exactly one of '") + length + "' and '" + force + "'");
            // a contact or a force must be > 0; a stick length may be 0 (full slip)
            if (st.force) r.positive(*t.get(force), std::string("'") + force + "'");
            if (st.length && kind == LoadStep::Kind::normal)
                r.positive(*t.get(length), std::string("'") + length + "'");
            if (st.length && st.length->is_negative())
                throw r.error(*t.get(length), std::string("'") + length + "' must be >= 0");
            s.steps.push_back(st);
        }
    };
    steps("normal", LoadStep::Kind::normal, "contact", "force");
    steps("tangential", LoadStep::Kind::tangential, "stick", "force");
    if (const toml::node* n = doc.get("step")) {
        if (!s.steps.empty())
            throw r.error(*n,
                          "a scene gives its load history as [[step]] entries or as [[normal]] and "
                          "[[tangential]] ones, not both");
        read_general_steps(r, s, *n);
    } else if (s.steps.empty() || s.steps[0].kind != LoadStep::Kind::normal) {
        throw ProfileError({path, 1, 1}, "the load history needs at least one [[normal]] step (or [[step]] entries)");
    }
    if (const toml::node* outs = doc.get("output")) {
        const toml::array* arr = outs->as_array();
        if (!arr) throw r.error(*outs, "'output' must be an array of tables [[output]]");
        for (const toml::node& e : *arr) {
            const toml::table& t = r.table(e, "[[output]]");
            r.only(t, output_keys, "[[output]]");
            s.outputs.push_back(read_output(r, s, t, e));
        }
    }
    if (const toml::node* plots = doc.get("plot")) {
        const toml::array* arr = plots->as_array();
        if (!arr) throw r.error(*plots, "'plot' must be an array of tables [[plot]]");
        for (const toml::node& e : *arr) s.plots.push_back(read_plot(r, s, e));
    }
    if (const toml::node* t = doc.get("table")) s.table = read_table(r, s, *t);
    if (const toml::node* h = doc.get("history")) {
        const toml::table& t = r.table(*h, "[history]");
        r.only(t, {"xref"}, "[history]");
        if (!s.general_history()) throw r.error(*h, "[history] belongs to a history of [[step]] entries");
        s.history_xref = r.optional_number(t, "xref");
    }
    for (const LoadStep& st : s.steps)
        if (st.kind == LoadStep::Kind::tangential && !s.friction.is_positive())
            throw ProfileError(st.where, "a [[tangential]] step needs friction > 0 in [material]");
        else if (st.tangential && !st.tangential->is_zero() && !s.friction.is_positive())
            throw ProfileError(st.where, "a tangential force needs friction > 0 in [material]");
    return s;
}

}  // namespace punchline
