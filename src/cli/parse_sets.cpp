#include "commands.hpp"

namespace punchline::cli {

ValueMap parse_sets(const Profile& p, const std::vector<std::string>& sets, const std::set<std::string>& extra) {
    ValueMap values;
    for (const std::string& s : sets) {
        const size_t eq = s.find('=');
        if (eq == std::string::npos || eq == 0)
            throw UsageError("bad --set '" + s + "': expected NAME=VALUE");
        const std::string name = s.substr(0, eq), text = s.substr(eq + 1);
        if (name != "a" && !extra.count(name) && !p.find_param(name))
            throw UsageError("bad --set '" + s + "': " + p.file + " has no parameter '" + name + "'");
        const auto v = parse_exact_number(text);
        if (!v) throw UsageError("bad --set '" + s + "': '" + text + "' is not a number");
        values[name] = *v;
    }
    return values;
}

}  // namespace punchline::cli
