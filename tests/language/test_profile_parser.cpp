// The profile language: every statement, and every error path with its exact message.
#include <doctest/doctest.h>

#include "punchline/derivation.hpp"
#include "punchline/primitives.hpp"
#include "punchline/profile.hpp"

using namespace punchline;
using GiNaC::numeric;

namespace {

std::string error_of(const std::string& text) {
    try {
        const Profile p = parse_profile(text, "test.prof");
        Derivation d(p, {});  // decomposition errors are profile errors too
    } catch (const ProfileError& e) {
        return e.what();
    }
    return "no error";
}

const std::string A = "param A = 0.7\n";

}  // namespace

TEST_CASE("statements: param, let, gap, frame, edges, solve, comments") {
    const Profile p = parse_profile(
        "# a comment line\n"
        "param A = 0.7   # trailing comment\n"
        "param c = 1e-3\n"
        "param nu = 0.4999\n"
        "param q = -3/7\n"
        "let b = (a + c)/2\n"
        "solve u in (c, a/2)\n"
        "let v = u + b\n"
        "frame x0 = -a/2\n"
        "edges smooth square\n"
        "\n"
        "gap = rounded(b, 3) - 2*mirror(hertz(v)) + flat()\n",
        "test.prof");
    CHECK(p.params.size() == 4);
    CHECK(p.find_param("c")->value == numeric(1, 1000));
    CHECK(p.find_param("nu")->value == numeric(4999, 10000));
    CHECK(p.find_param("q")->value == numeric(-3, 7));
    CHECK(p.find_param("A")->where.line == 2);
    REQUIRE(p.lets.size() == 2);
    CHECK(p.lets[1].value.is_equal(p.unknown->symbol + (p.a + p.find_param("c")->symbol) / 2));
    REQUIRE(p.unknown);
    CHECK(p.unknown->name == "u");
    CHECK(p.unknown->hi.is_equal(p.a / 2));
    CHECK(p.frame_x0.is_equal(-p.a / 2));
    CHECK(p.left == Edge::smooth);
    CHECK(p.right == Edge::square);
    CHECK(GiNaC::is_a<GiNaC::add>(p.gap));
    CHECK(p.gap.nops() == 3);
    CHECK(p.gap_where.line == 12);
    CHECK(p.gap_where.column == 7);
    CHECK(p.compliance().is_equal(p.find_param("A")->symbol));
}

TEST_CASE("defaults: edges square smooth, frame 0, compliance as a let") {
    const Profile p = parse_profile("param E = 1000\nlet A = 2/E\ngap = hertz(1)\n", "t");
    CHECK(p.left == Edge::square);
    CHECK(p.right == Edge::smooth);
    CHECK(p.frame_x0.is_zero());
    CHECK(p.compliance().is_equal(2 / p.find_param("E")->symbol));
}

TEST_CASE("exact numbers") {
    CHECK(*parse_exact_number("12.4") == numeric(62, 5));
    CHECK(*parse_exact_number("-1.5e2") == numeric(-150));
    CHECK(*parse_exact_number(".5") == numeric(1, 2));
    CHECK(*parse_exact_number("3/7") == numeric(3, 7));
    CHECK_FALSE(parse_exact_number("1.2.3"));
    CHECK_FALSE(parse_exact_number("e5"));
    CHECK_FALSE(parse_exact_number("1/0"));
    CHECK_FALSE(parse_exact_number("12x"));
}

