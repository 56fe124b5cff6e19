// The profile language: one statement per line (see README "Profile files").
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "expression_reader.hpp"
#include "punchline/output.hpp"
#include "punchline/profile.hpp"
#include "punchline/special.hpp"

namespace punchline {

using namespace GiNaC;

ex Profile::compliance() const {
    for (const LetDecl& l : lets)
        if (l.name == "A") return l.value;
    return find_param("A")->symbol;
}

namespace {

// A symbol that prints in LaTeX as a paper would write it: trailing digits become a subscript
// (R1 -> R_{1}, alpha2 -> \alpha_{2}); other names as GiNaC prints them (nu -> \nu).
symbol named_symbol(const std::string& name) {
    size_t cut = name.size();
    while (cut > 1 && std::isdigit(static_cast<unsigned char>(name[cut - 1]))) --cut;
    if (cut == name.size() || cut == 0) return symbol(name);
    static const char* greek[] = {"alpha", "beta",  "gamma",   "delta", "epsilon", "zeta", "eta",  "theta",
                                  "iota",  "kappa", "lambda",  "mu",    "nu",      "xi",   "pi",   "rho",
                                  "sigma", "tau",   "upsilon", "phi",   "chi",     "psi",  "omega"};
    std::string base = name.substr(0, cut);
    for (const char* g : greek)
        if (base == g) base = "\\" + base;
    return symbol(name, base + "_{" + name.substr(cut) + "}");
}

}  // namespace

void Profile::set_compliance(const numeric& value) {
    for (ParamDecl& p : params)
        if (p.name == "A") {
            p.value = value;
            return;
        }
    for (size_t i = 0; i < lets.size(); ++i)
        if (lets[i].name == "A") {
            params.push_back({"A", symbol("A"), value, lets[i].where});
            lets.erase(lets.begin() + static_cast<long>(i));
            return;
        }
}

void Profile::add_quadrature_tolerance() {
    if (!find_param(quadrature_tolerance_name))
        params.push_back({quadrature_tolerance_name, quadrature_tolerance(), numeric(1, 10000000000), gap_where});
}

const ParamDecl* Profile::find_param(const std::string& name) const {
    for (const ParamDecl& p : params)
        if (p.name == name) return &p;
    return nullptr;
}

std::optional<numeric> parse_exact_number(const std::string& raw) {
    std::string t = raw;
    bool neg = false;
    size_t i = 0;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) neg = t[i++] == '-';
    if (const size_t slash = t.find('/'); slash != std::string::npos) {
        const auto num = parse_exact_number(t.substr(i, slash - i));
        const auto den = parse_exact_number(t.substr(slash + 1));
        if (!num || !den || den->is_zero() || !num->is_integer() || !den->is_integer()) return std::nullopt;
        return neg ? -*num / *den : *num / *den;
    }
    std::string digits;
    long frac = 0;
    bool seen_dot = false, seen_digit = false;
    for (; i < t.size() && (std::isdigit(static_cast<unsigned char>(t[i])) || t[i] == '.'); ++i) {
        if (t[i] == '.') {
            if (seen_dot) return std::nullopt;
            seen_dot = true;
            continue;
        }
        seen_digit = true;
        digits += t[i];
        if (seen_dot) ++frac;
    }
    if (!seen_digit) return std::nullopt;
    long exponent = 0;
    if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
        ++i;
        bool eneg = false;
        if (i < t.size() && (t[i] == '+' || t[i] == '-')) eneg = t[i++] == '-';
        if (i >= t.size()) return std::nullopt;
        std::string e;
        for (; i < t.size() && std::isdigit(static_cast<unsigned char>(t[i])); ++i) e += t[i];
        if (e.empty() || e.size() > 6) return std::nullopt;
        exponent = std::stol(e) * (eneg ? -1 : 1);
    }
    if (i != t.size()) return std::nullopt;
    const size_t nz = digits.find_first_not_of('0');
    numeric value = nz == std::string::npos ? numeric(0) : numeric(digits.substr(nz).c_str());
    value *= pow(numeric(10), numeric(exponent - frac));
    return neg ? -value : value;
}

