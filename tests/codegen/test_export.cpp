// `punchline export --to json`: the exported GiNaC text parses back and evaluates to the engine's
// values (the round trip); `--to latex` gives one align block per field, printed as a paper prints
// it (rational powers a^{3/2}, imaginary coefficients \frac{i}{2}) and broken over lines.
#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "../../src/codegen/latex_export.hpp"
#include "punchline/special.hpp"
#include "support/engine.hpp"

using namespace GiNaC;

namespace {

std::string run(const std::string& args) {
    const std::string cmd = std::string(PUNCHLINE_EXE) + " " + args;
    std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
    std::string out;
    char buf[4096];
    for (size_t n; (n = fread(buf, 1, sizeof buf, p.get())) > 0;) out.append(buf, n);
    return out;
}

}  // namespace

TEST_CASE("exported JSON closed forms parse back and equal the engine") {
    punchline::register_special_functions();
    const std::string prof = std::string(PUNCHLINE_SOURCE_DIR) + "/profiles/flat_rounded.prof";
    const nlohmann::json j = nlohmann::json::parse(run("export " + prof + " --to json"));
    std::ifstream in(prof);
    std::stringstream text;
    text << in.rdbuf();
    const numeric a(62, 5);
    test::Engine e(text.str(), {{"a", a}}, 30);
    // the exported text, read with GiNaC's parser (its own functions, the engine's cauchy family)
    symtab names;
    for (const auto& [k, v] : j["parameters"].items()) names[k] = symbol(k);
    for (const char* s : {"a", "x", "w", "s"}) names[s] = symbol(s);
    parser reader(names);
    exmap values;
    for (const auto& [k, v] : j["parameters"].items()) values[names[k]] = reader(v.get<std::string>());
    values[names["A"]] = e.derivation->A().subs(
        exmap{{e.profile.find_param("nu")->symbol, numeric(4999, 10000)}, {e.profile.find_param("E")->symbol, 1000}});
    values[names["a"]] = a;
    auto eval = [&](const std::string& field, const char* var, const numeric& at) {
        exmap m = values;
        m[names[var]] = at;
        numeric total = 0;
        for (const auto& t : j["fields"][field]) {
            const ex g = reader(t["where_positive"].get<std::string>()).subs(m).evalf();
            if (ex_to<numeric>(g).is_positive())
                total += ex_to<numeric>(reader(t["value"].get<std::string>()).subs(m).evalf());
        }
        return total;
    };
    Digits = 40;
    // local x = punch x + a/2 for this profile
    for (const numeric& x : {numeric(1, 2), numeric(3), numeric(-5)}) {
        const numeric want = e.exact->pressure_at(a, x), got = eval("pressure", "x", x + a / 2);
        CHECK(abs(got - want).to_double() < 1e-25 * abs(want).to_double());
    }
    CHECK(abs(eval("force", "a", a) - e.exact->force(a)).to_double() < 1e-25 * e.exact->force(a).to_double());
    const numeric w = numeric(2) - ex_to<numeric>(I) * numeric(3, 2);
    const numeric pw = e.exact->potential_at(a, w), got = eval("potential", "w", w + a / 2);
    CHECK(abs(got - pw).to_double() < 1e-25 * abs(pw).to_double());
}

TEST_CASE("exported LaTeX has one align block per field") {
    const std::string prof = std::string(PUNCHLINE_SOURCE_DIR) + "/profiles/rounded.prof";
    const std::string tex = run("export " + prof + " --to latex --field force --field pressure");
    CHECK(tex.find("P(a) &=") != std::string::npos);
    CHECK(tex.find("p(a,x) &=") != std::string::npos);
    size_t blocks = 0;
    for (size_t at = 0; (at = tex.find("\\begin{align}", at)) != std::string::npos; ++at) ++blocks;
    CHECK(blocks == 2);
    CHECK(tex.find("\\mathcal{C}") != std::string::npos);
}

TEST_CASE("LaTeX as a paper prints it: rational powers, imaginary coefficients, long terms over lines") {
    using punchline::latex_width;
    using punchline::paper_latex;
    const symbol a("a"), w("w"), c("c");
    CHECK(paper_latex(pow(a, numeric(3, 2))) == "a^{3/2}");
    CHECK(paper_latex(pow(a, numeric(-5, 3))) == "a^{-5/3}");
    CHECK(paper_latex(pow(a + c, numeric(3, 2))).find("\\right)^{3/2}") != std::string::npos);
    CHECK(paper_latex(sqrt(a)) == "\\sqrt{a}");  // GiNaC's own forms stay
    CHECK(paper_latex(pow(a, 2)) == "a^{2}");
    const std::string half = paper_latex(-I / 2 * w);
    CHECK(half.find("-\\frac{i}{2}") != std::string::npos);
    CHECK(half.find("{(") == std::string::npos);
    CHECK(paper_latex(ex(0)) == "0");
    CHECK(paper_latex(I) == "i");
    CHECK(latex_width("\\frac{abc}{d}") < latex_width("abcd"));
    CHECK(latex_width("\\pi") == 1);
    CHECK(latex_width("\\arccos") == 6);

    // a long term: lines within the width, breaking at the sum inside the product
    ex sum = 0;
    for (int k = 1; k <= 24; ++k) sum += pow(a, k) * acos(sqrt(c / a));
    const ex term = w / (1 + c) * sum;
    const std::vector<std::string> lines = punchline::paper_latex_lines(term, 44);
    CHECK(lines.size() > 4);
    std::string joined;
    for (const std::string& l : lines) {
        CHECK(latex_width(l) <= 44);
        joined += l;
    }
    CHECK(joined.find("\\Big(") != std::string::npos);
    CHECK(joined.find("\\Big)") == joined.size() - 5);
    for (int k = 1; k <= 24; ++k)  // every summand, whole, on some line
        CHECK(std::any_of(lines.begin(), lines.end(), [&](const std::string& l) {
            return l.find(paper_latex(pow(a, k) * acos(sqrt(c / a)))) != std::string::npos;
        }));
    // a short one stays on one line
    CHECK(punchline::paper_latex_lines(a + c, 44).size() == 1);
}
