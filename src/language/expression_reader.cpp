#include "expression_reader.hpp"

#include <cctype>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <unordered_map>
#include <vector>

#include "punchline/primitives.hpp"
#include "punchline/profile.hpp"

namespace punchline::detail {

using namespace GiNaC;

namespace {

struct Arity {
    int min, max;
};

// Mathematical functions a profile may use, with their arities.
const std::map<std::string, Arity>& math_functions() {
    static const std::map<std::string, Arity> f = {
        {"sqrt", {1, 1}}, {"exp", {1, 1}},  {"log", {1, 1}},  {"sin", {1, 1}},    {"cos", {1, 1}},
        {"tan", {1, 1}},  {"asin", {1, 1}}, {"acos", {1, 1}}, {"atan", {1, 1}},   {"sinh", {1, 1}},
        {"cosh", {1, 1}}, {"tanh", {1, 1}}, {"abs", {1, 1}},  {"tgamma", {1, 1}}, {"pow", {2, 2}},
    };
    return f;
}

const std::map<std::string, Arity>& primitive_functions() {
    static const std::map<std::string, Arity> f = [] {
        std::map<std::string, Arity> m;
        for (const PrimitiveSpec& p : primitives()) m[p.name] = {p.min_args, p.max_args};
        return m;
    }();
    return f;
}

prototype_table make_reader(bool with_primitives) {
    prototype_table table;
    for (const auto& [proto, fn] : get_builtin_reader())
        if (math_functions().count(proto.first)) table[proto] = fn;
    // GiNaC's prototype of a fixed arity, or 0 = any number of arguments (checked before parsing)
    if (with_primitives)
        for (const PrimitiveSpec& p : primitives())
            table[{p.name, p.min_args == p.max_args ? p.min_args : 0}] = p.build;
    return table;
}

// The character at text[i] for a message: a whole UTF-8 sequence ('µ'), a control character or a
// byte that starts no UTF-8 sequence by its code (one raw byte would garble the terminal).
std::string character_at(const std::string& text, size_t i) {
    const auto byte = [&](size_t k) { return k < text.size() ? static_cast<unsigned char>(text[k]) : 0u; };
    const unsigned lead = byte(i);
    char code[8];
    std::snprintf(code, sizeof code, "0x%02X", lead);
    if (lead < 0x20 || lead == 0x7f) return std::string("control character ") + code;
    if (lead < 0x80) return "character '" + std::string(1, text[i]) + "'";
    const size_t length = lead >= 0xF0 && lead < 0xF5 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC2 ? 2 : 0;
    bool whole = length > 0 && lead < 0xF5;
    for (size_t k = 1; whole && k < length; ++k) whole = (byte(i + k) & 0xC0) == 0x80;
    if (!whole) return std::string("byte ") + code + " (the file is not UTF-8 text)";
    return "character '" + text.substr(i, length) + "'";
}

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Bits of |v| as an upper bound (numerators and denominators of both parts): no conversion to
// double, which CLN refuses beyond its range.
long binary_size(const numeric& v) {
    long bits = 1;
    for (const numeric& part : {v.real(), v.imag()})
        for (const numeric& n : {part.numer(), part.denom()}) bits = std::max(bits, long(n.int_length()));
    return bits;
}

// e with the literal numbers put back bottom-up, refusing a power of numbers whose exact value
// would have more than about 1e5 digits (GiNaC would compute it, for hours).
class CheckedValue : public map_function {
public:
    CheckedValue(const exmap& numbers, std::function<void()> too_large)
        : numbers_(numbers), too_large_(std::move(too_large)) {}
    ex operator()(const ex& e) override {
        if (is_a<symbol>(e)) {
            auto it = numbers_.find(e);
            return it == numbers_.end() ? e : it->second;
        }
        if (is_a<power>(e)) {
            const ex b = (*this)(e.op(0)), x = (*this)(e.op(1));
            // 0^0 and 0^-k throw from inside GiNaC's allocation of the power, which then leaks
            // (found by fuzzing: 0^--0^0): refused before
            if (is_a<numeric>(b) && is_a<numeric>(x) && ex_to<numeric>(b).is_zero() &&
                !(ex_to<numeric>(x).is_real() && ex_to<numeric>(x).is_positive()))
                throw pole_error("0 to a power that is not positive", 0);
            if (is_a<numeric>(b) && is_a<numeric>(x) && !ex_to<numeric>(b).is_zero()) {
                const numeric r = ex_to<numeric>(x).real();
                const long nb = r.numer().int_length(), db = r.denom().int_length();
                // |x| < 2^(nb - db + 1); the value has about |x| * bits(b) bits
                const double magnitude = nb - db > 40 ? HUGE_VAL : std::ldexp(1.0, int(nb - db + 1));
                if (magnitude * double(binary_size(ex_to<numeric>(b))) > 3.4e5) too_large_();
            }
            return pow(b, x);
        }
        return e.map(*this);
    }

private:
    const exmap& numbers_;
    std::function<void()> too_large_;
};

// GiNaC's reader, and every walk of the expression after it, recurse once per level: nesting is
// bounded before they see the text, far above what a profile needs, far below the stack's reach.
// A level is an open parenthesis or function call, or a unary sign still waiting for its operand
// (- - (x) is three levels deep at x).
constexpr size_t max_nesting = 200;
// The same bound once lets are put in (each let's expression inside the next), and on the size of
// the whole tree, which shared lets can make exponential in the text's length.
constexpr size_t max_depth_with_lets = 400;
constexpr size_t max_tree_size = 100000;

// What a read expression holds once its lets are put in (GiNaC shares them: a let used twice in
// each of forty lets is a tree of 2^40 nodes that every walk visits): its depth and its size as a
// tree, the size saturating at `cap`. Without recursion, and in at most `cap` visits: a node met
// again is looked up (some operands are made anew on each op(), and are visited again instead).
struct Extent {
    size_t depth = 0, size = 0;
};

Extent extent(const ex& e, size_t cap) {
    struct Frame {
        ex node;
        std::vector<ex> children;  // taken once: op() may make a new object at each call
        bool expanded = false;
    };
    std::unordered_map<const basic*, Extent> known;
    auto key = [](const ex& x) { return &ex_to<basic>(x); };
    std::vector<Frame> stack;
    stack.push_back({e, {}, false});
    size_t visits = 0;
    while (!stack.empty()) {
        if (known.count(key(stack.back().node))) {
            stack.pop_back();
            continue;
        }
        if (!stack.back().expanded) {
            if (++visits > cap) return {0, cap};  // as large as the cap at least: no need to go on
            Frame& f = stack.back();
            f.expanded = true;
            for (size_t k = 0; k < f.node.nops(); ++k) f.children.push_back(f.node.op(k));
            const std::vector<ex> children = f.children;  // the push below may move f
            for (const ex& c : children)
                if (!known.count(key(c))) stack.push_back({c, {}, false});
            continue;
        }
        const Frame& f = stack.back();
        Extent x{1, 1};
        for (const ex& c : f.children) {
            const Extent& ce = known.at(key(c));
            x.depth = std::max(x.depth, ce.depth + 1);
            x.size = std::min(cap, x.size + ce.size);
        }
        known[key(f.node)] = x;
        stack.pop_back();
    }
    return known.at(key(e));
}

struct Call {
    std::string name;
    int column;
    int args;        // commas seen + 1 once a token was seen
    bool any_token;  // false for f()
    Arity arity;
};

}  // namespace

std::vector<std::string> function_names() {
    std::vector<std::string> names;
    for (const auto& [name, arity] : math_functions()) names.push_back(name);
    for (const PrimitiveSpec& p : primitives()) names.push_back(p.name);
    return names;
}

ex read_expression(const std::string& text, const SourceLocation& where, const ExpressionScope& scope) {
    auto fail = [&](size_t pos, const std::string& msg) -> ProfileError {
        SourceLocation at = where;
        at.column = where.column + static_cast<int>(pos);
        return ProfileError(at, msg);
    };
    std::string rewritten;
    std::vector<std::pair<std::string, numeric>> literals;
    std::vector<std::optional<Call>> parens;  // one entry per open parenthesis
    bool expect_operand = true;
    size_t i = 0;
    const size_t n = text.size();
    size_t first = std::string::npos;
    size_t signs_in_row = 0, open_signs = 0;  // unary signs before the next operand; before open parentheses
    std::vector<size_t> signs_before;         // per open parenthesis
    auto too_deep = [&](size_t pos) {
        if (parens.size() + open_signs + signs_in_row >= max_nesting)
            throw fail(pos, "the expression nests more than " + std::to_string(max_nesting) +
                                " deep (parentheses, function calls and signs)");
    };
    auto open_paren = [&](size_t pos) {
        too_deep(pos);
        signs_before.push_back(signs_in_row);
        open_signs += signs_in_row;
        signs_in_row = 0;
    };
    while (i < n) {
        const char c = text[i];
        if (std::isspace(static_cast<unsigned char>(c))) {
            ++i;
            continue;
        }
        if (first == std::string::npos) first = i;
        if (ident_start(c)) {
            size_t j = i;
            while (j < n && ident_char(text[j])) ++j;
            const std::string name = text.substr(i, j - i);
            size_t k = j;
            while (k < n && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
            if (!expect_operand) throw fail(i, "expected an operator before '" + name + "'");
            if (k < n && text[k] == '(') {
                std::optional<Arity> arity;
                if (auto m = math_functions().find(name); m != math_functions().end()) arity = m->second;
                if (auto p = primitive_functions().find(name); p != primitive_functions().end()) {
                    if (!scope.allow_primitives)
                        throw fail(i, "primitive '" + name + "' is only allowed in the gap expression");
                    arity = p->second;
                }
                if (!arity) throw fail(i, "unknown function '" + name + "'");
                open_paren(i);
                if (!parens.empty() && parens.back()) parens.back()->any_token = true;
                parens.push_back(Call{name, static_cast<int>(i), 1, false, *arity});
                rewritten += name + "(";
                i = k + 1;
                expect_operand = true;
                continue;
            }
            if (!scope.names.count(name)) throw fail(i, "unknown name '" + name + "'");
            rewritten += name;
            i = j;
            expect_operand = false;
            signs_in_row = 0;
            if (!parens.empty() && parens.back()) parens.back()->any_token = true;
            continue;
        }
        if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
            size_t j = i;
            while (j < n && (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '.')) ++j;
            if (j < n && (text[j] == 'e' || text[j] == 'E')) {
                size_t k = j + 1;
                if (k < n && (text[k] == '+' || text[k] == '-')) ++k;
                if (k < n && std::isdigit(static_cast<unsigned char>(text[k]))) {
                    while (k < n && std::isdigit(static_cast<unsigned char>(text[k]))) ++k;
                    j = k;
                }
            }
            const std::string lit = text.substr(i, j - i);
            const auto value = parse_exact_number(lit);
            if (!value) throw fail(i, "malformed number '" + lit + "'");
            if (!expect_operand) throw fail(i, "expected an operator before '" + lit + "'");
            // a symbol for now: GiNaC would evaluate 9^9e999 as it reads (a hang found by fuzzing);
            // checked_value puts the numbers back with each power's size checked first
            std::string name = "pl_literal" + std::to_string(literals.size());
            while (scope.names.count(name)) name += "_";  // never a name in scope
            literals.emplace_back(name, *value);
            rewritten += name;
            i = j;
            expect_operand = false;
            signs_in_row = 0;
            if (!parens.empty() && parens.back()) parens.back()->any_token = true;
            continue;
        }
        switch (c) {
            case '+':
            case '-':
                if (expect_operand) {
                    too_deep(i);
                    ++signs_in_row;
                }
                if (!parens.empty() && parens.back()) parens.back()->any_token = true;
                rewritten += c;
                expect_operand = true;
                break;
            case '*':
            case '/':
            case '^':
                if (expect_operand) throw fail(i, std::string("expected an operand before '") + c + "'");
                rewritten += c;
                expect_operand = true;
                break;
            case '(':
                if (!expect_operand) throw fail(i, "expected an operator before '('");
                open_paren(i);
                if (!parens.empty() && parens.back()) parens.back()->any_token = true;
                parens.push_back(std::nullopt);
                rewritten += c;
                break;
            case ')': {
                if (parens.empty()) throw fail(i, "unbalanced ')'");
                const auto call = parens.back();
                if (call) {
                    const int args = call->any_token ? call->args : 0;
                    if (call->any_token && expect_operand) throw fail(i, "expected an operand before ')'");
                    if (args < call->arity.min || args > call->arity.max) {
                        std::string want = std::to_string(call->arity.min);
                        if (call->arity.max != call->arity.min) want += " or " + std::to_string(call->arity.max);
                        throw fail(static_cast<size_t>(call->column),
                                   "function '" + call->name + "' takes " + want + " argument" +
                                       (call->arity.max == 1 && call->arity.min == 1 ? "" : "s") + ", not " +
                                       std::to_string(args));
                    }
                } else if (expect_operand) {
                    throw fail(i, "expected an operand before ')'");
                }
                parens.pop_back();
                open_signs -= signs_before.back();
                signs_before.pop_back();
                rewritten += c;
                expect_operand = false;
                break;
            }
            case ',':
                if (parens.empty() || !parens.back()) throw fail(i, "',' outside a function's arguments");
                if (expect_operand) throw fail(i, "expected an operand before ','");
                ++parens.back()->args;
                rewritten += c;
                expect_operand = true;
                break;
            default:
                throw fail(i, "unexpected " + character_at(text, i));
        }
        ++i;
    }
    if (first == std::string::npos) throw fail(0, "expected an expression");
    if (!parens.empty()) throw fail(n, "missing ')'");
    if (expect_operand) throw fail(n, "expression ends with an operator");
    try {
        symtab names = scope.names;
        exmap numbers;
        for (const auto& [name, v] : literals) {
            const symbol s(name);
            names[name] = s;
            numbers[s] = v;
        }
        parser reader(names, true, make_reader(scope.allow_primitives));
        const ex read = reader(rewritten);
        const Extent x = extent(read, max_tree_size + 1);
        if (x.depth > max_depth_with_lets)
            throw fail(first, "the expression nests " + std::to_string(x.depth) +
                                  " deep with its lets put in (at most " + std::to_string(max_depth_with_lets) + ")");
        if (x.size > max_tree_size)
            throw fail(first,
                       "the expression has more than " + std::to_string(max_tree_size) +
                           " terms and factors with its lets put in (a let used several times in each of many lets)");
        CheckedValue value(numbers, [&] {
            throw fail(first, "a power in the expression is too large to compute exactly (over 100000 digits)");
        });
        return value(read);
    } catch (const ProfileError&) {
        throw;
    } catch (const parse_error& e) {
        // The checks above catch what a user writes wrongly; this is a last line of defence.
        throw fail(first, std::string("cannot parse expression: ") + e.what());
    } catch (const pole_error&) {  // GiNaC evaluates as it reads: (a + c)/0
        throw fail(first, "the expression divides by zero");
    } catch (const std::invalid_argument& e) {
        // GiNaC's reader takes no chained powers (found by fuzzing: 9^9^9)
        if (std::string(e.what()).find("power") != std::string::npos)
            throw fail(first, "a^b^c is ambiguous: write (a^b)^c or a^(b^c)");
        throw fail(first, std::string("cannot read expression: ") + e.what());
    } catch (const std::exception& e) {
        throw fail(first, std::string("cannot read expression: ") + e.what());
    }
}

}  // namespace punchline::detail
