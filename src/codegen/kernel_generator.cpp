// GiNaC expression -> C++ (std::complex<double>) with common-subexpression elimination.
// GiNaC's own csrc printers have no CSE and no complex branches; this printer maps each node kind
// explicitly and names every repeated subexpression once.
#include <cstdio>
#include <vector>
#include <map>
#include <sstream>
#include <stdexcept>

#include "punchline/codegen.hpp"
#include "punchline/special.hpp"

namespace punchline {

using namespace GiNaC;

namespace {

bool leaf(const ex& e) { return is_a<numeric>(e) || is_a<symbol>(e) || is_a<constant>(e); }

std::string literal(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    std::string s = buf;
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
}

class Emitter {
public:
    Emitter(std::ostringstream& body, std::map<ex, std::string, ex_is_less> names) : body_(body), names_(std::move(names)) {}

    void count(const ex& e) {
        if (leaf(e)) return;
        if (++uses_[e] > 1) return;
        for (size_t i = 0; i < e.nops(); ++i) count(e.op(i));
    }

    std::string operator()(const ex& e) {
        if (auto it = names_.find(e); it != names_.end()) return it->second;
        if (is_a<numeric>(e)) return number(ex_to<numeric>(e));
        if (is_a<constant>(e)) {
            if (e.is_equal(Pi)) return "cplx(3.14159265358979323846)";
            throw std::invalid_argument("codegen: no C++ form for the constant " + str(e));
        }
        if (is_a<symbol>(e)) throw std::invalid_argument("codegen: unbound symbol " + str(e));
        const std::string code = node(e);
        if (uses_[e] < 2) return "(" + code + ")";
        const std::string name = "t" + std::to_string(temps_++);
        body_ << "    const cplx " << name << " = " << code << ";\n";
        names_[e] = name;
        return name;
    }

private:
    static std::string str(const ex& e) {
        std::ostringstream os;
        os << e;
        return os.str();
    }

    std::string number(const numeric& n) {
        if (n.is_real()) return "cplx(" + literal(n.to_double()) + ")";
        return "cplx(" + literal(n.real().to_double()) + ", " + literal(n.imag().to_double()) + ")";
    }

    std::string array(const ex& l) {
        std::vector<std::string> items;  // first: their temporaries go before the array
        for (size_t i = 0; i < l.nops(); ++i) items.push_back((*this)(l.op(i)));
        const std::string name = "q" + std::to_string(temps_++);
        body_ << "    const double " << name << "[] = {";
        for (size_t i = 0; i < items.size(); ++i) body_ << (i ? ", " : "") << "std::real(" << items[i] << ")";
        body_ << "};\n";
        return name + ", " + std::to_string(l.nops());
    }

    std::string node(const ex& e) {
        if (is_a<add>(e) || is_a<mul>(e)) {
            std::string s;
            for (size_t i = 0; i < e.nops(); ++i) s += (i ? (is_a<add>(e) ? " + " : " * ") : "") + (*this)(e.op(i));
            return s;
        }
        if (is_a<power>(e)) return power_of(e.op(0), e.op(1));
        if (is_a<function>(e)) return call(e);
        throw std::invalid_argument("codegen: no C++ form for " + str(e));
    }

    std::string power_of(const ex& base, const ex& expo) {
        const std::string b = (*this)(base);
        if (is_a<numeric>(expo)) {
            const numeric n = ex_to<numeric>(expo);
            if (n.is_integer()) {
                const long k = n.to_long();
                return k > 0 ? "ipow(" + b + ", " + std::to_string(k) + ")" : "1.0 / ipow(" + b + ", " + std::to_string(-k) + ")";
            }
            if (n.is_rational() && n.denom() == 2) {  // half-integer: principal square root, then a power
                const long k = n.numer().to_long();
                const std::string r = "std::sqrt(" + b + ")";
                return k > 0 ? "ipow(" + r + ", " + std::to_string(k) + ")" : "1.0 / ipow(" + r + ", " + std::to_string(-k) + ")";
            }
        }
        return "std::pow(" + b + ", " + (*this)(expo) + ")";
    }

    std::string call(const ex& e) {
        const std::string f = ex_to<function>(e).get_name();
        auto arg = [&](size_t i) { return (*this)(e.op(i)); };
        static const std::map<std::string, std::string> elementary = {
            {"acos", "std::acos"}, {"asin", "std::asin"}, {"atan", "std::atan"}, {"atanh", "std::atanh"},
            {"log", "std::log"},   {"exp", "std::exp"},   {"sin", "std::sin"},   {"cos", "std::cos"},
            {"tan", "std::tan"},   {"sinh", "std::sinh"}, {"cosh", "std::cosh"}, {"tanh", "std::tanh"},
            {"asinh", "std::asinh"}, {"acosh", "std::acosh"}};
        if (auto it = elementary.find(f); it != elementary.end()) return it->second + "(" + arg(0) + ")";
        if (f == "abs") return "cplx(std::abs(" + arg(0) + "))";
        if (f == "tgamma") return "cplx(std::tgamma(std::real(" + arg(0) + ")))";
        if (f == "hyp2f1") return "rt_hyp2f1(" + arg(0) + ", " + arg(1) + ", " + arg(2) + ", " + arg(3) + ")";
        if (f == "cauchy" || f == "dcauchy" || f == "cauchy_pv") {
            const std::string q = array(e.op(0));
            return "rt_" + f + "(" + q + ", std::real(" + arg(1) + "), std::real(" + arg(2) + "), " + arg(3) + ")";
        }
        throw std::invalid_argument("codegen: no C++ form for the function " + f);
    }

