#include "commands.hpp"
#include "punchline/material.hpp"

namespace punchline::cli {

using GiNaC::numeric;

ValueMap parse_sets(const Profile& p, const std::vector<std::string>& sets, const std::set<std::string>& extra) {
    ValueMap values;
    for (const std::string& s : sets) {
        const size_t eq = s.find('=');
        if (eq == std::string::npos || eq == 0) throw UsageError("bad --set '" + s + "': expected NAME=VALUE");
        const std::string name = s.substr(0, eq), text = s.substr(eq + 1);
        if (name != "a" && !extra.count(name) && !p.find_param(name)) {
            std::vector<std::string> names(extra.begin(), extra.end());
            names.push_back("a");
            for (const ParamDecl& q : p.params) names.push_back(q.name);
            const std::string near = nearest_name(name, names);
            throw UsageError("bad --set '" + s + "': " + p.file + " has no parameter '" + name + "'" +
                             (near.empty() ? "" : " (did you mean '" + near + "'?)"));
        }
        const auto v = parse_exact_number(text);
        if (!v) throw UsageError("bad --set '" + s + "': '" + text + "' is not a number");
        // the names the CLI adds have ranges of their own (the profile's parameters are checked by
        // its constraints)
        if (name == "a" && !v->is_positive())
            throw UsageError("bad --set '" + s + "': the contact length a must be > 0");
        if ((name == "astar" || name == "f") && v->is_negative())
            throw UsageError("bad --set '" + s + "': " + name + " must be >= 0");
        if (name == "beta" && (*v < numeric(-1, 2) || *v > numeric(1, 2)))
            throw UsageError("bad --set '" + s + "': Dundurs' beta lies in [-1/2, 1/2]");
        if (name == "nu") check_poisson(*v, "bad --set '" + s + "'");  // also a profile's own nu (the stresses use it)
        values[name] = *v;
    }
    return values;
}

}  // namespace punchline::cli
