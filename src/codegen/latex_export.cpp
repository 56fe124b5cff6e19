// LaTeX as a paper prints it (latex_export.hpp).
#include "latex_export.hpp"

#include "punchline/codegen.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace punchline {

using namespace GiNaC;

// print_latex with our printers for powers and numbers; everything else prints as print_latex.
// (Not in an anonymous namespace: GiNaC's registry needs its default constructor.)
class print_paper : public print_latex {
    GINAC_DECLARE_PRINT_CONTEXT(print_paper, print_latex)
public:
    explicit print_paper(std::ostream& os, unsigned options = 0) : print_latex(os, options) {}
};

GINAC_IMPLEMENT_PRINT_CONTEXT(print_paper, print_latex)
print_paper::print_paper() : print_latex(std::cout) {}

namespace {

std::string latex_in(const ex& e, unsigned level = 0) {
    std::ostringstream os;
    print_paper c(os);
    e.print(c, level);
    return os.str();
}

// GiNaC's own print_latex method of T, called with our context (so children print with ours).
template <class T>
void print_as_latex(const T& obj, const print_paper& c, unsigned level) {
    const auto& table = T::get_class_info_static().options.get_print_dispatch_table();
    const unsigned id = print_latex::get_class_info_static().options.get_id();
    if (id < table.size() && table[id].is_valid()) return table[id](obj, c, level);
    print_latex plain(c.s, c.options);
    obj.print(plain, level);
}

// base^(p/q) as base^{p/q}; a base that is not a symbol or a function in parentheses. GiNaC's own
// printer handles the rest (integer powers, square roots, the reciprocals inside fractions).
void print_power(const power& p, const print_paper& c, unsigned level) {
    const ex& e = p.op(1);
    if (!is_a<numeric>(e) || !ex_to<numeric>(e).is_rational() || ex_to<numeric>(e).is_integer() ||
        ex_to<numeric>(e) == numeric(1, 2)) {
        print_as_latex(p, c, level);
        return;
    }
    const numeric r = ex_to<numeric>(e);
    const ex& b = p.op(0);
    const bool plain = is_a<symbol>(b) || is_a<function>(b) || (is_a<numeric>(b) && ex_to<numeric>(b).is_pos_integer());
    if (level >= p.precedence()) c.s << "{";
    c.s << (plain ? latex_in(b, p.precedence()) : "\\left(" + latex_in(b) + "\\right)") << "^{" << r.numer() << "/"
        << r.denom() << "}";
    if (level >= p.precedence()) c.s << "}";
}

// An imaginary rational as \frac{p i}{q} (GiNaC prints (\frac{p}{q} i) in parentheses).
void print_numeric(const numeric& n, const print_paper& c, unsigned level) {
    if (!n.real().is_zero() || n.imag().is_zero() || !n.imag().is_rational()) {
        print_as_latex(n, c, level);
        return;
    }
    const numeric im = n.imag();
    std::ostringstream numerator;
    numerator << abs(im.numer());
    const std::string i = abs(im.numer()) == 1 ? "i" : numerator.str() + " i";
    c.s << (im.is_negative() ? "-" : "");
    if (im.denom() == 1) c.s << i;
    else c.s << "\\frac{" << i << "}{" << im.denom() << "}";
}

const bool registered = [] {
    set_print_func<power, print_paper>(print_power);
    set_print_func<numeric, print_paper>(print_numeric);
    return true;
}();

// A summand with its sign, as add prints it.
std::string signed_term(const std::string& latex, bool first) {
    if (latex.empty() || latex[0] == '-' || first) return latex;
    return "+" + latex;
}

void pieces(const ex& e, double width, std::vector<std::string>& out, bool first);

// A product with long sums among its factors: the other factors, then each long sum's summands
// between \Big( and \Big), so that lines may break inside them.
bool product_pieces(const ex& e, double width, std::vector<std::string>& out, bool first) {
    if (!is_a<mul>(e)) return false;
    ex rest = 1;
    std::vector<ex> sums;
    for (size_t k = 0; k < e.nops(); ++k) {
        if (is_a<add>(e.op(k)) && latex_width(latex_in(e.op(k))) > width / 2) sums.push_back(e.op(k));
        else rest *= e.op(k);
    }
    if (sums.empty()) return false;
    std::string head = latex_in(rest, mul().precedence());
    if (rest.is_equal(-1)) head = "-";
    else if (rest.is_equal(1)) head = "";
    out.push_back(signed_term(head, first) + "\\Big(");
    for (size_t k = 0; k < sums.size(); ++k) {
        if (k) out.back() += "\\Big(";
        std::vector<std::string> inner;
        pieces(sums[k], width, inner, true);
        out.insert(out.end(), inner.begin(), inner.end());
        out.back() += "\\Big)";
    }
    return true;
}

void pieces(const ex& e, double width, std::vector<std::string>& out, bool first) {
    const std::string whole = latex_in(e);
    if (latex_width(whole) <= width) {
        out.push_back(signed_term(whole, first));
        return;
    }
    if (is_a<add>(e)) {
        for (size_t k = 0; k < e.nops(); ++k) pieces(e.op(k), width, out, first && k == 0);
        return;
    }
    if (!product_pieces(e, width, out, first)) out.push_back(signed_term(whole, first));
}

bool greek(const std::string& cmd) {
    static const std::vector<std::string> letters = {"alpha", "beta", "gamma", "delta",  "epsilon", "zeta", "eta",
                                                     "theta", "iota", "kappa", "lambda", "mu",      "nu",   "xi",
                                                     "pi",    "rho",  "sigma", "tau",    "upsilon", "phi",  "varphi",
                                                     "chi",   "psi",  "omega", "Gamma",  "Phi",     "Pi"};
    return cmd.size() <= 1 || std::find(letters.begin(), letters.end(), cmd) != letters.end();
}

// latex_width's reader: the width of text[i..] up to the closing brace of the group it is in.
double group_width(const std::string& t, size_t& i);

double argument_width(const std::string& t, size_t& i) {
    while (i < t.size() && t[i] == ' ') ++i;
    if (i < t.size() && t[i] == '{') return ++i, group_width(t, i);
    return i < t.size() ? (++i, 1.0) : 0.0;
}

double group_width(const std::string& t, size_t& i) {
    double w = 0;
    while (i < t.size()) {
        const char ch = t[i];
        if (ch == '}') return ++i, w;
        if (ch == '{') {
            ++i;
            w += group_width(t, i);
        } else if (ch == '^' || ch == '_') {
            ++i;
            w += 0.7 * argument_width(t, i);
        } else if (ch == '\\') {
            size_t j = i + 1;
            while (j < t.size() && std::isalpha(static_cast<unsigned char>(t[j]))) ++j;
            const std::string cmd = t.substr(i + 1, j - i - 1);
            i = j == i + 1 ? i + 2 : j;
            if (cmd == "frac") w += std::max(argument_width(t, i), argument_width(t, i)) + 0.5;
            else if (cmd == "left" || cmd == "right" || cmd == "Big" || cmd == "operatorname" || cmd == "mathcal" ||
                     cmd == "nonumber")
                continue;
            else if (cmd == "sqrt") w += 1.5;
            else w += greek(cmd) ? 1 : static_cast<double>(cmd.size());  // \pi: a glyph; \arccos: a word
        } else {
            ++i;
            if (ch != ' ') w += 1;
        }
    }
    return w;
}

const char* latex_title(FieldKind k) {
    switch (k) {
        case FieldKind::dforce:
            return "p'(s)";
        case FieldKind::force:
            return "P(a)";
        case FieldKind::pressure:
            return "p(a,x)";
        case FieldKind::edge_left:
            return "K_0(a)";
        case FieldKind::edge_right:
            return "K_a(a)";
        case FieldKind::potential:
            return "\\varphi(a,w)";
        case FieldKind::dpotential:
            return "\\varphi'(a,w)";
        default:
            return "?";
    }
}

// the estimated characters of a line of an align block on an article's page (latex_width)
constexpr double line_width = 44;

}  // namespace