TEST_CASE("error messages name file, line and column") {
    CHECK(error_of(A + "param R = 2\ngap = hertz(R) $ 2\n") == "test.prof:3:16: unexpected character '$'");
    CHECK(error_of(A + "param R = 2\ngap = hurtz(R)\n") == "test.prof:3:7: unknown function 'hurtz'");
    CHECK(error_of(A + "gap = hertz(Q)\n") == "test.prof:2:13: unknown name 'Q'");
    CHECK(error_of(A + "param R = 2\n") == "test.prof:3:1: missing 'gap = EXPR' statement");
    CHECK(error_of("gap = hertz(2)\n") ==
          "test.prof:2:1: missing the compliance A = 2/E*: 'param A = NUMBER' or 'let A = EXPR'");
    CHECK(error_of(A + "gap = rounded(2)\n") == "test.prof:2:7: function 'rounded' takes 2 arguments, not 1");
    CHECK(error_of(A + "gap = hertz()\n") == "test.prof:2:7: function 'hertz' takes 1 argument, not 0");
    CHECK(error_of(A + "gap = flat(1, 2)\n") == "test.prof:2:7: function 'flat' takes 0 or 1 arguments, not 2");
    CHECK(error_of(A + "param R = abc\ngap = hertz(1)\n") == "test.prof:2:11: expected a number for param 'R'");
    CHECK(error_of(A + "param R = 1\nparam R = 2\n") == "test.prof:3:7: 'R' is already defined");
    CHECK(error_of(A + "param a = 1\n") == "test.prof:2:7: 'a' is reserved and cannot be redefined");
    CHECK(error_of(A + "gapp = hertz(1)\n") == "test.prof:2:1: unknown statement 'gapp'");
    CHECK(error_of(A + "gap = hertz(1)\ngap = hertz(2)\n") == "test.prof:3:1: 'gap' is given twice");
    CHECK(error_of(A + "edges square round\n") == "test.prof:2:14: expected 'square' or 'smooth'");
    CHECK(error_of(A + "frame y0 = 1\n") == "test.prof:2:7: expected 'x0'");
    CHECK(error_of(A + "solve u in (1, a\n") == "test.prof:2:17: expected ')'");
    CHECK(error_of(A + "solve u of (1, a)\n") == "test.prof:2:9: expected 'in'");
    CHECK(error_of(A + "let q = hertz(2)\n") ==
          "test.prof:2:9: primitive 'hertz' is only allowed in the gap expression");
    CHECK(error_of(A + "gap = hertz(2) +\n") == "test.prof:2:17: expression ends with an operator");
    CHECK(error_of(A + "gap = hertz(2) * * 3\n") == "test.prof:2:18: expected an operand before '*'");
    CHECK(error_of(A + "gap = (hertz(2)\n") == "test.prof:2:16: missing ')'");
    CHECK(error_of(A + "gap = hertz(2))\n") == "test.prof:2:15: unbalanced ')'");
    CHECK(error_of(A + "gap = 2 3\n") == "test.prof:2:9: expected an operator before '3'");
    CHECK(error_of(A + "gap = 1.2.3\n") == "test.prof:2:7: malformed number '1.2.3'");
    CHECK(error_of(A + "edges square smooth extra\n") == "test.prof:2:21: unexpected text after the statement");
    CHECK(error_of(A + "= 3\n") == "test.prof:2:1: expected a statement (param, let, gap, frame, edges, solve)");
}

TEST_CASE("gap structure errors point at the gap expression") {
    CHECK(error_of(A + "gap = hertz(2)^2\n") == "test.prof:2:7: gap term 'hertz(2)^2' is not linear in the primitives");
    // (GiNaC orders the factors of a product by hash: either order may be printed)
    const std::string product = error_of(A + "gap = hertz(2)*rounded(1, 2)\n");
    CHECK((product == "test.prof:2:7: gap term 'rounded(1,2)*hertz(2)' is not linear in the primitives" ||
           product == "test.prof:2:7: gap term 'hertz(2)*rounded(1,2)' is not linear in the primitives"));
    // a constant is a rigid shift (theory.md §11), but a gap of constants has no shape
    CHECK(error_of(A + "gap = hertz(2) + 3\n") == "no error");
    CHECK(error_of(A + "gap = 3\n") ==
          "test.prof:2:7: the gap has no shape: use xi (or x) in a formula, or the "
          "primitives hertz, rounded, power, sympower, flat, mirror");
    CHECK(error_of(A + "param x = 3\ngap = hertz(x)\n") == "test.prof:2:7: 'x' is reserved and cannot be redefined");
    CHECK(error_of(A + "param C = 1\ngap = power(a, C)\n") ==
          "test.prof:3:7: power(a,C): the exponent alpha must be a number or parameter (it selects the closed form), "
          "not 'a'");
    CHECK(error_of(A + "gap = power(-1, 2)\n") == "test.prof:2:7: power(-1,2): the exponent alpha must be > 0, not -1");
}

