// `punchline export --to cpp|python`: the closed forms as a self-contained C++ header or a Python
// module (NumPy, scipy.special for 2F1). Both are printed by the shared expression printer, each
// with its dialect; the C++ header carries the same kernel functions as the run-time kernels and
// the runtime's own text (runtime/*.hpp), so it evaluates exactly what `--backend compiled` does.
#include <algorithm>
#include <regex>
#include <sstream>

#include "embedded_runtime.hpp"
#include "expression_printer.hpp"
#include "kernel_generator.hpp"
#include "punchline/codegen.hpp"
#include "punchline/errors.hpp"
#include "punchline/exact_backend.hpp"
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

void check_exportable(Derivation& d) {
    if (d.profile().unknown)
        throw UsageError("export --to cpp|python: profiles with a 'solve' unknown are not exported as code yet "
                         "(--to json and --to latex give their closed forms)");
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
        else
            s << " (default " << short_number(values.count(q.name) ? values.at(q.name) : q.value) << ")\n";
    }
    if (p.params.empty()) s << lead << "(no parameters: P is not read)\n";
    return s.str();
}

std::vector<double> defaults(Derivation& d, const ValueMap& values) {
    std::vector<double> v;
    for (const ParamDecl& q : d.profile().params) v.push_back((values.count(q.name) ? values.at(q.name) : q.value).to_double());
    return v;
}

bool has(const std::vector<FieldKind>& f, FieldKind k) { return std::find(f.begin(), f.end(), k) != f.end(); }

}  // namespace

bool valid_code_namespace(const std::string& name) {
    static const std::regex id("[A-Za-z][A-Za-z0-9_]*");
    static const char* reserved[] = {"std", "detail", "punchline_runtime", "and", "or", "not", "xor",
                                     "int", "double", "namespace", "class", "struct", "inline", "const",
                                     "return", "if", "else", "for", "while", "do", "new", "delete", "this"};
    if (!std::regex_match(name, id) || name.find("__") != std::string::npos) return false;
    return std::none_of(std::begin(reserved), std::end(reserved), [&](const char* r) { return name == r; });
}

std::string export_cpp_header(Derivation& d, const ValueMap& values, const std::vector<FieldKind>& fields,
                              const std::string& ns) {
    check_exportable(d);
    if (!valid_code_namespace(ns)) throw UsageError("--namespace '" + ns + "' is not a plain C++ identifier");
    const bool f21 = uses_hyp2f1(d, fields);
    const std::vector<double> P = defaults(d, values);
    std::ostringstream o;
    o << "// Closed forms of the profile " << d.profile().file << ", exported by punchline (" << generator_version << ").\n"
      << "// Generated: do not edit. Standard C++17"
      << (f21 ? "; the 2F1 closed forms use Arb (FLINT): link with -lflint-arb -lflint (FLINT 3: -lflint)"
              : ", no other dependency")
      << ".\n//\n// Parameters: const double* P in the profile's declaration order\n"
      << parameter_comment(d, values, "//   ")
      << "// " << ns << "::default_parameters holds the defaults.\n//\n"
      << "// Functions (a: contact length; x and w in the punch frame, as `punchline eval` reports them):\n"
      << "//   frame_x0(P, a): left contact edge; the contact is frame_x0 < x < frame_x0 + a\n";
    if (has(fields, FieldKind::force)) o << "//   force(P, a): P(a)\n";
    if (has(fields, FieldKind::dforce)) o << "//   dforce(P, s): p'(s), the density of flat punches of width s\n";
    if (has(fields, FieldKind::edge_left)) o << "//   edge_left(P, a), edge_right(P, a): K0(a), Ka(a)\n";
    if (has(fields, FieldKind::pressure)) o << "//   pressure(P, a, x): p(a, x) inside the contact, 0 outside (edges: see the edge factors)\n";
    if (has(fields, FieldKind::potential)) o << "//   potential(P, a, w): phi(a, w), complex w off the contact segment\n";
    if (has(fields, FieldKind::dpotential)) o << "//   dpotential(P, a, w): phi'(a, w)\n";
    o << "#ifndef PUNCHLINE_EXPORT_" << ns << "\n#define PUNCHLINE_EXPORT_" << ns << "\n\n"
      << "#include <array>\n#include <complex>\n\n"
      << embedded::cauchy_double_text << "\n";
    if (f21) o << embedded::hyp2f1_arb_text << "\n";
    o << "namespace " << ns << " {\nnamespace detail {\n\n" << cpp_runtime_wrappers(f21);
    o << "\n" << kernel_functions(d, fields, "inline") << "}  // namespace detail\n\n";
    o << "inline constexpr std::array<double, " << P.size() << "> default_parameters = {";
    for (size_t i = 0; i < P.size(); ++i) o << (i ? ", " : "") << codegen::double_literal(P[i]);
    o << "};\n\n"
      << "inline double frame_x0(const double* P, double a) { return detail::pl_frame_x0(P, a); }\n";
    if (has(fields, FieldKind::force)) o << "inline double force(const double* P, double a) { return detail::pl_force(P, a); }\n";
    if (has(fields, FieldKind::dforce)) o << "inline double dforce(const double* P, double s) { return detail::pl_dforce(P, s); }\n";
    if (has(fields, FieldKind::edge_left))
        o << "inline double edge_left(const double* P, double a) { return detail::pl_edge_left(P, a); }\n";
    if (has(fields, FieldKind::edge_right))
        o << "inline double edge_right(const double* P, double a) { return detail::pl_edge_right(P, a); }\n";
    if (has(fields, FieldKind::pressure))
        o << "inline double pressure(const double* P, double a, double x) {\n"
          << "    const double xi = x - detail::pl_frame_x0(P, a);\n"
          << "    return xi > 0 && xi < a ? detail::pl_pressure(P, a, xi) : 0.0;\n}\n";
    for (const FieldKind k : {FieldKind::potential, FieldKind::dpotential})
        if (has(fields, k))
            o << "inline std::complex<double> " << field_name(k) << "(const double* P, double a, std::complex<double> w) {\n"
              << "    double out[2];\n"
              << "    detail::pl_" << field_name(k) << "(P, a, w.real() - detail::pl_frame_x0(P, a), w.imag(), out);\n"
              << "    return {out[0], out[1]};\n}\n";
    o << "\n}  // namespace " << ns << "\n\n#endif  // PUNCHLINE_EXPORT_" << ns << "\n";
    return o.str();
}