std::string paper_latex(const ex& e) { return latex_in(e); }

std::vector<std::string> paper_latex_lines(const ex& e, double width) {
    std::vector<std::string> parts, lines;
    pieces(e, width, parts, true);
    for (const std::string& p : parts)  // as many pieces on a line as fit
        if (!lines.empty() && latex_width(lines.back() + p) <= width) lines.back() += " " + p;
        else lines.push_back(p);
    return lines;
}

double latex_width(const std::string& latex) {
    size_t i = 0;
    double w = 0;
    while (i < latex.size()) w += group_width(latex, i);  // a stray '}' ends a group: read on
    return w;
}

std::string export_latex(Derivation& d, const std::vector<FieldKind>& fields, bool standalone) {
    const Profile& p = d.profile();
    std::ostringstream out, x0;
    x0 << p.frame_x0;
    if (standalone)  // the first line names punchline in every export (output.hpp)
        out << "% LaTeX document generated by punchline from " << p.file << "\n"
            << "\\documentclass{article}\n\\usepackage{amsmath}\n\\allowdisplaybreaks\n"
            << "\\begin{document}\n";
    out << "% Closed forms derived by punchline from " << p.file << "\n"
        << "% Local frame 0 < x < a (x_punch = x + x_0, x_0 = " << x0.str() << ").\n"
        << "% \\mathcal{C}[q; b, a](z) = \\int_b^a \\sqrt{t/(a-t)}\\, q(t)/(t - z)\\, dt with q(t) = \\sum_k q_k "
           "t^k.\n"
        << "% A term marked [g > 0] contributes where g > 0.\n";
    for (const FieldKind k : fields) {
        out << "\\begin{align}\n";
        const GatedSum g = readable(d.field(k));
        for (size_t i = 0; i < g.size(); ++i) {
            out << (i == 0 ? std::string(latex_title(k)) + " &= " : " &\\quad + ");
            // a long term over several lines, broken at the sums inside it; its gate on a line of
            // its own when both do not fit
            const std::vector<std::string> lines = paper_latex_lines(g[i].value, line_width);
            if (!(is_a<numeric>(g[i].gate) && ex_to<numeric>(g[i].gate).is_positive())) {
                const std::string gate = "\\left[" + paper_latex(g[i].gate) + " > 0\\right] ";
                out << gate << (latex_width(gate + lines[0]) > line_width ? " \\nonumber\\\\\n &\\qquad " : "");
            }
            for (size_t j = 0; j < lines.size(); ++j) out << (j ? " \\nonumber\\\\\n &\\qquad " : "") << lines[j];
            out << (i + 1 < g.size() ? " \\nonumber\\\\\n" : "\n");
        }
        if (g.empty()) out << latex_title(k) << " &= 0\n";
        out << "\\end{align}\n";
    }
    if (standalone) out << "\\end{document}\n";
    return out.str();
}

}  // namespace punchline
