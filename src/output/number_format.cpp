#include "punchline/number_format.hpp"

#include <cln/cln.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "punchline/errors.hpp"
#include "punchline/profile.hpp"

namespace punchline {

using namespace GiNaC;

std::string exact_text(const GiNaC::numeric& v, int digits) {
    numeric scaled = v;
    for (int k = 0; k <= 17; ++k, scaled *= 10) {
        if (!scaled.is_integer()) continue;
        std::ostringstream digits;
        digits << abs(scaled);  // an integer: its decimal digits
        std::string d = digits.str();
        if (k > 0) {
            d.insert(0, std::string(std::max<int>(0, k + 1 - static_cast<int>(d.size())), '0'));
            d.insert(d.size() - k, ".");
        }
        return (v < 0 ? "-" : "") + d;
    }
    return format_number(v, digits);
}

std::string short_number(const numeric& v) {
    const numeric r = v.is_real() ? v : v.real();
    static const numeric big = numeric(10).power(300), small = numeric(10).power(-300),
                         integers = numeric(10).power(17);
    std::ostringstream os;
    if (r.is_integer() && abs(r) < integers) {
        os << r;
    } else if (abs(r) < big && (r.is_zero() || abs(r) > small)) {
        os.precision(6);
        os << r.to_double();
    } else {  // beyond what a double holds (a force of 3.27e+616 is no inf): six digits, exactly rounded
        std::string t = format_number(r, 6);
        const size_t e = t.find('e'), last = t.find_last_not_of('0', e - 1);
        t.erase(t[last] == '.' ? last : last + 1, e - (t[last] == '.' ? last : last + 1));
        os << t;
    }
    return os.str();
}

std::string format_number(const numeric& v, int digits) {
    if (!v.is_real()) throw std::invalid_argument("format_number: complex value");
    if (v.is_zero()) return "0." + std::string(static_cast<size_t>(digits - 1), '0') + "e+00";
    // Work on the exact rational value of the (float or rational) number, so rounding is exact.
    const cln::cl_RA x = cln::rational(cln::the<cln::cl_R>(v.to_cl_N()));
    const cln::cl_RA ax = cln::abs(x);
    // decimal exponent e with 10^e <= |x| < 10^(e+1), first from the binary lengths (2^(bits - 1) <
    // |x| < 2^(bits + 1)): a double would under- or overflow, as a far potential's 1e-600 does
    const long bits = static_cast<long>(cln::integer_length(cln::numerator(ax))) -
                      static_cast<long>(cln::integer_length(cln::denominator(ax)));
    long e = static_cast<long>(std::floor(static_cast<double>(bits - 1) * 0.30102999566398120));
    auto p10 = [](long k) { return cln::expt(cln::cl_RA(10), k); };
    while (ax < p10(e)) --e;
    while (ax >= p10(e + 1)) ++e;
    // mantissa = round(|x| * 10^(digits-1-e)), half away from zero
    cln::cl_I m = cln::floor1(ax * p10(digits - 1 - e) + cln::cl_RA(1) / 2);
    if (m >= cln::expt_pos(cln::cl_I(10), digits)) {
        m = cln::floor1(m / cln::cl_I(10) + cln::cl_RA(1) / 2);
        ++e;
    }
    std::ostringstream ms;
    ms << m;
    const std::string d = ms.str();
    std::string out = cln::minusp(x) ? "-" : "";
    out += d.substr(0, 1);
    if (digits > 1) out += "." + d.substr(1);
    char buf[32];
    std::snprintf(buf, sizeof buf, "e%c%02ld", e < 0 ? '-' : '+', e < 0 ? -e : e);
    return out + buf;
}

std::pair<double, std::string> value_and_text(const std::function<GiNaC::numeric()>& f, int digits) {
    try {
        const GiNaC::numeric v = f();
        return {v.to_double(), format_number(v, digits)};
    } catch (const InfiniteValue& e) {
        return {e.sign() * HUGE_VAL, e.what()};
    } catch (const GiNaC::pole_error&) {
        return {HUGE_VAL, "inf"};
    }
}

std::string shortest_text(double v) {
    char buf[32];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

GiNaC::numeric shortest_decimal(double v) { return *parse_exact_number(shortest_text(v)); }

std::string short_number(double v) { return std::isfinite(v) ? short_number(shortest_decimal(v)) : shortest_text(v); }

std::string format_value(const std::function<GiNaC::numeric()>& f, int digits) {
    return value_and_text(f, digits).second;
}

namespace {

// Whether v's exact decimal value could lie halfway between two numbers of `digits` significant
// digits. v = M 2^E with M odd: for E < 0 its expansion is M 5^-E / 10^-E, whose significant
// digits (M 5^-E has no trailing zero) number at least -E log10(5); a tie needs exactly digits + 1
// of them. Doubles with more fractional bits than that (almost every computed value) cannot tie.
bool may_tie(double v, int digits) {
    int e2 = 0;
    const double f = std::frexp(std::abs(v), &e2);                // |v| = f 2^e2, f in [0.5, 1)
    auto m = static_cast<unsigned long long>(std::ldexp(f, 53));  // |v| = m 2^(e2 - 53), exact
    int E = e2 - 53;
    if (m == 0) return true;
    while (!(m & 1)) m >>= 1, ++E;
    return E >= 0 || -E * 0.69897 < digits + 2;
}

// v in scientific notation with `digits` significant digits, correctly rounded from its exact
// binary value (std::to_chars) into buf (64 chars); nullptr where that value lies exactly halfway
// between two candidates, which to_chars rounds to even and format_number away from zero.
char* to_chars_scientific(char* buf, double v, int digits) {
    if (may_tie(v, digits)) {
        // one digit more, and more behind it: a tie shows as 5 followed by zeros only
        const int extra = 20;
        auto longer = std::to_chars(buf, buf + 64, v, std::chars_format::scientific, digits + extra - 1);
        const char* mantissa_end = std::find(buf, longer.ptr, 'e');
        const char* next = mantissa_end - extra;
        if (*next == '5' && std::all_of(next + 1, mantissa_end, [](char c) { return c == '0'; })) return nullptr;
    }
    return std::to_chars(buf, buf + 64, v, std::chars_format::scientific, digits - 1).ptr;  // format_number's form
}

}  // namespace

char* format_double_to(char* buf, double v, int digits) {
    auto copy = [&](const std::string& s) { return std::copy(s.begin(), s.end(), buf); };
    if (std::isnan(v)) return copy("nan");
    if (std::isinf(v)) return copy(v > 0 ? "inf" : "-inf");
    if (v != 0 && digits >= 1 && digits <= 40)  // the shortest route: CLN's exact conversion only for ties
        if (char* end = to_chars_scientific(buf, v, digits)) return end;
    return copy(format_number(GiNaC::numeric(v), digits));
}

std::string format_double(double v, int digits) {
    char buf[64];
    return std::string(buf, format_double_to(buf, v, digits));
}

}  // namespace punchline
