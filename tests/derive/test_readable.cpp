// The readable forms of derive and the LaTeX export (derivation.hpp, readable): the same values as
// the derived forms, for every field of every shipped profile at points where the symbols take
// values of both signs (every rewriting is an identity, so the branches agree too), and shorter.
#include <doctest/doctest.h>

#include <filesystem>
#include <random>
#include <algorithm>
#include <map>
#include <sstream>

#include "punchline/derivation.hpp"
#include "punchline/errors.hpp"
#include "punchline/special.hpp"

using namespace GiNaC;
using punchline::FieldKind;
using punchline::GatedSum;

namespace {

// by name: GiNaC's own order of symbols follows hashes that change from run to run (address layout), and
// the random values must go to the same symbols in every run
std::map<std::string, ex> symbols_of(const GatedSum& g) {
    std::map<std::string, ex> all;
    for (const auto& t : g)
        for (const ex& e : {t.gate, t.value})
            for (const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
                if (is_a<symbol>(*it)) all.emplace(ex_to<symbol>(*it).get_name(), *it);
    return all;
}

// the sum of the terms whose gate is > 0 at m; nullopt where a term has no value there
std::optional<numeric> value(const GatedSum& g, const exmap& m) {
    numeric total = 0;
    try {
        for (const auto& t : g) {
            const ex gate = punchline::evalf_special(t.gate.subs(m));
            if (!is_a<numeric>(gate)) return std::nullopt;
            if (!ex_to<numeric>(gate).is_real() || !ex_to<numeric>(gate).is_positive()) continue;
            const ex v = punchline::evalf_special(t.value.subs(m));
            if (!is_a<numeric>(v)) return std::nullopt;
            total += ex_to<numeric>(v);
        }
    } catch (const std::exception&) {  // a pole, or a function outside its domain
        return std::nullopt;
    }
    return total;
}

size_t printed(const GatedSum& g) {
    std::ostringstream os;
    for (const auto& t : g) os << t.gate << t.value;
    return os.str().size();
}

constexpr FieldKind all_fields[] = {FieldKind::dforce,     FieldKind::force,      FieldKind::pressure,
                                    FieldKind::edge_left,  FieldKind::edge_right, FieldKind::potential,
                                    FieldKind::dpotential, FieldKind::residual,   FieldKind::gap};

// Every field of `p`: readable and derived forms agree to 1e-40 (relative) at 40 random points where
// the derived form has a value (w complex, the other symbols real of either sign; of 400 drawn, at
// least 20 must have one); and the readable form prints no longer.
void check_profile(const punchline::Profile& p) {
    punchline::Derivation d(p, {});
    std::mt19937 random(7);
    std::uniform_real_distribution<double> u(-3, 3);
    for (const FieldKind k : all_fields) {
        CAPTURE(p.file);
        const std::string field = punchline::field_name(k);
        CAPTURE(field);
        const GatedSum& raw = d.field(k);
        const GatedSum nice = punchline::readable(raw);
        CHECK(printed(nice) <= printed(raw));
        const long saved = Digits;
        Digits = 60;
        int compared = 0;
        for (int n = 0; n < 400 && compared < 40; ++n) {
            exmap m;
            for (const auto& [name, s] : symbols_of(raw))
                m[s] = name == "w" ? ex(numeric(u(random)) + numeric(u(random)) * I)
                                   : ex(numeric(static_cast<long>(std::lround(u(random) * 1000)), 997));
            const auto want = value(raw, m), got = value(nice, m);
            if (!want) continue;
            REQUIRE(got);
            CHECK(abs(*got - *want) <= numeric(10).power(-40) * (1 + abs(*want)));
            ++compared;
        }
        Digits = saved;
        CHECK(compared >= 20);
    }
}

bool acos_of_constant_root(const GatedSum& g) {
    for (const auto& t : g)
        for (const_preorder_iterator it = t.value.preorder_begin(); it != t.value.preorder_end(); ++it)
            if (is_ex_the_function(*it, acos) && is_a<mul>(it->op(0)))
                for (size_t i = 0; i < it->op(0).nops(); ++i)
                    if (is_a<power>(it->op(0).op(i)) && is_a<numeric>(it->op(0).op(i).op(0))) return true;
    return false;
}

}  // namespace

TEST_CASE("readable forms: every field of every shipped profile keeps its value and gets no longer") {
    std::vector<std::filesystem::path> files;
    for (const auto& f : std::filesystem::directory_iterator(std::string(PUNCHLINE_SOURCE_DIR) + "/profiles"))
        if (f.path().extension() == ".prof") files.push_back(f.path());
    std::sort(files.begin(), files.end());  // the same order on every file system
    for (const auto& f : files) check_profile(punchline::load_profile(f.string()));
}

TEST_CASE("readable forms: a centred cylinder's force is pi a^2 / (8 A R), one term, no acos left") {
    const punchline::Profile p = punchline::parse_profile(
        "param R = 80\nparam A = 0.0015\nlet b = a/2\nframe x0 = -a/2\nedges smooth smooth\n"
        "gap = rounded(b, R) + mirror(rounded(b, R))\n",
        "cylinder.prof");
    check_profile(p);
    punchline::Derivation d(p, {});
    const GatedSum force = punchline::readable(d.field(FieldKind::force));
    REQUIRE(force.size() == 1);
    const symbol &a = d.a(), &R = p.find_param("R")->symbol, &A = p.find_param("A")->symbol;
    CHECK((force[0].value - Pi * pow(a, 2) / (8 * A * R)).expand().is_zero());
    CHECK(force[0].gate.is_equal(a));  // 1/2*a > 0 without its factor
    CHECK(!has(force[0].value, acos(wild())));
    CHECK(d.field(FieldKind::force).size() == 2);  // the derived form: one term per rounding
}

TEST_CASE("readable forms: the paper's punch has acos(sqrt(X)), not acos(1/2 sqrt(2) sqrt(X))") {
    punchline::Derivation d(punchline::load_profile(std::string(PUNCHLINE_SOURCE_DIR) + "/profiles/flat_rounded.prof"),
                            {});
    CHECK(acos_of_constant_root(d.field(FieldKind::force)));
    CHECK(!acos_of_constant_root(punchline::readable(d.field(FieldKind::force))));
    CHECK(punchline::readable(d.field(FieldKind::force)).size() == 1);
}

TEST_CASE("readable forms: inverse trigonometric functions of exact constants as multiples of pi") {
    const struct {
        ex f, want;
    } cases[] = {{acos(sqrt(ex(2)) / 2), Pi / 4},
                 {asin(ex(numeric(1, 2))), Pi / 6},
                 {atan(sqrt(ex(3))), Pi / 3},
                 {acos(ex(numeric(-1, 2))), 2 * Pi / 3},
                 {acos(ex(0)), Pi / 2},
                 {asin(-sqrt(ex(3)) / 2), -Pi / 3},
                 {acos(numeric(1, 3)), acos(numeric(1, 3))},
                 {atan(numeric(2)), atan(numeric(2))}};
    for (const auto& c : cases) {
        CAPTURE(c.f);
        const GatedSum g = punchline::readable({{1, c.f}});
        REQUIRE(g.size() == 1);
        CHECK((g[0].value - c.want).is_zero());
    }
}
