// Composition of component solutions (theory.md §4, §5): mirroring, the flat punch that
// imposes the edge conditions, and the fields of the whole profile as sums of gated terms.
#include "punchline/derivation.hpp"

#include "closed_forms.hpp"
#include "decompose.hpp"
#include "punchline/special.hpp"

namespace punchline {

using namespace GiNaC;

const char* field_name(FieldKind k) {
    switch (k) {
        case FieldKind::dforce:
            return "dforce";
        case FieldKind::force:
            return "force";
        case FieldKind::pressure:
            return "pressure";
        case FieldKind::edge_left:
            return "edge_left";
        case FieldKind::edge_right:
            return "edge_right";
        case FieldKind::potential:
            return "potential";
        case FieldKind::dpotential:
            return "dpotential";
        case FieldKind::residual:
            return "residual";
        case FieldKind::gap:
            return "gap";
    }
    return "?";
}

ex ungated(const GatedSum& g) {
    ex r = 0;
    for (const GatedTerm& t : g) r += t.value;
    return r;
}

Derivation::Derivation(const Profile& profile, const std::map<std::string, numeric>& values, Routes routes)
    : profile_(profile), routes_(routes) {
    register_special_functions();
    A_ = profile_.compliance();
    detail::Decomposition d = detail::decompose_gap(profile_, values, routes);
    components_ = std::move(d.components);
    constraints_ = std::move(d.constraints);
    constraints_.insert(constraints_.begin(), Constraint{A_, true, "the compliance A must be > 0"});
    fixed_ = std::move(d.fixed);

    // Abel's p'(s) is the contact's growth density only if the local gap stays put as a grows.
    bool moves = profile_.unknown.has_value() || profile_.frame_x0.has(a()) ||
                 !(profile_.left == Edge::square && profile_.right == Edge::smooth);
    for (const Component& c : components_) {
        moves = moves || c.mirrored || c.kind == Component::Kind::sympower_hyp || c.kind == Component::Kind::flat ||
                c.b.has(a()) || c.q.has(a()) || c.coeff.has(a()) || c.z.has(a());
    }
    abel_ = !moves;
}

const Component* Derivation::integrated_term() const {
    for (const Component& c : components_)
        if (c.kind == Component::Kind::general) return &c;
    return nullptr;
}

namespace {

// d/dw of a potential. The coefficient lists of cauchy() never depend on w, but GiNaC's chain rule
// still multiplies their (zero) derivative, an lst of zeros, by an abstract derivative: drop those.
struct DropZeroListTerms : map_function {
    ex operator()(const ex& e) override {
        if (is_a<mul>(e))
            for (size_t i = 0; i < e.nops(); ++i)
                if (is_a<lst>(e.op(i))) {
                    bool zero = true;
                    for (const ex& c : ex_to<lst>(e.op(i))) zero = zero && c.is_zero();
                    if (zero) return 0;
                }
        return e.map(*this);
    }
};

ex d_dw(const ex& e, const symbol& w) {
    DropZeroListTerms drop;
    return drop(e.diff(w));
}

// One component after mirroring, regularisation and its coefficient.
struct Placed {
    const Component& c;
    const detail::LocalFrame& f;
    Edge left, right;

    ex mirror_x(const ex& e) const { return c.mirrored ? e.subs(f.x == f.a - f.x) : e; }
    // phi2(a, w) = -phi1(a, a - w)  (A.17-A.27)
    ex mirror_w(const ex& e) const { return c.mirrored ? -e.subs(f.w == f.a - f.w) : e; }

    ex kleft() const { return c.mirrored ? detail::native_edge_right(c, f) : detail::native_edge_left(c, f); }
    ex kright() const { return c.mirrored ? detail::native_edge_left(c, f) : detail::native_edge_right(c, f); }