TEST_CASE("characters a file may hold: UTF-8 named whole, other bytes by their code, a BOM skipped") {
    CHECK(error_of(A + "gap = hertz(2) \u00b5 2\n") == "test.prof:2:16: unexpected character '\u00b5'");
    CHECK(error_of(A + "gap = hertz(2) \xb5 2\n") ==
          "test.prof:2:16: unexpected byte 0xB5 (the file is not UTF-8 text)");
    CHECK(error_of(A + "gap = hertz(2) \x07 2\n") == "test.prof:2:16: unexpected control character 0x07");
    CHECK(error_of("\xEF\xBB\xBF" + A + "gap = hertz(2)\n") == "no error");
    CHECK(error_of("\xEF\xBB\xBF" + A + "gap = hertz(Q)\n") == "test.prof:2:13: unknown name 'Q'");
}

// GiNaC's reader and every walk after it recurse once per level: deep input was a stack overflow
// (SIGSEGV); sizes that grow with a power or shared lets were hours of work. Each is refused first.
TEST_CASE("nesting and sizes are bounded before the work, with the place") {
    const auto repeat = [](const std::string& s, int n) {
        std::string r;
        for (int k = 0; k < n; ++k) r += s;
        return r;
    };
    const std::string deep = "the expression nests more than 200 deep (parentheses, function calls and signs)";
    CHECK(error_of(A + "gap = hertz(" + repeat("(", 10000) + "10" + repeat(")", 10000) + ")\n") ==
          "test.prof:2:212: " + deep);
    CHECK(error_of(A + "gap = " + repeat("-", 100000) + "hertz(1)\n") == "test.prof:2:207: " + deep);
    CHECK(error_of(A + "gap = " + repeat("mirror(", 20000) + "hertz(1)" + repeat(")", 20000) + "\n") ==
          "test.prof:2:1407: " + deep);
    CHECK(error_of(A + "gap = hertz(1) + " + repeat("-(", 150) + "1" + repeat(")", 150) + "*xi^2\n") ==
          "test.prof:2:218: " + deep);
    // 200 levels are fine (the 201st is refused: column 212 above); so are long sums, which do not nest
    CHECK(error_of(A + "gap = hertz(" + repeat("(", 199) + "10" + repeat(")", 199) + ")\n") == "no error");
    CHECK(error_of(A + "gap = hertz(1)" + repeat(" + 1e-9*xi", 20000) + "\n") == "no error");
    std::string lets = "let m0 = a\n";
    for (int k = 0; k < 1000; ++k)
        lets += "let m" + std::to_string(k + 1) + " = sqrt(m" + std::to_string(k) + " + 1)\n";
    CHECK(error_of(A + lets + "gap = hertz(m1000)\n") ==
          "test.prof:202:12: the expression nests 401 deep with its lets put in (at most 400)");
    std::string doubling = "let l0 = a\n";
    for (int k = 0; k < 60; ++k)
        doubling +=
            "let l" + std::to_string(k + 1) + " = sin(l" + std::to_string(k) + ") + cos(l" + std::to_string(k) + ")\n";
    CHECK(error_of(A + doubling + "gap = hertz(1)\n") ==
          "test.prof:17:11: the expression has more than 100000 terms and factors with its lets put in (a let used "
          "several times in each of many lets)");
    CHECK(error_of(A + "gap = xi^1000000\n") ==
          "test.prof:2:7: 'xi^1000000': a power above 100 of a term in xi (the limit, which keeps a derivation to "
          "seconds)");
    CHECK(error_of(A + "gap = (1 + xi)^1000000\n") ==
          "test.prof:2:7: '(1+xi)^1000000': a power above 100 of a term in xi (the limit, which keeps a derivation "
          "to seconds)");
    CHECK(error_of(A + "gap = (sin(xi) + cos(xi) + 1)^90*(sin(xi) + 2)^90\n") ==
          "test.prof:2:7: the gap expands to more than 100000 terms (a power of a sum, or a product of them): write "
          "it with fewer");
    CHECK(error_of(A + "gap = power(1e6, 1)\n") ==
          "test.prof:2:7: power(1000000,1): the exponent alpha must be at most 100, not 1000000");
    CHECK(error_of(A + "gap = power(2000.5, 1)\n") ==
          "test.prof:2:7: power(4001/2,1): the exponent alpha must be at most 100, not 4001/2");
    CHECK(error_of(A + "gap = (1 + xi)^60*(2 + xi)^60\n") ==
          "test.prof:2:7: the polynomial terms: a polynomial in xi of degree 120, above the limit of 100");
    CHECK(error_of(A + "gap = xi^100 + power(99.5, 1)\n") == "no error");
}

