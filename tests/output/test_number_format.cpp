// Decimal output: the fast double formatter against the exact one (CLN's decimal expansion of
// the double's exact value), including exact ties, which both round away from zero.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "punchline/number_format.hpp"

using namespace punchline;

TEST_CASE("format_double agrees with the exact formatter, ties included") {
    std::mt19937_64 g(12345);
    std::uniform_real_distribution<double> decade(-300, 300);
    long differ = 0;
    auto compare = [&](double v, int d) {
        const std::string fast = format_double(v, d), exact = format_number(GiNaC::numeric(v), d);
        if (fast != exact && ++differ < 5) MESSAGE(v << " at " << d << " digits: " << fast << " vs " << exact);
    };
    for (int i = 0; i < 40000; ++i) {
        double v = std::pow(10.0, decade(g)) * (g() % 2 ? -1 : 1);
        if (i % 3 == 0) v = double(g() % 200000) / double(1 << (g() % 14)) * (g() % 2 ? -1 : 1);  // short fractions
        for (const int d : {1, 2, 3, 6, 15, 16, 17, 25}) compare(v, d);
    }
    // exact ties: (10 m + 5) 2^-j has its last significant decimal digit 5
    for (long m = 1; m < 2000; m += 7)
        for (int j = 0; j < 6; ++j) {
            const double v = double(10 * m + 5) / double(1 << j);
            for (int d = 1; d <= 12; ++d) compare(v, d), compare(-v, d);
        }
    CHECK(differ == 0);
    CHECK(format_double(2.5, 1) == "3e+00");
    CHECK(format_double(-0.125, 2) == "-1.3e-01");
    CHECK(format_double(1e-310, 3) == "1.00e-310");  // subnormal (CLN refuses to convert it)
    CHECK(format_double(0.0, 3) == "0.00e+00");
    CHECK(format_double(HUGE_VAL, 3) == "inf");
    CHECK(format_double(NAN, 3) == "nan");
}

TEST_CASE("format_number beyond the doubles' range: a far potential's 1e-600, and 1e+400") {
    const GiNaC::numeric tiny = GiNaC::numeric(-15, 10) / GiNaC::numeric(10).power(600);
    CHECK(format_number(tiny, 3) == "-1.50e-600");
    CHECK(format_number(GiNaC::numeric(10).power(400) * 7, 2) == "7.0e+400");
    CHECK(format_number(GiNaC::numeric(1) / GiNaC::numeric(2).power(1074), 3) == "4.94e-324");
    CHECK(format_number(GiNaC::numeric(999999, 1000000), 3) == "1.00e+00");  // rounds up a decade
    // a float of GiNaC's, as the exact back end returns them
    CHECK(format_number(GiNaC::exp(GiNaC::numeric(-1400)), 4) == "9.721e-609");
}