    std::ostringstream& body_;
    std::map<ex, std::string, ex_is_less> names_;
    std::map<ex, int, ex_is_less> uses_;
    int temps_ = 0;
};

const char* prelude = R"(// Generated by punchline: do not edit. Identifiers come from the generator.
#include <cmath>
#include <complex>
using cplx = std::complex<double>;
extern "C" {
void pl_rt_cauchy(const double*, int, double, double, double, double, double*);
void pl_rt_dcauchy(const double*, int, double, double, double, double, double*);
double pl_rt_cauchy_pv(const double*, int, double, double, double);
void pl_rt_hyp2f1(double, double, double, double, double, double, double, double, double*);
}
static inline cplx ipow(cplx b, long k) { cplx r = 1.0; for (; k > 0; --k) r *= b; return r; }
static inline cplx rt_cauchy(const double* q, int n, double b, double a, cplx z) {
    double o[2]; pl_rt_cauchy(q, n, b, a, z.real(), z.imag(), o); return {o[0], o[1]};
}
static inline cplx rt_dcauchy(const double* q, int n, double b, double a, cplx z) {
    double o[2]; pl_rt_dcauchy(q, n, b, a, z.real(), z.imag(), o); return {o[0], o[1]};
}
static inline cplx rt_cauchy_pv(const double* q, int n, double b, double a, cplx x) {
    return cplx(pl_rt_cauchy_pv(q, n, b, a, x.real()));
}
static inline cplx rt_hyp2f1(cplx a, cplx b, cplx c, cplx z) {
    double o[2]; pl_rt_hyp2f1(a.real(), a.imag(), b.real(), b.imag(), c.real(), c.imag(), z.real(), z.imag(), o);
    return {o[0], o[1]};
}
)";

}  // namespace

std::string generate_kernels(Derivation& d, const std::vector<FieldKind>& fields) {
    std::ostringstream out;
    out << prelude;
    std::map<ex, std::string, ex_is_less> base;
    const Profile& p = d.profile();
    for (size_t i = 0; i < p.params.size(); ++i) base[p.params[i].symbol] = "P" + std::to_string(i);
    base[d.a()] = "A_";
    base[d.s] = "S_";
    base[d.x] = "X_";
    base[d.w] = "W_";
    auto function = [&](const std::string& signature, const std::string& setup, const GatedSum& terms,
                        const std::string& result) {
        std::ostringstream body;
        Emitter em(body, base);
        for (const GatedTerm& t : terms) {
            em.count(t.gate);
            em.count(t.value);
        }
        // every temporary at function scope (terms share them), then the gated sum
        std::vector<std::pair<std::string, std::string>> gv;
        for (const GatedTerm& t : terms) {
            const std::string g = em(t.gate);
            gv.emplace_back(g, em(t.value));
        }
        body << "    cplx acc = 0.0;\n";
        for (const auto& [g, v] : gv) body << "    if (std::real(" << g << ") > 0) acc += " << v << ";\n";
        out << "extern \"C\" " << signature << " {\n";
        for (size_t i = 0; i < p.params.size(); ++i) out << "    const cplx P" << i << " = P[" << i << "];\n";
        out << setup << body.str() << result << "}\n\n";
    };
    GatedSum frame = {{1, p.frame_x0}};
    function("double pl_frame_x0(const double* P, double a)", "    const cplx A_ = a;\n", frame, "    return acc.real();\n");
    for (const FieldKind k : fields) {
        switch (k) {
            case FieldKind::force:
                function("double pl_force(const double* P, double a)", "    const cplx A_ = a;\n", d.field(k),
                         "    return acc.real();\n");
                break;
            case FieldKind::dforce:
                function("double pl_dforce(const double* P, double s)", "    const cplx S_ = s;\n", d.field(k),
                         "    return acc.real();\n");
                break;
            case FieldKind::edge_left:
            case FieldKind::edge_right:
                function(std::string("double pl_") + field_name(k) + "(const double* P, double a)",
                         "    const cplx A_ = a;\n", d.field(k), "    return acc.real();\n");
                break;
            case FieldKind::pressure:
                function("double pl_pressure(const double* P, double a, double x)",
                         "    const cplx A_ = a;\n    const cplx X_ = x;\n", d.field(k), "    return acc.real();\n");
                break;
            case FieldKind::potential:
            case FieldKind::dpotential:
                function(std::string("void pl_") + field_name(k) + "(const double* P, double a, double wr, double wi, double* out)",
                         "    const cplx A_ = a;\n    const cplx W_(wr, wi);\n", d.field(k),
                         "    out[0] = acc.real();\n    out[1] = acc.imag();\n");
                break;
            default: throw std::invalid_argument(std::string("codegen: no kernel for the field ") + field_name(k));
        }
    }
    return out.str();
}

}  // namespace punchline
