// `punchline export --to cpp|python`: the closed forms as a self-contained C++ header or a Python
// module (NumPy, scipy.special for 2F1). Both are printed by the shared expression printer, each
// with its dialect; the C++ header carries the same kernel functions as the run-time kernels and
// the runtime's own text (runtime/*.hpp), so it evaluates exactly what `--backend compiled` does.
#include <algorithm>
#include <functional>
#include <regex>
#include <sstream>

#include "embedded_runtime.hpp"
#include "expression_printer.hpp"
#include "kernel_generator.hpp"
#include "punchline/codegen.hpp"
#include "punchline/errors.hpp"
#include "punchline/exact_backend.hpp"
#include "punchline/fields.hpp"
#include "punchline/number_format.hpp"

namespace punchline {

using namespace GiNaC;

namespace {

bool uses_hyp2f1(const ex& e) {
    if (is_a<function>(e) && ex_to<function>(e).get_name() == "hyp2f1") return true;
    for (size_t i = 0; i < e.nops(); ++i)
        if (uses_hyp2f1(e.op(i))) return true;
    return false;
}

bool uses_hyp2f1(Derivation& d, const std::vector<FieldKind>& fields) {
    for (const FieldKind k : fields)
        for (const GatedTerm& t : d.field(k))
            if (uses_hyp2f1(t.gate) || uses_hyp2f1(t.value)) return true;
    return false;
}

// The parameter table, as comment lines with `lead` before each: P[i] = name, default or fixed value.
std::string parameter_comment(Derivation& d, const ValueMap& values, const std::string& lead) {
    std::ostringstream s;
    const Profile& p = d.profile();
    for (size_t i = 0; i < p.params.size(); ++i) {
        const ParamDecl& q = p.params[i];
        s << lead << "P[" << i << "] = " << q.name;
        if (auto f = d.fixed_parameters().find(q.name); f != d.fixed_parameters().end())
            s << ": fixed at " << f->second << " in these closed forms (the entry is not read)\n";
        else s << " (default " << short_number(values.count(q.name) ? values.at(q.name) : q.value) << ")\n";
    }
    if (p.params.empty()) s << lead << "(no parameters: P is not read)\n";
    return s.str();
}

std::vector<double> defaults(Derivation& d, const ValueMap& values) {
    std::vector<double> v;
    for (const ParamDecl& q : d.profile().params)
        v.push_back((values.count(q.name) ? values.at(q.name) : q.value).to_double());
    return v;
}

bool has(const std::vector<FieldKind>& f, FieldKind k) { return std::find(f.begin(), f.end(), k) != f.end(); }

// The frame slope when the export takes the growth routes where the closed forms cancel (near
// smooth edges, a short growth), as the compiled back end does: the punch keeps its shape, x0 is
// linear in a, and an exported field uses them.
std::optional<ex> growth_slope(Derivation& d, const std::vector<FieldKind>& fields) {
    const bool used = has(fields, FieldKind::pressure) || has(fields, FieldKind::potential) ||
                      has(fields, FieldKind::dpotential) || has(fields, FieldKind::force);
    return used ? d.growth_frame_slope() : std::nullopt;
}

// The arguments of the runtime's make_growth after the frame slope, as one language spells them:
// per term of p'(s), `emit` prints kernels of its switch-on root and rise (named prefix + root/rise
// + k) where its gate is linear in s, and the gate list holds `pair` of their names, else `none`;
// returned with the three edge flags, {gate list, flags}.
std::pair<std::string, std::string> growth_arguments(
    Derivation& d, const std::string& prefix, const std::function<void(const std::string&, const ex&)>& emit,
    const std::function<std::string(const std::string&, const std::string&)>& pair, const std::string& none,
    const char* yes, const char* no) {
    std::string gates;
    int k = 0;
    for (const auto& line : d.dforce_switch_on()) {
        std::string item = none;
        if (line) {
            const std::string r = prefix + "root" + std::to_string(k), q = prefix + "rise" + std::to_string(k);
            emit(r, line->root);
            emit(q, line->rise);
            item = pair(r, q);
            ++k;
        }
        gates += (gates.empty() ? "" : ", ") + item;
    }
    const Profile& p = d.profile();
    auto flag = [&](bool b) { return std::string(b ? yes : no); };
    return {gates, flag(p.left == Edge::square && p.right == Edge::square) + ", " + flag(p.left == Edge::smooth) +
                       ", " + flag(p.right == Edge::smooth)};
}

// Per term of p'(s), which p'(start + sigma) density serves a growth that starts at its gate's
// root (index into Derivation::dforce_from_start, -1: none).
std::vector<int> start_densities_of_terms(Derivation& d) {
    const auto& from_start = d.dforce_from_start();
    return from_start ? from_start->start_of_term : std::vector<int>(d.field(FieldKind::dforce).size(), -1);
}

// The mechanics an export carries (runtime/mechanics_double.hpp and its NumPy port): each where
// the closed forms it reads (fields.cpp's list; the gap comes with the displacements) are exported.
struct Mechanics {
    bool traction = false, tforce = false, displacements = false;
    bool any() const { return traction || tforce || displacements; }
};
Mechanics exported_mechanics(const std::vector<FieldKind>& fields) {
    auto carried = [&](const char* field) {
        for (const FieldKind k : find_field(field)->closed_forms)
            if (k != FieldKind::gap && !has(fields, k)) return false;
        return true;
    };
    return {carried("traction"), carried("tforce"), carried("uz") && carried("ux")};
}

// The documentation of unknown() in an exported header or module, each line after `lead`.
std::string unknown_doc(Derivation& d, const std::string& call, const std::string& lead, const std::string& error) {
    return lead + call + ": the 'solve' unknown " + d.profile().unknown->name +
           " at contact length a, the root of K_left = K_right in its\n" + lead +
           "  interval; every function solves it at its a (" + error + " where there is no root).\n" + lead +
           "  Accuracy: these are the closed forms in double. Within 5% of the contact length where the\n" + lead +
           "  interval opens they cancel like ((a - start)/a)^-2, and their potentials do within 1e-2 a\n" + lead +
           "  of a smooth edge; `punchline eval` evaluates those cases exactly.\n";
}

// The kernels the header's mechanics read besides the fields' own, into its detail namespace: the
// compliance A, and the local positions where the pressure may have kinks (pl_kink<k>).
std::string cpp_mechanics_kernels(Derivation& d, const Mechanics& m) {
    std::string out;
    if (!m.displacements) return out;
    out += scalar_kernel(d, "pl_compliance", d.A(), "inline");
    const std::vector<ex> kinks = d.pressure_kinks();
    for (size_t k = 0; k < kinks.size(); ++k)
        out += scalar_kernel(d, "pl_kink" + std::to_string(k), kinks[k], "inline");
    return out;
}

// The header's mechanics (runtime/mechanics_double.hpp): the exported fields as its templates read
// them (detail::Mechanics, as the compiled back end's MechanicsFields), then traction, tforce, uz and
// ux. `Q` is the kernels' inputs after `inputs` (a 'solve' profile's unknown solved at a).
std::string cpp_mechanics(Derivation& d, const Mechanics& m, const std::string& ns, bool growth) {
    if (!m.any()) return "";
    const bool solve = d.profile().unknown.has_value();
    const std::string inputs = solve ? "        const auto q = inputs(P, a);\n" : "", Q = solve ? "q.data()" : "P";
    std::ostringstream o;
    o << "\nnamespace detail {\n"
      << "// the exported fields at the parameters P as runtime/mechanics_double.hpp reads them\n"
      << "struct Mechanics {\n    const double* P;\n";
    if (growth)
        o << "    punchline_runtime::Growth g;\n"
          << "    explicit Mechanics(const double* p) : P(p), g(detail::growth(p)) {}\n";
    else o << "    explicit Mechanics(const double* p) : P(p) {}\n";
    o << "    double frame_x0(double a) const { return ::" << ns << "::frame_x0(P, a); }\n"
      << "    bool has_contact(double len) const { return detail::has_contact(P, len); }\n"
      << "    const punchline_runtime::Growth* growth() const { return " << (growth ? "&g" : "nullptr") << "; }\n"
      << (growth ? "    double density(double sigma) const { return GrowthDensity(P, g)(sigma); }\n"
                 : "    double density(double) const { return 0.0; }\n");
    if (growth)
        o << "    void density(const double* sigma, double* out, std::size_t n) const {\n"
          << "        GrowthDensity(P, g)(sigma, out, n);\n    }\n";
    if (m.tforce) o << "    double force(double a) const { return ::" << ns << "::force(P, a); }\n";
    if (m.traction)
        o << "    void pressure_line(double a, const double* x, double* out, std::size_t n) const {\n"
          << "        ::" << ns << "::pressure(P, a, x, out, n);\n    }\n"
          << (m.displacements
                  ? "    void pressure_nodes(double a, const double* x, double* out, std::size_t n) const {\n"
                    "        pressure_at_nodes(P, a, x, out, n);\n    }\n"
                  : "")
          << "    std::pair<double, double> edge_factors(double a) const {\n"
          << inputs << "        return {pl_edge_left(" << Q << ", a), pl_edge_right(" << Q << ", a)};\n    }\n";
    if (m.displacements) {
        const Profile& p = d.profile();
        o << "    void potentials(double a, const std::complex<double>* w, std::complex<double>* phi,\n"
          << "                    std::size_t n) const {\n"
          << "        ::" << ns << "::potentials(P, a, w, phi, nullptr, n);\n    }\n"
          << "    void potential_nodes(double a, const std::complex<double>* w, std::complex<double>* phi,\n"
          << "                         std::size_t n) const {\n"
          << "        potentials_at_nodes(P, a, w, phi, nullptr, n);\n    }\n"
          << "    void gap_line(double a, const double* xi, double* out, std::size_t n) const {\n"
          << inputs << "        for (std::size_t i = 0; i < n; ++i) out[i] = pl_gap(" << Q << ", a, xi[i]);\n    }\n"
          << "    std::vector<double> pressure_kinks(double a) const {\n";
        const size_t kinks = d.pressure_kinks().size();
        if (kinks == 0) o << "        (void)a;\n        return {};\n    }\n";
        else {
            o << inputs << "        std::vector<double> k;\n        for (const double v : {";
            for (size_t k = 0; k < kinks; ++k) o << (k ? ", " : "") << "pl_kink" << k << "(" << Q << ", a)";
            o << "})\n            if (v > 0 && v < a) k.push_back(v);\n        return k;\n    }\n";
        }
        o << "    double compliance() const { return pl_compliance(P, 0); }\n"
          << "    bool left_square() const { return " << (p.left == Edge::square ? "true" : "false") << "; }\n"
          << "    bool right_square() const { return " << (p.right == Edge::square ? "true" : "false") << "; }\n";
    }
    o << "};\n}  // namespace detail\n\n";
    const std::string F = "    detail::Mechanics F(P);\n";
    if (m.traction)
        o << "inline void traction(const double* P, double a, double astar, double f, const double* x, double* out,\n"
          << "                     std::size_t n) {\n"
          << F << "    punchline_runtime::traction_line(F, a, astar, f, x, out, n);\n}\n"
          << "inline double traction(const double* P, double a, double astar, double f, double x) {\n"
          << "    double q;\n    traction(P, a, astar, f, &x, &q, 1);\n    return q;\n}\n"
          << "inline void traction(const double* P, const Memory& m, const double* x, double* out, std::size_t n) {\n"
          << F << "    punchline_runtime::traction_line(F, m, x, out, n);\n}\n"
          << "inline double traction(const double* P, const Memory& m, double x) {\n"
          << "    double q;\n    traction(P, m, &x, &q, 1);\n    return q;\n}\n";
    if (m.tforce)
        o << "inline double tforce(const double* P, double a, double astar, double f) {\n"
          << F << "    return punchline_runtime::tforce(F, a, astar, f);\n}\n"
          << "inline double tforce(const double* P, const Memory& m) {\n"
          << F << "    return punchline_runtime::tforce(F, m);\n}\n";
    if (m.displacements)
        for (const char* u : {"uz", "ux"})
            o << "inline void " << u << "(const double* P, double a, double astar, double f, double beta,\n"
              << "               const double* x, std::size_t n, double xref, double* out) {\n"
              << F << "    punchline_runtime::surface_displacements(F, a, astar, f, beta, "
              << (u[1] == 'x' ? "true" : "false") << ", x, n, xref, out);\n}\n"
              << "inline double " << u << "(const double* P, double a, double astar, double f, double beta, double x,\n"
              << "                 double xref) {\n"
              << "    double v;\n    " << u << "(P, a, astar, f, beta, &x, 1, xref, &v);\n    return v;\n}\n"
              << "inline void " << u << "(const double* P, double a, const Memory& m, double beta, const double* x,\n"
              << "               std::size_t n, double xref, double* out) {\n"
              << F << "    punchline_runtime::surface_displacements(F, a, m, beta, " << (u[1] == 'x' ? "true" : "false")
              << ", x, n, xref, out);\n}\n"
              << "inline double " << u << "(const double* P, double a, const Memory& m, double beta, double x, "
              << "double xref) {\n"
              << "    double v;\n    " << u << "(P, a, m, beta, &x, 1, xref, &v);\n    return v;\n}\n";
    return o.str();
}

// The module's mechanics (runtime/mechanics_numpy.py): the closed forms they read that the module
// does not carry as fields (edge factors, the gap, the compliance, where the pressure kinks), its
// fields at P as _RtFields, then traction, tforce, uz and ux. `scalar` prints a real function of a
// contact length, `body` the statements accumulating a gated sum (export_python_module's).
using PyScalar = std::function<void(const std::string&, const GatedSum&, const std::string&)>;
using PyBody = std::function<std::string(const GatedSum&, const std::string&)>;
void python_mechanics(std::ostream& o, Derivation& d, const std::vector<FieldKind>& fields, const Mechanics& m,
                      bool growth, const PyScalar& scalar, const PyBody& body) {
    const Profile& p = d.profile();
    auto at = [&](const std::string& a) { return p.unknown ? "_inputs(" + a + ", P)" : std::string("P"); };
    if (m.displacements) {
        for (const FieldKind k : {FieldKind::edge_left, FieldKind::edge_right})
            if (!has(fields, k)) scalar(std::string("_") + field_name(k), d.field(k), "a");
        o << "def _gap(a, X, P):\n"
          << body(d.field(FieldKind::gap), "        A_ = complex(a)\n        X_ = np.asarray(X, dtype=complex)\n")
          << "    return np.real(acc) + np.zeros(np.shape(X_))\n\n\n";
        scalar("_compliance", {{1, d.A()}}, "a");
        const std::vector<ex> kinks = d.pressure_kinks();
        std::string calls;
        for (size_t k = 0; k < kinks.size(); ++k) {
            scalar("_kink" + std::to_string(k), {{1, kinks[k]}}, "a");
            calls += "_kink" + std::to_string(k) + "(a, P), ";
        }
        o << "def _kinks(a, P):\n    return [k for k in (" << calls << ") if 0 < k < a]\n\n\n";
    }
    o << "def _fields(P):\n    # the fields the mechanics read (runtime/mechanics_numpy.py), at the parameters P\n"
      << (growth ? "    g = _growth(P)\n" : "") << "    return _RtFields(\n"
      << "        frame_x0=lambda a: _frame_x0(a, " << at("a") << "),\n"
      << "        has_contact=lambda length: _has_contact(length, P),\n"
      << "        growth=" << (growth ? "g" : "None") << ",\n"
      << "        density=" << (growth ? "lambda sigma: _growth_density(sigma, P, g)" : "None");
    if (m.tforce) o << ",\n        force=lambda a: force(a, P)";
    if (m.traction) o << ",\n        pressure=lambda a, x: pressure(a, x, P)";
    if (m.displacements)
        o << ",\n        edges=lambda a: (_edge_left(a, " << at("a") << "), _edge_right(a, " << at("a") << ")),\n"
          << "        potential=lambda a, w: potential(a, w, P),\n"
          << "        potential_nodes=lambda a, w: " << (growth ? "_potential_nodes(a, w, P)" : "potential(a, w, P)")
          << ",\n"
          << "        gap=lambda a, xi: _gap(a, xi, " << at("a") << "),\n"
          << "        kinks=lambda a: _kinks(a, " << at("a") << "),\n"
          << "        compliance=_compliance(0.0, P),\n"
          << "        left_square=" << (p.left == Edge::square ? "True" : "False")
          << ", right_square=" << (p.right == Edge::square ? "True" : "False");
    o << ")\n\n\n";
    if (m.traction)
        o << "def traction(a, astar, f, x, P=DEFAULT_PARAMETERS):\n"
          << "    return _rt_traction(_fields(P), float(a), float(astar), float(f), x)\n\n\n"
          << "def traction_memory(memory, x, P=DEFAULT_PARAMETERS):\n"
          << "    return _rt_traction_memory(_fields(P), memory, x)\n\n\n";
    if (m.tforce)
        o << "def tforce(a, astar, f, P=DEFAULT_PARAMETERS):\n    F = _fields(P)\n"
          << "    return _each(astar, lambda v: _rt_tforce(F, float(a), v, float(f)))\n\n\n"
          << "def tforce_memory(memory, P=DEFAULT_PARAMETERS):\n"
          << "    return _rt_tforce_memory(_fields(P), memory)\n\n\n";
    if (m.displacements)
        for (const char* u : {"uz", "ux"})
            o << "def " << u << "(a, astar, f, beta, x, xref, P=DEFAULT_PARAMETERS):\n"
              << "    return _rt_surface_displacements(_fields(P), float(a), float(astar), float(f), float(beta), "
              << (u[1] == 'x' ? "True" : "False") << ", x,\n                                     float(xref))\n\n\n"
              << "def " << u << "_memory(a, memory, beta, x, xref, P=DEFAULT_PARAMETERS):\n"
              << "    return _rt_surface_displacements_memory(_fields(P), float(a), memory, float(beta), "
              << (u[1] == 'x' ? "True" : "False") << ",\n"
              << "                                            x, float(xref))\n\n\n";
}

// A Python tuple literal of the items (one item: "(x, )")
std::string python_tuple(const std::vector<std::string>& items) {
    std::string t = "(";
    for (size_t i = 0; i < items.size(); ++i) t += items[i] + (items.size() == 1 || i + 1 < items.size() ? ", " : "");
    return t + ")";
}

// The NumPy module's parameters by name: every public function taking P also takes P as a dict
// ({"R": 40}) and keywords (R=40) besides the sequence in declaration order. A keyword that is one
// of the function's own arguments (a, x, nu, ...) is that argument: such a parameter goes in P.
void python_parameters_by_name(std::ostream& o, Derivation& d) {
    std::vector<std::string> names;
    for (const ParamDecl& p : d.profile().params) names.push_back("\"" + p.name + "\"");
    o << "PARAMETER_NAMES = " << python_tuple(names) << "\n\n\n"
      << "def _parameters(P, named):\n"
      << "    # P: a sequence in declaration order or a dict by name; named: keyword overrides\n"
      << "    given = dict(P) if isinstance(P, dict) else {}\n"
      << "    given.update(named)\n"
      << "    unknown = sorted(set(given) - set(PARAMETER_NAMES))\n"
      << "    if unknown:\n"
      << "        raise ValueError(\"unknown parameter %s (the profile's: %s)\" % (\", \".join(unknown),\n"
      << "                         \", \".join(PARAMETER_NAMES) or \"none\"))\n"
      << "    base = DEFAULT_PARAMETERS if isinstance(P, dict) else P\n"
      << "    if len(base) != len(PARAMETER_NAMES):\n"
      << "        raise ValueError(\"P has %d values: the profile has %d parameters (%s)\" % (len(base),\n"
      << "                         len(PARAMETER_NAMES), \", \".join(PARAMETER_NAMES)))\n"
      << "    return tuple(float(given.get(n, v)) for n, v in zip(PARAMETER_NAMES, base))\n\n\n"
      << "def _by_name(f):\n"
      << "    signature = _inspect.signature(f)\n\n"
      << "    @_functools.wraps(f)\n"
      << "    def call(*args, **kw):\n"
      << "        named = {k: kw.pop(k) for k in list(kw) if k not in signature.parameters}\n"
      << "        bound = signature.bind(*args, **kw)\n"
      << "        bound.apply_defaults()\n"
      << "        bound.arguments[\"P\"] = _parameters(bound.arguments[\"P\"], named)\n"
      << "        return f(*bound.args, **bound.kwargs)\n"
      << "    return call\n";
}

// every public function with P=DEFAULT_PARAMETERS decorated with _by_name: one rule, applied once
std::string by_name_decorated(const std::string& text) {
    std::string out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("def ", 0) == 0 && line.size() > 4 && line[4] != '_' &&
            line.find("P=DEFAULT_PARAMETERS") != std::string::npos)
            out += "@_by_name\n";
        out += line + "\n";
    }
    return out;
}

}  // namespace

