#include "expression_reader.hpp"

#include <cctype>
#include <cmath>
#include <functional>
#include <optional>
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
    static const std::map<std::string, Arity> f = {
        {"hertz", {1, 1}},    {"rounded", {2, 2}}, {"power", {2, 2}},
        {"sympower", {2, 2}}, {"flat", {0, 1}},    {"mirror", {1, 1}},
    };
    return f;
}

ex read_hertz(const exvector& v) { return prim_hertz(v[0]); }
ex read_rounded(const exvector& v) { return prim_rounded(v[0], v[1]); }
ex read_power(const exvector& v) { return prim_power(v[0], v[1]); }
ex read_sympower(const exvector& v) { return prim_sympower(v[0], v[1]); }
ex read_flat(const exvector& v) { return prim_flat(v.empty() ? ex(0) : v[0]); }
ex read_mirror(const exvector& v) { return prim_mirror(v[0]); }

prototype_table make_reader(bool with_primitives) {
    prototype_table table;
    for (const auto& [proto, fn] : get_builtin_reader())
        if (math_functions().count(proto.first)) table[proto] = fn;
    if (with_primitives) {
        table[{"hertz", 1}] = read_hertz;
        table[{"rounded", 2}] = read_rounded;
        table[{"power", 2}] = read_power;
        table[{"sympower", 2}] = read_sympower;
        table[{"flat", 0}] = read_flat;  // 0 = any number of arguments (checked before parsing)
        table[{"mirror", 1}] = read_mirror;
    }
    return table;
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

struct Call {
    std::string name;
    int column;
    int args;        // commas seen + 1 once a token was seen
    bool any_token;  // false for f()
    Arity arity;
};

}  // namespace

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
            if (!parens.empty() && parens.back()) parens.back()->any_token = true;
            continue;
        }
        switch (c) {
            case '+':
            case '-':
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
                throw fail(i, std::string("unexpected character '") + c + "'");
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