    // Which edge factor the correction below cancels: the right one (true), the left one, or none.
    std::optional<bool> corrects_right() const {
        if (right == Edge::smooth && left == Edge::square) return true;
        if (left == Edge::smooth) return false;  // smooth-square, and smooth-smooth (see residual)
        // square-square: the right-smooth solution plus the flat punches written in the gap
        if (c.kind == Component::Kind::flat) return std::nullopt;
        return true;
    }
    // Force of the flat punch with two square edges added to impose the edge conditions:
    // it changes both edge factors by F/(pi sqrt(a)).
    ex correction() const {
        const auto by_right = corrects_right();
        return by_right ? -Pi * sqrt(f.a) * (*by_right ? kright() : kleft()) : ex(0);
    }
    // whether that edge factor is the piece's own square-side one (native_edge_left), the only
    // nonzero one of a piece
    bool corrects_native_left() const {
        const auto by_right = corrects_right();
        return by_right && (*by_right == c.mirrored);
    }
};

}  // namespace

bool Derivation::residual_vanishes_symbolically() { return normal(ungated(field(FieldKind::residual))).is_zero(); }

const GatedSum& Derivation::field(FieldKind k) {
    auto it = cache_.find(k);
    if (it != cache_.end()) return it->second;
    return cache_.emplace(k, derive(k)).first->second;
}

GatedSum Derivation::partial(FieldKind k, const symbol& v) {
    GatedSum out;
    for (const GatedTerm& t : field(k)) out.push_back({t.gate, t.value.diff(v)});
    return out;
}

GatedSum Derivation::derive(FieldKind k) {
    const detail::LocalFrame f{a(), s, x, w, A_};
    GatedSum out;
    if (k == FieldKind::dpotential) {
        for (const GatedTerm& t : field(FieldKind::potential)) out.push_back({t.gate, d_dw(t.value, w)});
        return out;
    }
    if (k == FieldKind::dforce && !abel_) {
        // growth density dP/da at a = s, per component as the force's terms (at a fixed unknown,
        // if any: the evaluator adds the rest); pieces from their master integrals' derivatives
        for (const Component& c : components_) {
            const Placed pc{c, f, profile_.left, profile_.right};
            const ex v = c.kind == Component::Kind::piece
                             ? detail::piece_growth_density(c, f, pc.corrects_native_left())
                             : (c.coeff * (detail::native_force(c, f) + pc.correction())).diff(a());
            out.push_back({detail::native_gate(c, a()).subs(a() == s), v.subs(a() == s)});
        }
        return out;
    }
    for (const Component& c : components_) {
        const Placed pc{c, f, profile_.left, profile_.right};
        const ex gate = detail::native_gate(c, a());
        ex v;
        switch (k) {
            case FieldKind::dforce:
                out.push_back({detail::native_gate(c, s), c.coeff.subs(a() == s) * *detail::native_abel(c, f)});
                continue;
            case FieldKind::force:
                v = detail::native_force(c, f) + pc.correction();
                break;
            case FieldKind::edge_left:
                v = pc.kleft() + detail::flat_edge(pc.correction(), f);
                break;
            case FieldKind::edge_right:
                v = pc.kright() + detail::flat_edge(pc.correction(), f);
                break;
            case FieldKind::residual:
                v = pc.kleft() - pc.kright();
                break;
            case FieldKind::pressure:
                v = pc.mirror_x(detail::native_pressure(c, f)) + detail::flat_pressure(pc.correction(), f);
                break;
            case FieldKind::potential:
                v = pc.mirror_w(detail::native_potential(c, f)) + detail::flat_potential(pc.correction(), f);
                break;
            case FieldKind::dpotential:
                break;  // handled above
            case FieldKind::gap: {
                const ex xi = c.mirrored ? a() - x : ex(x);
                out.push_back(detail::native_gap(c, f, xi));
                out.back().value = c.coeff * out.back().value;
                continue;
            }
        }
        out.push_back({gate, c.coeff * v});
    }
    return out;
}

std::optional<ex> Derivation::growth_frame_slope() {
    const ex x0 = profile_.frame_x0;
    if (!diff(x0, a(), 2).is_zero() || !punch_fixed_in_frame()) return std::nullopt;
    // a flat punch of the profile's own (square-square) carries a pressure that is not made of
    // the flat punches p'(s) describes: the superposition would miss it (7% of the traction as
    // a* -> a for hertz(R) + flat(P0))
    for (const Component& c : components_)
        if (c.kind == Component::Kind::flat) return std::nullopt;
    return diff(x0, a());
}

std::vector<std::optional<Derivation::GateLine>> Derivation::dforce_switch_on() {
    std::vector<std::optional<GateLine>> out;
    for (const GatedTerm& t : field(FieldKind::dforce)) {
        const ex g = t.gate.expand();
        if (g.is_polynomial(s) && g.degree(s) == 1)
            out.push_back(GateLine{-g.coeff(s, 0) / g.coeff(s, 1), g.coeff(s, 1)});
        else out.push_back(std::nullopt);
    }
    return out;
}

std::vector<ex> Derivation::pressure_kinks() {
    std::vector<ex> out;
    for (const GatedTerm& t : field(FieldKind::gap)) {
        const ex g = t.gate.expand();
        if (g.is_polynomial(x) && g.degree(x) == 1) out.push_back(normal(-g.coeff(x, 0) / g.coeff(x, 1)).expand());
        for (const ex& k : breakpoints(t.value, x)) out.push_back(k);  // inside formula terms
    }
    return out;
}

const std::optional<Derivation::StartDensities>& Derivation::dforce_from_start() {
    if (!from_start_) from_start_ = derive_from_start();
    return *from_start_;
}

std::optional<Derivation::StartDensities> Derivation::derive_from_start() {
    if (profile_.unknown) return std::nullopt;
    StartDensities out;
    for (const auto& line : dforce_switch_on()) {
        if (!line) return std::nullopt;
        int j = -1;
        for (size_t k = 0; k < out.starts.size() && j < 0; ++k)
            if ((line->root - out.starts[k]).normal().is_zero()) j = static_cast<int>(k);
        if (j < 0 && !line->root.normal().is_zero()) {
            j = static_cast<int>(out.starts.size());
            out.starts.push_back(line->root);
        }
        out.start_of_term.push_back(j);
    }
    if (out.starts.empty()) return std::nullopt;
    for (const ex& start : out.starts) {
        const exmap at = {{s, start + sigma}};
        GatedSum density;
        for (const GatedTerm& t : field(FieldKind::dforce))
            density.push_back({t.gate.subs(at).expand().normal(), t.value.subs(at)});
        out.densities.push_back(std::move(density));
    }
    return out;
}

std::optional<Derivation::GateLine> Derivation::solve_opening() const {
    if (!profile_.unknown) return std::nullopt;
    const ex gap = (profile_.unknown->hi - profile_.unknown->lo).expand();
    if (!gap.is_polynomial(a()) || gap.degree(a()) != 1) return std::nullopt;
    return GateLine{-gap.coeff(a(), 0) / gap.coeff(a(), 1), gap.coeff(a(), 1)};
}

bool Derivation::punch_fixed_in_frame() {
    if (fixed_punch_) return *fixed_punch_;
    bool fixed = !profile_.unknown.has_value();
    const symbol xp("xp");
    for (const GatedTerm& t : field(FieldKind::gap)) {
        if (!fixed) break;
        // a gate open on the whole contact (x > 0, or a - x > 0) moves with a contact edge only:
        // the shape on each earlier, nested contact is untouched by it
        ex g = t.gate;
        if (g.is_polynomial(x) && g.degree(x) <= 1) {
            const ex slope = g.diff(x);
            const bool from_left =
                g.subs(x == 0).normal().is_zero() && is_a<numeric>(slope) && ex_to<numeric>(slope).is_positive();
            const bool from_right =
                g.subs(x == a()).normal().is_zero() && is_a<numeric>(slope) && ex_to<numeric>(slope).is_negative();
            if (from_left || from_right) g = 1;
        }
        const exmap to_punch = {{x, xp - profile_.frame_x0}};  // local x = x_punch - x0(a)
        const ex gate = g.subs(to_punch), slope = t.value.subs(to_punch).diff(xp);
        fixed = gate.diff(a()).normal().is_zero() && slope.diff(a()).normal().is_zero();
    }
    fixed_punch_ = fixed;
    return fixed;
}

}  // namespace punchline