bool valid_code_namespace(const std::string& name) {
    static const std::regex id("[A-Za-z][A-Za-z0-9_]*");
    static const char* reserved[] = {"std",       "detail", "punchline_runtime",
                                     "and",       "or",     "not",
                                     "xor",       "int",    "double",
                                     "namespace", "class",  "struct",
                                     "inline",    "const",  "return",
                                     "if",        "else",   "for",
                                     "while",     "do",     "new",
                                     "delete",    "this"};
    if (!std::regex_match(name, id) || name.find("__") != std::string::npos) return false;
    return std::none_of(std::begin(reserved), std::end(reserved), [&](const char* r) { return name == r; });
}

std::string export_cpp_header(Derivation& d, const ValueMap& values, const std::vector<FieldKind>& fields,
                              const std::string& ns) {
    if (!valid_code_namespace(ns)) throw UsageError("--namespace '" + ns + "' is not a plain C++ identifier");
    const bool solve = d.profile().unknown.has_value();
    const bool f21 = uses_hyp2f1(d, fields);
    const std::vector<double> P = defaults(d, values);
    std::ostringstream o;
    o << "// Closed forms of the profile " << d.profile().file << ", exported by punchline (" << generator_version
      << ").\n"
      << "// Generated: do not edit. Standard C++17"
      << (f21 ? "; the 2F1 closed forms use Arb (FLINT): link with -lflint-arb -lflint (FLINT 3: -lflint)"
              : ", no other dependency")
      << ".\n//\n// Parameters: const double* P in the profile's declaration order\n"
      << parameter_comment(d, values, "//   ") << "// " << ns << "::default_parameters holds the defaults.\n//\n"
      << "// Functions (a: contact length; x and w in the punch frame, as `punchline eval` reports them):\n"
      << "//   frame_x0(P, a): left contact edge; the contact is frame_x0 < x < frame_x0 + a\n";
    if (solve) o << unknown_doc(d, "unknown(P, a)", "//   ", "std::domain_error");
    if (has(fields, FieldKind::force)) o << "//   force(P, a): P(a)\n";
    if (has(fields, FieldKind::dforce)) o << "//   dforce(P, s): p'(s), the density of flat punches of width s\n";
    if (has(fields, FieldKind::edge_left)) o << "//   edge_left(P, a), edge_right(P, a): K0(a), Ka(a)\n";
    if (has(fields, FieldKind::pressure))
        o << "//   pressure(P, a, x): p(a, x) inside the contact, 0 outside (edges: see the edge factors)\n"
          << "//   pressure(P, a, x, out, n): the same at n points, in SIMD blocks\n";
    const bool value = has(fields, FieldKind::potential), derivative = has(fields, FieldKind::dpotential);
    if (value) o << "//   potential(P, a, w): phi(a, w), complex w off the contact segment\n";
    if (derivative) o << "//   dpotential(P, a, w): phi'(a, w)\n";
    if (value || derivative)
        o << "//   potential(P, a, w, out, n), ...: the same at n points, in SIMD blocks; potentials(P, a, w, phi,\n"
          << "//     dphi, n) both at once (null: not wanted; a potential not exported must be null)\n";
    const bool stresses = value && derivative;
    if (stresses)
        o << "//   stress(P, a, astar, f, x, z, nu, plane_strain, out): sigma_x, sigma_z, tau_xz, von Mises at\n"
          << "//     x + i z (z < 0) into out[0..3], after tangential loading to stick length astar with friction f\n"
          << "//     (f = 0: normal load only); stress(P, a, astar, f, x, z, n, nu, plane_strain, out) at n points\n"
          << "//   stress(P, a, m, x, z, nu, plane_strain, out), stress(P, a, m, x, z, n, ...): the same after any\n"
          << "//     load history, its state of friction the Memory m (below)\n";
    const Mechanics mech = exported_mechanics(fields);
    if (mech.traction)
        o << "//   traction(P, a, astar, f, x): q(x) = f (p(a, x) - p(astar, x)), the generalized Coulomb law\n"
          << "//     (astar <= 0: no stick zone); traction(P, a, astar, f, x, out, n) at n points\n"
          << "//   traction(P, m, x), traction(P, m, x, out, n): q = sum_k g_k (p(w_k+1, x) - p(w_k, x)) under the\n"
          << "//     Memory m of any load history: Memory{widths, coefficients, pieces}, pieces + 1 widths\n";
    if (mech.tforce)
        o << "//   tforce(P, a, astar, f): Q = f (P(a) - P(astar)); tforce(P, m): Q = sum_k g_k (P(w_k+1) - P(w_k))\n";
    if (mech.displacements)
        o << "//   uz(P, a, astar, f, beta, x, xref), ux(...): surface displacements at x relative to xref after\n"
          << "//     tangential loading (f = 0: normal load only; beta: Dundurs' coupling of the pair);\n"
          << "//     uz(P, a, astar, f, beta, x, n, xref, out) at n points\n"
          << "//     uz(P, a, m, beta, x, xref), uz(P, a, m, beta, x, n, xref, out), ux(...): under a Memory m\n";
    o << "#ifndef PUNCHLINE_EXPORT_" << ns << "\n#define PUNCHLINE_EXPORT_" << ns << "\n\n"
      << "#include <array>\n#include <complex>\n"
      << (solve ? "#include <stdexcept>\n#include <string>\n" : "")
      << (mech.any() ? "#include <utility>\n#include <vector>\n" : "") << "\n"
      << embedded::simd_double_text << "\n"
      << embedded::cauchy_double_text << "\n";
    if (d.integrated_term()) o << embedded::slope_double_text << "\n";  // a formula term's integrals
    if (f21) o << embedded::hyp2f1_arb_text << "\n";
    if (solve) o << embedded::limit_root_text << "\n";
    const std::optional<ex> slope = growth_slope(d, fields);
    const bool growth = slope.has_value();
    std::vector<FieldKind> kernels = fields;  // the growth routes need p'(s) among the kernels
    // the routes (runtime/routes_double.hpp) refer to the growth route's types
    const bool routes = has(fields, FieldKind::pressure) || value || derivative;
    if (growth || routes || mech.any())
        o << embedded::gauss_legendre_text << "\n" << embedded::growth_double_text << "\n";
    if (stresses || mech.any()) o << embedded::coulomb_text << "\n";
    if (stresses) o << embedded::stresses_text << "\n";
    if (routes) o << embedded::routes_double_text << "\n";
    if (mech.any()) o << embedded::mechanics_double_text << "\n";
    if (growth && !has(kernels, FieldKind::dforce)) kernels.push_back(FieldKind::dforce);
    // the mechanics' own closed forms: the edge factors (Coulomb's law at square edges, the
    // displacements' singular parts) and the gap (the displacements inside the contact)
    for (const FieldKind k : {FieldKind::edge_left, FieldKind::edge_right, FieldKind::gap})
        if ((k == FieldKind::gap ? mech.displacements : mech.traction) && !has(kernels, k)) kernels.push_back(k);
    o << "namespace " << ns << " {\n";
    if (stresses || mech.any())
        o << "// A load history's state of friction (runtime/coulomb.hpp): widths w_0 < ... < w_n and coefficients\n"
          << "// g_0 .. g_n-1, the flat punches of widths in (w_k, w_k+1] carrying g_k; the arrays are not owned.\n"
          << "using Memory = punchline_runtime::Memory<double>;\n\n";
    o << "namespace detail {\n\n" << cpp_runtime_wrappers(f21);
    o << "\n" << kernel_functions(d, kernels, "inline");
    std::vector<FieldKind> blocks;
    for (const FieldKind k : {FieldKind::pressure, FieldKind::potential, FieldKind::dpotential})
        if (has(fields, k)) blocks.push_back(k);
    if (growth) blocks.push_back(FieldKind::dforce);  // the growth routes' densities, a rule's nodes at once
    o << block_functions(d, blocks, "inline") << cpp_mechanics_kernels(d, mech);
    if (growth) {
        // the route's data at the parameters P: frame slope, where each term of p'(s) switches on
        o << scalar_kernel(d, "pl_growth_beta", *slope, "inline");
        const auto [gates, flags] = growth_arguments(
            d, "pl_growth_", [&](const std::string& name, const ex& e) { o << scalar_kernel(d, name, e, "inline"); },
            [](const std::string& r, const std::string& q) { return "{" + r + "(P, 0), " + q + "(P, 0)}"; },
            "{NAN, NAN}", "true", "false");
        o << "inline punchline_runtime::Growth growth(const double* P) {\n"
          << "    return punchline_runtime::make_growth(pl_growth_beta(P, 0), {" << gates << "}, " << flags
          << ");\n}\n\n"
          << "// the growth routes' density p'(origin + sigma), at one offset or at a quadrature rule's nodes in\n"
          << "// one call (block kernels: runtime/growth_double.hpp): in sigma itself from the width where the\n"
          << "// growth starts (that of the term whose gate opens first)\n"
          << "struct GrowthDensity {\n    const double* P;\n    const punchline_runtime::Growth* g;\n"
          << "    double (*from_start)(const double*, double) = nullptr;\n"
          << "    punchline_runtime::DensityBlock from_start_block = nullptr;\n"
          << "    GrowthDensity(const double* p, const punchline_runtime::Growth& growth) : P(p), g(&growth) {\n"
          << "        switch (g->has_start ? g->start_term : -1) {\n";
        const std::vector<int> of_term = start_densities_of_terms(d);
        for (size_t k = 0; k < of_term.size(); ++k)
            if (of_term[k] >= 0)
                o << "            case " << k << ": from_start = &"
                  << kernel_name(Kernel::dforce_from_start, size_t(of_term[k])) << ", from_start_block = &"
                  << kernel_name(Kernel::dforce_from_start_block, size_t(of_term[k])) << "; break;\n";
        o << "            default: break;\n        }\n    }\n"
          << "    double operator()(double sigma) const {\n"
          << "        return from_start ? from_start(P, sigma) : pl_dforce(P, g->origin() + sigma);\n    }\n"
          << "    void operator()(const double* sigma, double* out, std::size_t n) const {\n"
          << "        punchline_runtime::block_densities(from_start_block, &pl_dforce_block, P, g->origin(), *this,\n"
          << "                                           sigma, out, n);\n"
          << "    }\n};\n\n";
    }
    const size_t n = P.size();
    if (solve) {
        const std::string N = std::to_string(n), N1 = std::to_string(n + 1);
        o << "// The closed forms' inputs at contact length a: the parameters, then the unknown "
          << d.profile().unknown->name << " solved at a.\n"
          << "inline std::array<double, " << N1 << "> inputs(const double* P, double a) {\n"
          << "    std::array<double, " << N1 << "> q{};\n"
          << (n ? "    for (int i = 0; i < " + N + "; ++i) q[i] = P[i];\n" : "    (void)P;\n")
          << "    const double lo = pl_solve_lo(q.data(), a), hi = pl_solve_hi(q.data(), a);\n"
          << "    const auto r = punchline_runtime::limit_root(\n"
          << "        [&](double u) { q[" << N << "] = u; return pl_residual(q.data(), a); }, lo, hi);\n"
          << "    if (r.status == punchline_runtime::RootStatus::empty_interval)\n"
          << "        throw std::domain_error(\"empty solve interval for the unknown at a = \" + std::to_string(a));\n"
          << "    if (r.status == punchline_runtime::RootStatus::no_sign_change)\n"
          << "        throw std::domain_error(\"no root of the limit condition K_left = K_right at a = \" + "
             "std::to_string(a));\n"
          << "    q[" << N << "] = r.u;\n    return q;\n}\n\n";
    }
    o << "}  // namespace detail\n\n";
    o << "inline constexpr std::array<double, " << n << "> default_parameters = {";
    for (size_t i = 0; i < n; ++i) o << (i ? ", " : "") << codegen::double_literal(P[i]);
    o << "};\n\n";
    // a function's body: the kernels' inputs at contact length `a` (for a 'solve' profile the
    // unknown solved there), then `body` with $Q for them
    auto define = [&](const std::string& signature, const std::string& a, std::string body) {
        for (size_t at; (at = body.find("$Q")) != std::string::npos;) body.replace(at, 2, solve ? "q.data()" : "P");
        o << "inline " << signature << " {\n"
          << (solve ? "    const auto q = detail::inputs(P, " + a + ");\n" : "") << body << "}\n";
    };
    // a line field's function and, where the marches read it, the same at a quadrature's nodes
    // (detail::NAME_at_nodes); body(nodes) opens with line_head(...)
    auto define_with_nodes = [&](const std::string& name, const std::string& arguments,
                                 const std::function<std::string(bool)>& body) {
        define("void " + name + arguments, "a", body(false));
        if (!mech.displacements) return;
        o << "namespace detail {\n";
        define("void " + name + "_at_nodes" + arguments, "a", body(true));
        o << "}  // namespace detail\n";
    };
    auto line_head = [&](const std::string& record, bool nodes) {
        return "    punchline_runtime::" + record + " line;\n    line.a = a;\n" +
               "    line.x0 = detail::pl_frame_x0($Q, a);\n" + (nodes ? "    line.nodes = true;\n" : "") +
               (growth ? "    const punchline_runtime::Growth g = detail::growth(P);\n    line.growth = &g;\n" : "");
    };
    define("double frame_x0(const double* P, double a)", "a", "    return detail::pl_frame_x0($Q, a);\n");
    if (solve) o << "inline double unknown(const double* P, double a) { return detail::inputs(P, a)[" << n << "]; }\n";
    const std::string density = "detail::GrowthDensity(P, g)";
    if (has(fields, FieldKind::force))
        define("double force(const double* P, double a)", "a",
               growth ? "    const punchline_runtime::Growth g = detail::growth(P);\n"
                        "    // a short growth: the closed form cancels as (a - b)/a, P = int p'(s) ds\n"
                        "    if (g.short_growth(a)) return punchline_runtime::force_by_growth(" +
                            density +
                            ", g, a);\n"
                            "    return detail::pl_force(P, a);\n"
                      : "    return detail::pl_force($Q, a);\n");
    if (has(fields, FieldKind::dforce))
        define("double dforce(const double* P, double s)", "s",
               solve ? "    // the implicit derivative through the unknown: du/da = -R_a / R_u\n"
                       "    return detail::pl_dforce($Q, s) -\n"
                       "           detail::pl_force_du($Q, s) * detail::pl_residual_da($Q, s) / "
                       "detail::pl_residual_du($Q, s);\n"
                     : "    return detail::pl_dforce($Q, s);\n");
    if (has(fields, FieldKind::edge_left))
        define("double edge_left(const double* P, double a)", "a", "    return detail::pl_edge_left($Q, a);\n");
    if (has(fields, FieldKind::edge_right))
        define("double edge_right(const double* P, double a)", "a", "    return detail::pl_edge_right($Q, a);\n");
    if (has(fields, FieldKind::pressure)) {
        // the routes are the compiled back end's (runtime/routes_double.hpp), with 0 at the edges
        define_with_nodes("pressure", "(const double* P, double a, const double* x, double* out, std::size_t n)",
                          [&](bool nodes) {
                              return line_head("PressureLine", nodes) +
                                     "    const auto block = [&](const double* xi, double* v, std::size_t m) {\n"
                                     "        detail::pl_pressure_block($Q, a, xi, v, long(m));\n    };\n"
                                     "    const auto point = [&](double xi) { return detail::pl_pressure($Q, a, xi); "
                                     "};\n"
                                     "    const auto edge = [](double, double) { return std::optional<double>(0.0); "
                                     "};\n"
                                     "    punchline_runtime::pressure_line(line, block, point, edge, " +
                                     (growth ? density : std::string("[](double) { return 0.0; }")) + ", x, out, n);\n";
                          });
        o << "inline double pressure(const double* P, double a, double x) {\n"
          << "    double p;\n    pressure(P, a, &x, &p, 1);\n    return p;\n}\n";
    }
    if (value || derivative) {
        // the routes are the compiled back end's (runtime/routes_double.hpp), without its exact fallback
        std::string kernels = "    k.inputs = $Q;\n    k.frame = &detail::pl_frame_x0;\n";
        if (stresses) kernels += "    k.both = &detail::pl_potentials_block;\n";
        if (value) kernels += "    k.value = &detail::pl_potential_block, k.value_point = &detail::pl_potential;\n";
        if (derivative)
            kernels +=
                "    k.derivative = &detail::pl_dpotential_block;\n"
                "    k.derivative_point = &detail::pl_dpotential;\n";
        define_with_nodes(
            "potentials",
            "(const double* P, double a, const std::complex<double>* w,\n"
            "    std::complex<double>* phi, std::complex<double>* dphi, std::size_t n)",
            [&](bool nodes) {
                return line_head("PotentialLine", nodes) + "    punchline_runtime::PotentialKernels k;\n" + kernels +
                       "    const auto special = [](std::complex<double>, bool) {\n"
                       "        return std::optional<std::complex<double>>();\n    };\n"
                       "    punchline_runtime::potentials_line(line, k, special, " +
                       (growth ? density : std::string("[](double) { return 0.0; }")) + ", w, phi, dphi, n);\n";
            });
        for (const FieldKind f : {FieldKind::potential, FieldKind::dpotential}) {
            if (!has(fields, f)) continue;
            const std::string name = field_name(f), out = f == FieldKind::potential ? "out, nullptr" : "nullptr, out";
            o << "inline void " << name << "(const double* P, double a, const std::complex<double>* w, "
              << "std::complex<double>* out, std::size_t n) {\n    potentials(P, a, w, " << out << ", n);\n}\n"
              << "inline std::complex<double> " << name << "(const double* P, double a, std::complex<double> w) {\n"
              << "    std::complex<double> v;\n    " << name << "(P, a, &w, &v, 1);\n    return v;\n}\n";
        }
    }
    if (stresses || mech.any()) {
        // a stick zone of length astar carries load where such a contact exists (for a 'solve'
        // profile: where the unknown's interval is not empty), as CompiledBackend::has_contact
        o << "\nnamespace detail {\ninline bool has_contact(const double* P, double len) {\n"
          << "    if (!(len > 0)) return false;\n";
        if (solve)
            o << "    std::array<double, " << n + 1 << "> q{};\n"
              << (n ? "    for (int i = 0; i < " + std::to_string(n) + "; ++i) q[i] = P[i];\n" : "")
              << "    return pl_solve_lo(q.data(), len) < pl_solve_hi(q.data(), len);\n}\n}  // namespace detail\n\n";
        else o << "    (void)P;\n    return true;\n}\n}  // namespace detail\n\n";
    }
    if (stresses)
        o << "inline void stress(const double* P, double a, double astar, double f, const double* x, const double* z,\n"
          << "                   std::size_t n, double nu, bool plane_strain, double* out) {\n"
          << "    const auto both = [&](double len, const std::complex<double>* w, std::complex<double>* phi,\n"
          << "                          std::complex<double>* dphi, std::size_t m) {\n"
          << "        potentials(P, len, w, phi, dphi, m);\n    };\n"
          << "    const bool stick = f != 0 && detail::has_contact(P, astar);\n"
          << "    punchline_runtime::stress_line(both, a, astar, f, stick, x, z, n, nu, plane_strain, out);\n}\n"
          << "inline void stress(const double* P, double a, double astar, double f, double x, double z, double nu,\n"
          << "                   bool plane_strain, double* out) {\n"
          << "    stress(P, a, astar, f, &x, &z, 1, nu, plane_strain, out);\n}\n"
          << "inline void stress(const double* P, double a, const Memory& m, const double* x, const double* z,\n"
          << "                   std::size_t n, double nu, bool plane_strain, double* out) {\n"
          << "    const auto both = [&](double len, const std::complex<double>* w, std::complex<double>* phi,\n"
          << "                          std::complex<double>* dphi, std::size_t k) {\n"
          << "        potentials(P, len, w, phi, dphi, k);\n    };\n"
          << "    const auto contact = [&](double len) { return len == a || detail::has_contact(P, len); };\n"
          << "    punchline_runtime::stress_line(both, contact, a, m, x, z, n, nu, plane_strain, out);\n}\n"
          << "inline void stress(const double* P, double a, const Memory& m, double x, double z, double nu,\n"
          << "                   bool plane_strain, double* out) {\n"
          << "    stress(P, a, m, &x, &z, 1, nu, plane_strain, out);\n}\n";
    o << cpp_mechanics(d, mech, ns, growth);
    o << "\n}  // namespace " << ns << "\n\n#endif  // PUNCHLINE_EXPORT_" << ns << "\n";
    return o.str();
}

