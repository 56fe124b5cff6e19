// One printer, several target languages (SymEngine's model: one visitor, a dialect per back end).
// The printer walks GiNaC expressions, names every subexpression used more than once (common-
// subexpression elimination: GiNaC has none for code output) and asks a Dialect how the target
// language spells numbers, powers and the engine's functions. Used by the run-time kernels
// (kernel_generator.cpp) and by `punchline export --to cpp|python` (code_export.cpp).
#pragma once

#include <ginac/ginac.h>

#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "punchline/derivation.hpp"

namespace punchline::codegen {

class Dialect {
public:
    virtual ~Dialect() = default;
    virtual std::string number(const GiNaC::numeric& n) const = 0;
    virtual std::string pi() const = 0;
    virtual std::string int_power(const std::string& base, long k) const = 0;  // k >= 1
    virtual std::string reciprocal(const std::string& value) const = 0;
    virtual std::string quotient(const std::string& num, const std::string& den) const { return num + " / " + den; }
    virtual std::string sqrt(const std::string& base) const = 0;  // principal branch
    virtual std::string power(const std::string& base, const std::string& expo) const = 0;
    // acos, asin, atan, atanh, log, exp, sin, cos, tan, sinh, cosh, tanh, asinh, acosh; "" if none
    virtual std::string elementary(const std::string& f, const std::string& arg) const = 0;
    virtual std::string abs(const std::string& arg) const = 0;
    virtual std::string gamma(const std::string& real_arg) const = 0;
    virtual std::string hyp2f1(const std::string& a, const std::string& b, const std::string& c,
                               const std::string& z) const = 0;
    // cauchy, dcauchy, cauchy_pv with the coefficient array `q` of length n
    virtual std::string cauchy(const std::string& f, const std::string& q, size_t n, const std::string& b,
                               const std::string& a, const std::string& z) const = 0;
    // Block kernels: a piece's set-up record as a statement ("" if the dialect has none: then
    // each call carries its set-up), and the integral at z from that record.
    virtual std::string piece(const std::string&, const std::string&, size_t, const std::string&,
                              const std::string&) const {
        return "";
    }
    virtual std::string cauchy_at(const std::string&, const std::string&, const std::string&) const { return ""; }
    // Real arithmetic only (both are off otherwise):
    // - `real_roots`: sqrt(v/u) of the point printed as 1/sqrt(u/v), one orientation of each ratio
    //   (GiNaC's order picks it), so that a kernel with both takes one square root. Equal where
    //   u/v is positive and finite, both NaN where it is negative: the kernel's only points;
    // - `cauchy_pv_given(piece, x, root)`: cauchy_pv at x given root = sqrt(x/(a - x)), which the
    //   kernel shares with its factor sqrt((a - x)/x) and a mirrored piece's ("": not supported).
    virtual bool real_roots() const { return false; }
    virtual std::string cauchy_pv_given(const std::string&, const std::string&, const std::string&) const { return ""; }
    // The part of cauchy and dcauchy at z that both share (its code, "" if the dialect has none),
    // and either integral given it, so that a kernel with both at one point computes it once.
    virtual std::string cauchy_shared(const std::string&, const std::string&) const { return ""; }
    virtual std::string cauchy_with(const std::string&, const std::string&, const std::string&,
                                    const std::string&) const {
        return "";
    }
    // A slope integral (slope_abel, slope_edge, slope_cauchy of order n at zeta, zm1 = zeta - 1):
    // the statement defining the callable `name`, given per derivative order k the statements and
    // the value of G^(k) at U_ (`near`), and, if not empty, at U_ = 1 - R_ in R_ (`far`: for u > 1/2,
    // where R_ has digits that U_ has not); and the integral's code. By default there is none
    // (std::invalid_argument).
    using SlopeCases = std::vector<std::pair<std::string, std::string>>;
    virtual std::string slope_integrand(const std::string&, const SlopeCases& /*near*/,
                                        const SlopeCases& /*far*/) const {
        throw std::invalid_argument("codegen: a slope integral has no form in this language");
    }
    // `rest`: the optional arguments after the required ones (", tol, cuts, n"), or ""
    virtual std::string slope_integral(const std::string& f, const std::string&, const std::string&, const std::string&,
                                       int, const std::string&) const {
        throw std::invalid_argument("codegen: " + f + " has no form in this language");
    }
    // The unit step H(real part) of a slope piece (special.hpp's unit_step)
    virtual std::string step(const std::string&) const {
        throw std::invalid_argument("codegen: the unit step has no form in this language");
    }
    virtual std::string real(const std::string& v) const = 0;
    virtual std::string temporary(const std::string& name, const std::string& code) const = 0;  // a statement
    virtual std::string real_array(const std::string& name, const std::vector<std::string>& items) const = 0;
};

const Dialect& cpp_dialect();  // std::complex<double>, rt_* runtime wrappers
// Real (a double or a SIMD vreal through runtime/simd_double.hpp's vm functions, temporaries
// `const auto`): for fields that are real with real arguments. Any node with no real form (a complex
// number, a Cauchy integral off the axis) throws std::invalid_argument; where the real functions
// leave their domain (sqrt of a negative, atanh beyond 1, a complex 2F1) the value is NaN, the
// caller's sign to take the complex kernel: on their real domain both agree.
const Dialect& real_cpp_dialect();
// Complex in SIMD lanes (runtime/simd_double.hpp's vcplx and vm functions), temporaries `const auto`:
// the complex block kernels' loop over points.
const Dialect& vector_cpp_dialect();
const Dialect& python_dialect();       // NumPy complex arrays, _rt_* runtime functions
const Dialect& python_real_dialect();  // NumPy float arrays, as real_cpp_dialect

// A gated sum printed: statements defining the temporaries, then per term (gate, value) codes.
// Printed for a block (point symbols given), every subexpression free of the point is named in
// `setup`, computed once per block, and `statements` holds what each point computes.
struct PrintedSum {
    std::string setup;
    std::string statements;
    std::vector<std::pair<std::string, std::string>> terms;
    std::vector<size_t> sum;  // printed by print_gated_sums: which of the sums each term belongs to
};

// `names`: the code for each free symbol (the generator's own identifiers). Throws
// std::invalid_argument for a node with no form in the dialect or an unbound symbol.
PrintedSum print_gated_sum(const GatedSum& terms, const std::map<GiNaC::ex, std::string, GiNaC::ex_is_less>& names,
                           const Dialect& dialect, const std::vector<std::string>& point_names = {});
// Several sums with one set of temporaries (a kernel with several outputs computes what they share
// once): the terms of all, in order, `sum` saying whose each is.
PrintedSum print_gated_sums(const std::vector<GatedSum>& sums,
                            const std::map<GiNaC::ex, std::string, GiNaC::ex_is_less>& names, const Dialect& dialect,
                            const std::vector<std::string>& point_names = {});

// Statements (one per line) each indented further by `by`.
std::string indented(const std::string& statements, const std::string& by);

// Whether `id` occurs in the printed code as a whole identifier.
bool uses_identifier(const PrintedSum& s, const std::string& id);

// A double as the shortest decimal that reads back exactly, always with a '.' or an exponent.
std::string double_literal(double v);

}  // namespace punchline::codegen
