// `punchline export --to json`: the exported GiNaC text parses back and evaluates to the engine's
// values (the round trip); `--to latex` gives one align block per field.
#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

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