std::string export_python_module(Derivation& d, const ValueMap& values, const std::vector<FieldKind>& fields) {
    const bool solve = d.profile().unknown.has_value();
    const std::vector<double> P = defaults(d, values);
    const auto names = kernel_symbol_names(d);
    std::ostringstream o;
    o << "\"\"\"Closed forms of the profile " << d.profile().file << ", exported by punchline (" << generator_version
      << ").\n\nGenerated: do not edit. Needs NumPy and scipy (scipy.special.hyp2f1, gamma).\n\n"
      << "Parameters: the sequence P in the profile's declaration order\n"
      << parameter_comment(d, values, "    ") << "DEFAULT_PARAMETERS holds the defaults, PARAMETER_NAMES the names.\n"
      << "P may also be a dict by name (missing ones take their defaults), and each function takes\n"
      << "parameters as keywords: pressure(a, x, R=40). A keyword that is the function's own argument\n"
      << "(nu of stress) is that argument.\n\n"
      << "Functions (a, s: numbers or sequences; x, w: numbers or NumPy arrays in the punch frame):\n"
      << "    frame_x0(a, P): left contact edge; the contact is frame_x0 < x < frame_x0 + a\n";
    if (solve) o << unknown_doc(d, "unknown(a, P)", "    ", "ValueError");
    o << "    force(a, P), dforce(s, P), edge_left(a, P), edge_right(a, P): real\n"
      << "    pressure(a, x, P): real, 0 outside the contact\n"
      << "    potential(a, w, P), dpotential(a, w, P): complex, w off the contact segment\n"
      << "    stress(a, astar, f, x, z, nu, plane_strain, P): sigma_x, sigma_z, tau_xz, von Mises at x + i z\n"
      << "        (z < 0) along a last axis of 4, after tangential loading to stick length astar with\n"
      << "        friction f (f = 0: normal load only); with both potentials\n"
      << "    traction(a, astar, f, x, P): f (p(a, x) - p(astar, x)), the generalized Coulomb law; with the pressure\n"
      << "    tforce(a, astar, f, P): f (P(a) - P(astar)); with the force\n"
      << "    uz(a, astar, f, beta, x, xref, P), ux(...): surface displacements relative to xref after tangential\n"
      << "        loading (beta: Dundurs' coupling of the pair); with the pressure and the potential\n"
      << "    stress_memory(a, memory, x, z, nu, plane_strain, P), traction_memory(memory, x, P),\n"
      << "    tforce_memory(memory, P), uz_memory(a, memory, beta, x, xref, P), ux_memory(...): the same after\n"
      << "        any load history, its state of friction `memory` a dict of 'widths' w_0 < ... < w_n and\n"
      << "        'coefficients' g_0 .. g_n-1 (the flat punches of widths in (w_k, w_k+1] carry g_k, as\n"
      << "        punchline's History.memory and a scene's manifest give it) or a pair (widths, coefficients)\n"
      << "(each where exported).\n\"\"\"\n"
      << "import functools as _functools\nimport inspect as _inspect\n\n"
      << embedded::cauchy_numpy_text << "\n";
    const bool stresses = has(fields, FieldKind::potential) && has(fields, FieldKind::dpotential);
    const Mechanics mech = exported_mechanics(fields);
    if (stresses || mech.any()) o << embedded::coulomb_numpy_text << "\n";
    if (stresses) o << embedded::stresses_numpy_text << "\n";
    if (solve) o << embedded::limit_root_py_text << "\n";
    const std::optional<ex> slope = growth_slope(d, fields);
    const bool growth = slope.has_value();
    if (growth || mech.any()) o << embedded::growth_numpy_text << "\n";
    if (mech.any()) o << embedded::mechanics_numpy_text << "\n";
    o << "\n_CHUNK = 65536  # points per pass over an array: a chunk's arrays stay in the cache\n"
      << "DEFAULT_PARAMETERS = ";
    std::vector<std::string> literals;
    for (const double v : P) literals.push_back(codegen::double_literal(v));
    o << python_tuple(literals) << "\n";
    python_parameters_by_name(o, d);
    o << "\n\n"
      << "def _each(a, f):\n"
      << "    # a contact length (or width) is a number inside the closed forms: loop over a sequence\n"
      << "    if np.ndim(a) == 0:\n"
      << "        return f(float(a))\n"
      << "    return np.array([f(float(v)) for v in np.ravel(a)]).reshape(np.shape(a))\n\n\n";
    const size_t inputs = d.profile().params.size() + (solve ? 1 : 0);  // P0.., then the unknown
    // the terms printed as NumPy statements accumulating `acc`: complex arithmetic, or (real) float
    // arithmetic with python_real_dialect, "" where the terms have no real form
    auto printed = [&](const GatedSum& terms, const std::string& setup, bool real) -> std::string {
        const codegen::Dialect& dialect = real ? codegen::python_real_dialect() : codegen::python_dialect();
        codegen::PrintedSum s;
        try {
            // the points' arrays (a function of one width also names it S_: then nothing varies)
            s = codegen::print_gated_sum(terms, names, dialect, {"X_", "W_", "S_", "G_"});
        } catch (const std::invalid_argument&) {
            if (!real) throw;
            return "";
        }
        std::ostringstream b;
        b << "    with np.errstate(all=\"ignore\"):\n";
        for (size_t i = 0; i < inputs; ++i)
            if (codegen::uses_identifier(s, "P" + std::to_string(i)))
                b << "        P" << i << " = " << (real ? "float" : "complex") << "(P[" << i << "])\n";
        b << setup << s.setup << s.statements << "        acc = " << (real ? "0.0" : "0j") << "\n";
        // a gate free of the point is one number: its term is added or not, without a masked pass
        for (const auto& [g, v] : s.terms)
            b << "        on = " << dialect.real(g) << " > 0\n        if np.all(on):\n            acc = acc + " << v
              << "\n        elif np.any(on):\n            acc = acc + np.where(on, " << v << ", 0)\n";
        return b.str();
    };
    auto body = [&](const GatedSum& terms, const std::string& setup) { return printed(terms, setup, false); };
    auto real_body = [&](const GatedSum& terms, const std::string& setup) { return printed(terms, setup, true); };
    // a real function of a contact length (or width, `var` = s), of the closed forms' inputs P
    auto scalar = [&](const std::string& name, const GatedSum& terms, const std::string& var) {
        o << "def " << name << "(" << var << ", P):\n"
          << body(terms, var == "s" ? "        S_ = complex(s)\n" : "        A_ = complex(" + var + ")\n")
          << "    return float(np.real(acc))\n\n\n";
    };
    // the closed forms' inputs at contact length `a`: the parameters, and for a 'solve' profile
    // the unknown solved there
    auto at = [&](const std::string& a) { return solve ? "_inputs(" + a + ", P)" : std::string("P"); };
    scalar("_frame_x0", {{1, d.profile().frame_x0}}, "a");
    if (solve) {
        const UnknownDecl& u = *d.profile().unknown;
        scalar("_residual", d.field(FieldKind::residual), "a");
        scalar("_solve_lo", {{1, u.lo}}, "a");
        scalar("_solve_hi", {{1, u.hi}}, "a");
        o << "def _inputs(a, P):\n"
          << "    # the parameters, then the unknown " << u.name << " at a: the root of K_left - K_right\n"
          << "    q = [float(v) for v in P] + [0.0]\n"
          << "    lo, hi = _solve_lo(a, q), _solve_hi(a, q)\n\n"
          << "    def residual(u):\n        q[-1] = u\n        return _residual(a, q)\n\n"
          << "    q[-1] = _rt_limit_root(residual, lo, hi, a)\n"
          << "    return tuple(q)\n\n\n"
          << "def unknown(a, P=DEFAULT_PARAMETERS):\n    return _each(a, lambda v: _inputs(v, P)[-1])\n\n\n";
    }
    o << "def frame_x0(a, P=DEFAULT_PARAMETERS):\n    return _each(a, lambda v: _frame_x0(v, " << at("v") << "))\n\n\n";
    if (growth) {
        // p'(s) over an array of widths, and the route's data at the parameters P: real arithmetic
        // where it prints in it, the complex printing where a real function left its domain
        auto real_first = [&](const std::string& name, const GatedSum& terms, const std::string& var,
                              const std::string& local) {
            const std::string real = real_body(terms, "        " + local + " = np.asarray(" + var + ", dtype=float)\n");
            o << "def " << name << "_complex(" << var << ", P):\n"
              << body(terms, "        " + local + " = np.asarray(" + var + ", dtype=complex)\n")
              << "    return np.real(acc) + np.zeros(np.shape(" << local << "))\n\n\n";
            if (real.empty()) {
                o << "def " << name << "(" << var << ", P):\n    return " << name << "_complex(" << var << ", P)\n\n\n";
                return;
            }
            o << "def " << name << "_real(" << var << ", P):\n"
              << real << "    return acc + np.zeros(np.shape(" << local << "))\n\n\n"
              << "def " << name << "(" << var << ", P):\n    return _rt_real_first(lambda v: " << name
              << "_real(v, P), lambda v: " << name << "_complex(v, P), " << var << ")\n\n\n";
        };
        real_first("_dforce_v", d.field(FieldKind::dforce), "s", "S_");
        // p'(start + sigma) in sigma itself per width where a term switches on, for the growth
        // integrals right at their start; the growth takes that of the term whose gate opens first
        if (const auto& from_start = d.dforce_from_start())
            for (size_t j = 0; j < from_start->densities.size(); ++j)
                real_first("_dforce_from_start" + std::to_string(j) + "_v", from_start->densities[j], "sigma", "G_");
        o << "_FROM_START = {";
        const std::vector<int> of_term = start_densities_of_terms(d);
        for (size_t k = 0, n = 0; k < of_term.size(); ++k)
            if (of_term[k] >= 0) o << (n++ ? ", " : "") << k << ": _dforce_from_start" << of_term[k] << "_v";
        o << "}\n\n\n"
          << "def _growth_density(sigma, P, g):\n    # p'(origin + sigma) for the growth routes\n"
          << "    from_start = _FROM_START.get(g.start_term) if g.start is not None else None\n"
          << "    if from_start is not None:\n        return from_start(sigma, P)\n"
          << "    return _dforce_v(g.origin() + sigma, P)\n\n\n";
        scalar("_growth_beta", {{1, *slope}}, "a");
        const auto [gates, flags] = growth_arguments(
            d, "_growth_",
            [&](const std::string& name, const ex& e) {
                scalar(name, {{1, e}}, "a");
            },
            [](const std::string& r, const std::string& q) { return "(" + r + "(0.0, P), " + q + "(0.0, P))"; },
            "(np.nan, np.nan)", "True", "False");
        o << "def _growth(P):\n    return _rt_make_growth(_growth_beta(0.0, P), [" << gates << "], " << flags
          << ")\n\n\n";
    }
    for (const FieldKind k : fields) {
        const std::string n = field_name(k);
        switch (k) {
            case FieldKind::force:
                scalar("_force", d.field(k), "a");
                if (growth)  // a short growth: the closed form cancels as (a - b)/a, P = int p'(s) ds
                    o << "def _force_growth(a, P):\n    g = _growth(P)\n"
                      << "    if g.short_growth(a):\n"
                      << "        return _rt_force_by_growth(lambda sigma: _growth_density(sigma, P, g), g, a)\n"
                      << "    return _force(a, P)\n\n\n"
                      << "def force(a, P=DEFAULT_PARAMETERS):\n    return _each(a, lambda v: _force_growth(v, "
                         "P))\n\n\n";
                else
                    o << "def force(a, P=DEFAULT_PARAMETERS):\n"
                      << "    return _each(a, lambda v: _force(v, " << at("v") << "))\n\n\n";
                break;
            case FieldKind::edge_left:
            case FieldKind::edge_right:
                scalar("_" + n, d.field(k), "a");
                o << "def " << n << "(a, P=DEFAULT_PARAMETERS):\n"
                  << "    return _each(a, lambda v: _" << n << "(v, " << at("v") << "))\n\n\n";
                break;
            case FieldKind::dforce:
                scalar("_dforce", d.field(k), "s");
                if (solve) {  // the implicit derivative through the unknown: du/da = -R_a / R_u
                    const symbol& u = d.profile().unknown->symbol;
                    scalar("_force_du", d.partial(FieldKind::force, u), "a");
                    scalar("_residual_da", d.partial(FieldKind::residual, d.a()), "a");
                    scalar("_residual_du", d.partial(FieldKind::residual, u), "a");
                    o << "def _dforce_total(s, P):\n"
                      << "    return _dforce(s, P) - _force_du(s, P) * _residual_da(s, P) / _residual_du(s, P)\n\n\n"
                      << "def dforce(s, P=DEFAULT_PARAMETERS):\n"
                      << "    return _each(s, lambda v: _dforce_total(v, _inputs(v, P)))\n\n\n";
                } else {
                    o << "def dforce(s, P=DEFAULT_PARAMETERS):\n    return _each(s, lambda v: _dforce(v, P))\n\n\n";
                }
                break;
            case FieldKind::pressure: {
                // real arithmetic where the closed form prints in it; the complex printing for the
                // points where a real function left its domain (NaN)
                const std::string real = real_body(d.field(k), "        A_ = float(a)\n");
                o << "def _pressure_complex(a, X, P):\n"
                  << body(d.field(k), "        A_ = complex(a)\n        X_ = X + 0j\n")
                  << "    return np.real(acc) + np.zeros(np.shape(X))\n\n\n";
                if (!real.empty())
                    o << "def _pressure_real(a, X_, P):\n" << real << "    return acc + np.zeros(np.shape(X_))\n\n\n";
                // a chunk of points at a time, whose arrays stay in cache; inside the contact the
                // closed form, near a smooth edge (or in a short growth) where it cancels the growth
                o << "def _pressure_chunk(a, x0, x, P" << (growth ? ", g" : "") << "):\n"
                  << "    xi = x - x0\n"
                  << "    inside = (xi > 0) & (xi < a)\n"
                  << "    every = np.all(inside)\n"
                  << "    X = xi if every else np.where(inside, xi, a / 2)\n";
                if (!real.empty())
                    o << "    v = _rt_real_first(lambda X: _pressure_real(a, X, P), "
                      << "lambda X: _pressure_complex(a, X, P), X)\n";
                else o << "    v = _pressure_complex(a, X, P)\n";
                o << "    p = v if every else np.where(inside, v, 0.0)\n";
                if (growth)
                    o << "    dl, dr = xi, (x0 + a) - x  # from punch-frame positions\n"
                      << "    at = g.pressure_growth_points(a, inside, dl, dr)\n"
                      << "    if at.size:\n"
                      << "        v = _rt_pressure_by_growth_many(lambda sigma: _growth_density(sigma, P, g), g, a, "
                      << "dl[at], dr[at])\n"
                      << "        p[at] = np.where(np.isnan(v), p[at], v)\n";
                o << "    return p\n\n\n"
                  << "def pressure(a, x, P=DEFAULT_PARAMETERS):\n"
                  << (solve ? "    P = _inputs(a, P)\n" : "") << "    xs = np.asarray(x, dtype=float)\n"
                  << "    flat, x0, out = np.ravel(xs), _frame_x0(a, P), np.empty(xs.size)\n"
                  << (growth ? "    g = _growth(P)\n" : "") << "    for lo in range(0, flat.size, _CHUNK):\n"
                  << "        out[lo:lo + _CHUNK] = _pressure_chunk(a, x0, flat[lo:lo + _CHUNK], P"
                  << (growth ? ", g" : "") << ")\n"
                  << "    return out.reshape(xs.shape)\n\n\n";
                break;
            }
            case FieldKind::potential:
            case FieldKind::dpotential: {
                const std::string closed = growth ? "_" + n + "_closed" : n;
                o << "def " << closed << "(a, w, P" << (growth ? "" : "=DEFAULT_PARAMETERS") << "):\n"
                  << (solve ? "    P = _inputs(a, P)\n" : "")
                  << body(d.field(k),
                          "        A_ = complex(a)\n        W_, far_ = _rt_far_scaled(np.asarray(w, "
                          "dtype=complex) - _frame_x0(a, P), a)\n")
                  << "    return acc * far_" << (k == FieldKind::dpotential ? " * far_" : "")
                  << " + np.zeros(np.shape(w))\n\n\n";
                if (growth)
                    o << "def " << n << "(a, w, P=DEFAULT_PARAMETERS):\n"
                      << "    v = np.array(" << closed << "(a, w, P), dtype=complex)\n"
                      << "    # near a smooth edge (or in a short growth) the closed form cancels: the growth instead\n"
                      << "    g, x0 = _growth(P), _frame_x0(a, P)\n"
                      << "    ws = np.asarray(w, dtype=complex) + np.zeros(np.shape(v))\n"
                      << "    redo = _rt_potential_growth_mask(g, a, x0, ws)\n"
                      << "    if np.any(redo):\n"
                      << "        flat = v.reshape(-1)\n"
                      << "        for i in np.flatnonzero(redo):\n"
                      << "            flat[i] = _rt_potential_by_growth(lambda sigma: _growth_density(sigma, P, g), "
                         "lambda a1, u: "
                      << closed << "(a1, u, P), g, a, x0,\n"
                      << "                                              ws.flat[i], "
                      << (k == FieldKind::dpotential ? "True" : "False") << ")\n"
                      << "        v = flat.reshape(np.shape(v))\n"
                      << "    return v if np.ndim(v) else v[()]\n\n\n";
                if (growth && k == FieldKind::potential)
                    o << "def _potential_nodes(a, w, P):\n"
                      << "    # at a quadrature's nodes (the displacement march): the closed form next to a\n"
                      << "    # smooth edge too, its cancellation integrating to rounding; a short growth, and\n"
                      << "    # any node where it is not finite, by the routes (PotentialLine::nodes)\n"
                      << "    if _growth(P).short_growth(a):\n        return potential(a, w, P)\n"
                      << "    ws = np.asarray(w, dtype=complex)\n"
                      << "    v = np.array(" << closed << "(a, ws, P), dtype=complex) + np.zeros(np.shape(ws))\n"
                      << "    bad = ~np.isfinite(v.imag)\n"
                      << "    if np.any(bad):\n        v[bad] = potential(a, ws[bad], P)\n"
                      << "    return v\n\n\n";
                break;
            }
            default:
                throw std::invalid_argument(std::string("export: no code for the field ") + n);
        }
    }
    if (stresses || mech.any())
        // a stick zone carries load where such a contact exists (a 'solve' profile: where the
        // unknown's interval is not empty), as CompiledBackend::has_contact
        o << "def _has_contact(length, P):\n    if not length > 0:\n        return False\n"
          << (solve ? "    q = tuple(P) + (0.0,)\n    return _solve_lo(length, q) < _solve_hi(length, q)\n\n\n"
                    : "    return True\n\n\n");
    if (stresses) {
        o << "def stress(a, astar, f, x, z, nu, plane_strain=True, P=DEFAULT_PARAMETERS):\n"
          << "    w = np.asarray(x, dtype=float) + 1j * np.asarray(z, dtype=float)\n"
          << "    stick = f != 0 and _has_contact(astar, P)\n"
          << "    phis, dphis = (potential(astar, w, P), dpotential(astar, w, P)) if stick else (0j, 0j)\n"
          << "    return _rt_stresses_at(w, potential(a, w, P), dpotential(a, w, P), phis, dphis, f, stick, nu,\n"
          << "                           plane_strain)\n\n\n"
          << "def stress_memory(a, memory, x, z, nu, plane_strain=True, P=DEFAULT_PARAMETERS):\n"
          << "    w = np.asarray(x, dtype=float) + 1j * np.asarray(z, dtype=float)\n"
          << "    return _rt_stresses_memory(w, float(a), memory, lambda s, v: potential(s, v, P),\n"
          << "                               lambda s, v: dpotential(s, v, P), lambda s: _has_contact(s, P), nu,\n"
          << "                               plane_strain)\n\n\n";
    }
    if (mech.any()) python_mechanics(o, d, fields, mech, growth, scalar, body);
    std::string text = by_name_decorated(o.str());
    while (text.size() > 1 && text[text.size() - 2] == '\n') text.pop_back();  // one newline at the end
    return text;
}

}  // namespace punchline