TEST_CASE("structural parameters are fixed, and recorded, at derivation") {
    const Profile p = parse_profile(A + "param alpha = 1.5\nparam C = 1\ngap = power(alpha, C)\n", "t");
    Derivation d(p, {{"alpha", numeric(5, 2)}});
    CHECK(d.fixed_parameters().at("alpha") == numeric(5, 2));
    REQUIRE(d.components().size() == 1);
    CHECK(d.components()[0].kind == Component::Kind::power_hyp);
    Derivation integer(p, {{"alpha", numeric(2)}});
    CHECK(integer.components()[0].kind == Component::Kind::piece);
}

TEST_CASE("fields are derived only when asked for") {
    const Profile p = parse_profile(A + "gap = hertz(2)\n", "t");
    Derivation d(p, {});
    d.field(FieldKind::pressure);
    CHECK(d.derived(FieldKind::pressure));
    CHECK_FALSE(d.derived(FieldKind::potential));
    CHECK_FALSE(d.derived(FieldKind::dpotential));
}

TEST_CASE("every primitive of the table is read, reserved, recognised and named in messages") {
    for (const PrimitiveSpec& row : primitives()) {
        CAPTURE(row.name);
        const std::string name = row.name;
        CHECK(error_of(A + "param " + name + " = 1\n") ==
              "test.prof:2:7: '" + name + "' is reserved and cannot be redefined");
        // too many arguments: the row's arity, said as the reader says it
        std::string args;
        for (int k = 0; k <= row.max_args; ++k) args += (k ? ", " : "") + std::to_string(k + 1);
        const std::string takes = row.min_args == row.max_args
                                      ? std::to_string(row.max_args)
                                      : std::to_string(row.min_args) + " or " + std::to_string(row.max_args);
        CHECK(error_of(A + "gap = " + name + "(" + args + ")\n") ==
              "test.prof:2:7: function '" + name + "' takes " + takes + " argument" +
                  (row.min_args == 1 && row.max_args == 1 ? "" : "s") + ", not " + std::to_string(row.max_args + 1));
        // outside the gap a primitive is refused; what the row builds is a primitive of that name
        CHECK(error_of(A + "let q = " + name + "(1)\ngap = hertz(1)\n").find("only allowed in the gap") !=
              std::string::npos);
        GiNaC::exvector v;
        for (int k = 0; k < row.min_args; ++k) v.push_back(k + 2);
        const GiNaC::ex call = row.build(v);
        CHECK(is_primitive(call));
        CHECK(GiNaC::ex_to<GiNaC::function>(call).get_name() == name);
        CHECK(primitive_names().find(name) != std::string::npos);
    }
    CHECK(!is_primitive(GiNaC::sin(GiNaC::symbol("t"))));
}