namespace {

// The language's keywords and constants, and every function name (expression_reader's list)
const std::set<std::string>& reserved() {
    static const std::set<std::string> r = [] {
        std::set<std::string> names = {"a",     "pi",    "Pi",    "I",  "param", "let", "gap",
                                       "frame", "edges", "solve", "in", "xi",    "x"};
        for (const std::string& f : detail::function_names()) names.insert(f);
        return names;
    }();
    return r;
}

// A cursor over one line, tracking the 1-based column for messages.
class Line {
public:
    Line(std::string text, SourceLocation where) : text_(std::move(text)), where_(std::move(where)) {}

    void skip_space() {
        while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    }
    bool at_end() {
        skip_space();
        return pos_ >= text_.size();
    }
    SourceLocation here() const {
        SourceLocation w = where_;
        w.column = static_cast<int>(pos_) + 1;
        return w;
    }
    ProfileError error(const std::string& msg) const { return ProfileError(here(), msg); }

    std::string word() {
        skip_space();
        const size_t start = pos_;
        if (pos_ < text_.size() && (std::isalpha(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_'))
            while (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_'))
                ++pos_;
        return text_.substr(start, pos_ - start);
    }
    std::string name(const char* what) {
        skip_space();
        const SourceLocation at = here();
        const std::string w = word();
        if (w.empty()) throw ProfileError(at, std::string("expected ") + what);
        return w;
    }
    void expect(char c) {
        skip_space();
        if (pos_ >= text_.size() || text_[pos_] != c) throw error(std::string("expected '") + c + "'");
        ++pos_;
    }
    void expect_word(const std::string& w) {
        skip_space();
        const SourceLocation at = here();
        if (word() != w) throw ProfileError(at, "expected '" + w + "'");
    }
    // The rest of the line as an expression; returns the text and where it starts.
    std::pair<std::string, SourceLocation> rest() {
        skip_space();
        const SourceLocation at = here();
        std::string r = text_.substr(pos_);
        pos_ = text_.size();
        return {r, at};
    }
    // Text up to (not including) the first top-level occurrence of one of `stops`.
    std::pair<std::string, SourceLocation> until(const std::string& stops) {
        skip_space();
        const SourceLocation at = here();
        int depth = 0;
        const size_t start = pos_;
        while (pos_ < text_.size()) {
            const char c = text_[pos_];
            if (depth == 0 && stops.find(c) != std::string::npos) break;
            if (c == '(') ++depth;
            if (c == ')') --depth;
            ++pos_;
        }
        return {text_.substr(start, pos_ - start), at};
    }

private:
    std::string text_;
    SourceLocation where_;
    size_t pos_ = 0;
};

class ProfileParser {
public:
    explicit ProfileParser(const std::string& file) {
        profile_.file = file;
        scope_.names["a"] = profile_.a;
        scope_.names["pi"] = Pi;
        scope_.names["Pi"] = Pi;
    }

    void statement(Line& line) {
        const SourceLocation start = line.here();
        const std::string kw = line.word();
        if (kw == "param") param(line, start);
        else if (kw == "let") let(line, start);
        else if (kw == "gap") gap(line, start);
        else if (kw == "frame") frame(line);
        else if (kw == "edges") edges(line);
        else if (kw == "solve") solve(line, start);
        else
            throw ProfileError(start, kw.empty() ? "expected a statement (param, let, gap, frame, edges, solve)"
                                                 : "unknown statement '" + kw + "'");
        if (!line.at_end()) throw line.error("unexpected text after the statement");
    }

    Profile finish(int last_line) {
        if (!have_gap_) throw ProfileError({profile_.file, last_line, 1}, "missing 'gap = EXPR' statement");
        if (!scope_.names.count("A"))
            throw ProfileError({profile_.file, last_line, 1},
                               "missing the compliance A = 2/E*: 'param A = NUMBER' or 'let A = EXPR'");
        // x, the punch-frame coordinate, is x0 + xi (the frame may be stated after the gap)
        profile_.gap = profile_.gap.subs(x_ == profile_.frame_x0 + profile_.xi);
        if (const auto& u = profile_.unknown; u && !profile_.gap.has(u->symbol))
            throw ProfileError(u->where, "solve '" + u->name +
                                             "': the gap does not depend on it, so no limit "
                                             "condition can fix it (use it in the gap, e.g. as a flat length)");
        return std::move(profile_);
    }

private:
    std::string new_name(Line& line) {
        line.skip_space();
        const SourceLocation at = line.here();
        const std::string n = line.name("a name");
        if (reserved().count(n)) throw ProfileError(at, "'" + n + "' is reserved and cannot be redefined");
        if (scope_.names.count(n)) throw ProfileError(at, "'" + n + "' is already defined");
        return n;
    }

    ex expression(Line& line, bool gap = false) {
        auto [text, at] = line.rest();
        detail::ExpressionScope s = scope_;
        s.allow_primitives = gap;
        if (gap) {  // the coordinates exist in the gap's formula only
            s.names["xi"] = profile_.xi;
            s.names["x"] = x_;
        }
        return detail::read_expression(text, at, s);
    }

    void param(Line& line, const SourceLocation& start) {
        const std::string n = new_name(line);
        line.expect('=');
        auto [text, at] = line.rest();
        std::string trimmed = text;
        while (!trimmed.empty() && std::isspace(static_cast<unsigned char>(trimmed.back()))) trimmed.pop_back();
        const auto value = parse_exact_number(trimmed);
        if (!value) throw ProfileError(at, "expected a number for param '" + n + "'");
        ParamDecl p{n, named_symbol(n), *value, start};
        scope_.names[n] = p.symbol;
        profile_.params.push_back(p);
    }

    void let(Line& line, const SourceLocation& start) {
        const std::string n = new_name(line);
        line.expect('=');
        const ex v = expression(line);
        scope_.names[n] = v;
        profile_.lets.push_back({n, v, start});
    }

    void gap(Line& line, const SourceLocation& start) {
        if (have_gap_) throw ProfileError(start, "'gap' is given twice");
        line.expect('=');
        line.skip_space();
        profile_.gap_where = line.here();  // decomposition errors point at the expression
        profile_.gap = expression(line, true);
        have_gap_ = true;
    }

    void frame(Line& line) {
        line.expect_word("x0");
        line.expect('=');
        profile_.frame_x0 = expression(line);
    }

    Edge edge(Line& line) {
        line.skip_space();
        const SourceLocation at = line.here();
        const std::string w = line.word();
        if (w == "square") return Edge::square;
        if (w == "smooth") return Edge::smooth;
        throw ProfileError(at, "expected 'square' or 'smooth'");
    }

    void edges(Line& line) {
        profile_.left = edge(line);
        profile_.right = edge(line);
    }

    void solve(Line& line, const SourceLocation& start) {
        if (profile_.unknown) throw ProfileError(start, "only one 'solve' unknown is supported");
        const std::string n = new_name(line);
        line.expect_word("in");
        line.expect('(');
        UnknownDecl u{n, named_symbol(n), 0, 0, start};
        auto [lo_text, lo_at] = line.until(",");
        line.expect(',');
        auto [hi_text, hi_at] = line.until(")");
        line.expect(')');
        u.lo = detail::read_expression(lo_text, lo_at, scope_);
        u.hi = detail::read_expression(hi_text, hi_at, scope_);
        scope_.names[n] = u.symbol;
        profile_.unknown = u;
    }

    Profile profile_;
    detail::ExpressionScope scope_;
    const symbol x_{"x"};  // the punch-frame coordinate while the gap is read
    bool have_gap_ = false;
};

}  // namespace

Profile parse_profile(const std::string& given, const std::string& file) {
    // a byte-order mark (some Windows editors write one) is no part of the text, as in a scene
    const std::string bom = "\xEF\xBB\xBF";
    const std::string text = given.compare(0, bom.size(), bom) == 0 ? given.substr(bom.size()) : given;
    ProfileParser parser(file);
    std::istringstream in(text);
    std::string raw;
    int number = 0;
    while (std::getline(in, raw)) {
        ++number;
        if (!raw.empty() && raw.back() == '\r') raw.pop_back();
        const std::string code = raw.substr(0, raw.find('#'));
        Line line(code, {file, number, 1});
        if (line.at_end()) continue;
        parser.statement(line);
    }
    Profile p = parser.finish(number + 1);
    p.text = text;
    return p;
}

Profile load_profile(const std::string& path) { return parse_profile(read_input_file(path, "profile"), path); }

}  // namespace punchline