std::string export_python_module(Derivation& d, const ValueMap& values, const std::vector<FieldKind>& fields) {
    check_exportable(d);
    const std::vector<double> P = defaults(d, values);
    const auto names = kernel_symbol_names(d);
    std::ostringstream o;
    o << "\"\"\"Closed forms of the profile " << d.profile().file << ", exported by punchline (" << generator_version
      << ").\n\nGenerated: do not edit. Needs NumPy and scipy (scipy.special.hyp2f1, gamma).\n\n"
      << "Parameters: the sequence P in the profile's declaration order\n"
      << parameter_comment(d, values, "    ")
      << "DEFAULT_PARAMETERS holds the defaults.\n\n"
      << "Functions (a, s: numbers or sequences; x, w: numbers or NumPy arrays in the punch frame):\n"
      << "    frame_x0(a, P): left contact edge; the contact is frame_x0 < x < frame_x0 + a\n"
      << "    force(a, P), dforce(s, P), edge_left(a, P), edge_right(a, P): real\n"
      << "    pressure(a, x, P): real, 0 outside the contact\n"
      << "    potential(a, w, P), dpotential(a, w, P): complex, w off the contact segment\n"
      << "(each where exported).\n\"\"\"\n"
      << embedded::cauchy_numpy_text << "\n\n"
      << "DEFAULT_PARAMETERS = (";
    for (size_t i = 0; i < P.size(); ++i) o << codegen::double_literal(P[i]) << (P.size() == 1 || i + 1 < P.size() ? ", " : "");
    o << ")\n\n\n"
      << "def _each(a, f):\n"
      << "    # a contact length (or width) is a number inside the closed forms: loop over a sequence\n"
      << "    if np.ndim(a) == 0:\n"
      << "        return f(float(a))\n"
      << "    return np.array([f(float(v)) for v in np.ravel(a)]).reshape(np.shape(a))\n\n\n";
    auto body = [&](const GatedSum& terms, const std::string& setup) {
        const codegen::PrintedSum s = codegen::print_gated_sum(terms, names, codegen::python_dialect());
        std::ostringstream b;
        b << "    with np.errstate(all=\"ignore\"):\n";
        for (size_t i = 0; i < d.profile().params.size(); ++i)
            if (codegen::uses_identifier(s, "P" + std::to_string(i))) b << "        P" << i << " = complex(P[" << i << "])\n";
        b << setup << s.statements << "        acc = 0j\n";
        for (const auto& [g, v] : s.terms) b << "        acc = acc + np.where(np.real(" << g << ") > 0, " << v << ", 0)\n";
        return b.str();
    };
    o << "def _frame_x0(a, P):\n" << body({{1, d.profile().frame_x0}}, "        A_ = complex(a)\n")
      << "    return float(np.real(acc))\n\n\n"
      << "def frame_x0(a, P=DEFAULT_PARAMETERS):\n    return _each(a, lambda v: _frame_x0(v, P))\n\n\n";
    for (const FieldKind k : fields) {
        const std::string n = field_name(k);
        switch (k) {
            case FieldKind::force:
            case FieldKind::edge_left:
            case FieldKind::edge_right:
            case FieldKind::dforce: {
                const bool s = k == FieldKind::dforce;
                o << "def _" << n << "(" << (s ? "s" : "a") << ", P):\n"
                  << body(d.field(k), s ? "        S_ = complex(s)\n" : "        A_ = complex(a)\n")
                  << "    return float(np.real(acc))\n\n\n"
                  << "def " << n << "(" << (s ? "s" : "a") << ", P=DEFAULT_PARAMETERS):\n"
                  << "    return _each(" << (s ? "s" : "a") << ", lambda v: _" << n << "(v, P))\n\n\n";
                break;
            }
            case FieldKind::pressure:
                o << "def pressure(a, x, P=DEFAULT_PARAMETERS):\n"
                  << "    xi = np.asarray(x, dtype=float) - _frame_x0(a, P)\n"
                  << "    inside = (xi > 0) & (xi < a)\n"
                  << body(d.field(k), "        A_ = complex(a)\n        X_ = np.where(inside, xi, a / 2) + 0j\n")
                  << "    return np.where(inside, np.real(acc) + np.zeros(np.shape(xi)), 0.0)\n\n\n";
                break;
            case FieldKind::potential:
            case FieldKind::dpotential:
                o << "def " << n << "(a, w, P=DEFAULT_PARAMETERS):\n"
                  << body(d.field(k), "        A_ = complex(a)\n        W_ = np.asarray(w, dtype=complex) - _frame_x0(a, P)\n")
                  << "    return acc + np.zeros(np.shape(w))\n\n\n";
                break;
            default: throw std::invalid_argument(std::string("export: no code for the field ") + n);
        }
    }
    std::string text = o.str();
    while (text.size() > 1 && text[text.size() - 2] == '\n') text.pop_back();  // one newline at the end
    return text;
}

}  // namespace punchline
