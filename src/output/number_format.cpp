#include "punchline/number_format.hpp"

#include <cln/cln.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "punchline/errors.hpp"

namespace punchline {

using namespace GiNaC;

std::string short_number(const numeric& v) {
    const numeric r = v.is_real() ? v : v.real();
    std::ostringstream os;
    if (r.is_integer()) {
        os << r;
    } else {
        os.precision(6);
        os << r.to_double();
    }
    return os.str();
}

std::string format_number(const numeric& v, int digits) {
    if (!v.is_real()) throw std::invalid_argument("format_number: complex value");
    if (v.is_zero()) return "0." + std::string(static_cast<size_t>(digits - 1), '0') + "e+00";
    // Work on the exact rational value of the (float or rational) number, so rounding is exact.
    const cln::cl_RA x = cln::rational(cln::the<cln::cl_R>(v.to_cl_N()));
    const cln::cl_RA ax = cln::abs(x);
    // decimal exponent e with 10^e <= |x| < 10^(e+1)
    long e = static_cast<long>(std::floor(std::log10(cln::double_approx(ax))));
    auto p10 = [](long k) { return cln::expt(cln::cl_RA(10), k); };
    if (ax < p10(e)) --e;
    if (ax >= p10(e + 1)) ++e;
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

std::string format_value(const std::function<GiNaC::numeric()>& f, int digits) {
    try {
        return format_number(f(), digits);
    } catch (const InfiniteValue& e) {
        return e.what();
    } catch (const GiNaC::pole_error&) {
        return "inf";
    }
}

namespace {

// v in scientific notation with `digits` significant digits, correctly rounded from its exact
// binary value (std::to_chars); empty where that value lies exactly halfway between two
// candidates, which to_chars rounds to even and format_number away from zero.
std::string to_chars_scientific(double v, int digits) {
    char buf[64];
    // one digit more, and more behind it: a tie shows as 5 followed by zeros only
    const int extra = 20;
    auto longer = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific, digits + extra - 1);
    const char* mantissa_end = std::find(buf, longer.ptr, 'e');
    const char* next = mantissa_end - extra;
    if (*next == '5' && std::all_of(next + 1, mantissa_end, [](char c) { return c == '0'; })) return "";
    auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific, digits - 1);
    return std::string(buf, r.ptr);  // "d.ddde+XX": format_number's form
}

}  // namespace

std::string format_double(double v, int digits) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    if (v == 0) return format_number(GiNaC::numeric(0), digits);
    // the shortest route for doubles: CLN's exact decimal conversion only for exact ties
    if (digits >= 1 && digits <= 40) {
        std::string s = to_chars_scientific(v, digits);
        if (!s.empty()) return s;
    }
    return format_number(GiNaC::numeric(v), digits);
}

}  // namespace punchline
