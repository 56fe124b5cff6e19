// `punchline derive FILE`: every derived closed form, printed readably (GiNaC's default printer).
#include <iostream>

#include "commands.hpp"
#include "punchline/derivation.hpp"

namespace punchline::cli {

using namespace GiNaC;

namespace {

struct Options {
    std::string file;
    std::vector<std::string> sets;
};

void print_sum(std::ostream& os, const char* title, const GatedSum& derived) {
    const GatedSum g = readable(derived);
    os << title << "\n";
    if (g.empty()) os << "  0\n";
    for (const GatedTerm& t : g) {
        os << "  ";
        if (!(is_a<numeric>(t.gate) && ex_to<numeric>(t.gate).is_positive())) os << "[where " << t.gate << " > 0]  ";
        os << t.value << "\n";
    }
}

const char* edge_name(Edge e) { return e == Edge::square ? "square" : "smooth"; }

int run(const Options& o) {
    const Profile p = load_profile(o.file);
    const ValueMap values = parse_sets(p, o.sets);
    Derivation d(p, values);
    std::ostream& os = std::cout;
    os << "profile " << p.file << "\n";
    os << "parameters:";
    for (const ParamDecl& q : p.params) os << " " << q.name << " = " << q.value;
    os << "\n";
    if (!d.fixed_parameters().empty()) {
        os << "fixed for the closed form:";
        for (const auto& [n, v] : d.fixed_parameters()) os << " " << n << " = " << v;
        os << "\n";
    }
    for (const LetDecl& l : p.lets) os << "let " << l.name << " = " << l.value << "\n";
    os << "gap = " << p.gap << "\n";
    for (const Component& c : d.components())
        if (!c.route.empty()) os << "  formula term " << c.origin << ": " << c.route << "\n";
    os << "contact x0 < x < x0 + a with x0 = " << p.frame_x0 << "; local coordinate x (xi) = x_punch - x0\n";
    os << "edges " << edge_name(p.left) << " " << edge_name(p.right) << "\n";
    if (p.unknown) os << "solve " << p.unknown->name << " in (" << p.unknown->lo << ", " << p.unknown->hi << ")\n";
    os << "\n";
    print_sum(os,
              d.abel_dforce() ? "p'(s)  [Abel inversion, J10; flat punches on (0, s)]:"
                              : "p'(s)  [growth density dP/da at a = s]:",
              d.field(FieldKind::dforce));
    print_sum(os, "P(a):", d.field(FieldKind::force));
    print_sum(os, "p(a,x), 0 < x < a:", d.field(FieldKind::pressure));
    print_sum(os, "K0(a) = lim sqrt(x) p  (left edge factor):", d.field(FieldKind::edge_left));
    print_sum(os, "Ka(a) = lim sqrt(a-x) p  (right edge factor):", d.field(FieldKind::edge_right));
    print_sum(os,
              "limit condition K_left - K_right (before the regularising flat punch):", d.field(FieldKind::residual));
    if (p.left == Edge::smooth && p.right == Edge::smooth) {
        if (d.residual_vanishes_symbolically()) os << "  vanishes identically: both edges smooth at every a\n";
        else if (p.unknown) os << "  solved for " << p.unknown->name << " at each a\n";
        else os << "  does not vanish identically: evaluation checks it at each a\n";
    }
    print_sum(os, "phi(a,w):", d.field(FieldKind::potential));
    print_sum(os, "phi'(a,w):", d.field(FieldKind::dpotential));
    return 0;
}

}  // namespace

std::function<int()> add_derive(CLI::App& app) {
    auto o = std::make_shared<Options>();
    CLI::App* c = app.add_subcommand("derive", "Derive and print the closed forms of a profile");
    c->footer("Example:\n  punchline derive profiles/flat_rounded.prof");
    c->add_option("file", o->file, "Profile file (.prof)")->required();
    c->add_option("--set", o->sets, "Override a parameter: NAME=VALUE (repeatable)");
    return [o, c]() { return c->parsed() ? run(*o) : -1; };
}

}  // namespace punchline::cli
