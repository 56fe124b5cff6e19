// The generalized Coulomb law's memory through any load history (theory.md §12): a path of straight
// segments in (P, Q), each step solved exactly in force coordinates, written once for every number
// type (the exact back end's GiNaC numbers, the compiled one's doubles).
//
// The state is the flat punches the contact grew through, grouped into pieces (upper[k-1], upper[k]]
// (upper[-1] = 0), each with its normal force e_k = P(upper[k]) - P(upper[k-1]) and its tangential
// coefficient g_k: P = sum e_k, Q = sum g_k e_k. The rules, each keeping |g_k| <= f:
//   - constant P: the widest pieces slip, their coefficient goes to +-f until Q is reached
//     (Mindlin and Deresiewicz); a later load that passes a turning point erases it (Masing), as
//     neighbouring pieces of equal coefficient merge;
//   - P rising at slope k = dQ/dP: the new widths stick with g = k where |k| <= f, else take
//     sign(k) f and the widest old pieces slip to it as well;
//   - P falling: the widths that leave take g_k e_k with them; where that is not the path's k, the
//     widest remaining widths slip (to sign(g_top - k) f), their zone followed event by event: it
//     grows through the pieces below at the rate (s f - k)/(s f - g_j) and vanishes when the
//     contact's edge overtakes it.
// Every equation is linear in the forces; lengths come from the normal problem only through
// `Normal`'s functions, which the caller evaluates in its own precision:
//   R between(const R& upper, const R& lower, const R& c)      c (P(upper) - P(lower))
//   R width_below(const R& upper, const R& c, const R& target)  the width w <= upper where
//                                                               c (P(upper) - P(w)) = target
//   R log_work(const R& from, const R& to, const R& q0, const R& k)
//       int_from^to (q0 + k (P(v) - P(from))) ln v dP(v)      (only when the work is tracked)
// The work: every change of the memory is a front at width v moving through the widths while the
// tangential force there changes by gamma dP(v) and Q is affine in P(v) along the path. The punch's
// displacement relative to a datum at infinity is delta = -(A/pi) int ln w dT(w) + (a multiple of
// Q), T the memory's tangential force over the widths (theory.md §12), so each front adds
// -gamma int Q ln v dP(v) to int Q d(delta) / (A/pi): `work`. Over a closed cycle (the same state
// again) its change times A/pi is the energy dissipated, free of the datum and of the unit of length.
// Standard C++ only; R needs +, -, *, /, comparisons and construction from int.
// Include guard, not #pragma once: the style of the runtime's texts.
#ifndef PUNCHLINE_RUNTIME_HISTORY
#define PUNCHLINE_RUNTIME_HISTORY

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace punchline_runtime {

// A step the theory does not cover, or one that would need |q| > f p: refused with the reason.
struct HistoryRefusal : std::runtime_error {
    using std::runtime_error::runtime_error;
};

template <class R>
struct HistoryPiece {
    R upper, force, g;
};

// Where the last step slipped: the widths in (width, a] moved with the coefficient sign * f.
template <class R>
struct SlipZone {
    R width;
    int sign;
};

template <class R>
struct HistoryState {
    R a = R(0), P = R(0), Q = R(0);
    std::vector<HistoryPiece<R>> pieces;  // narrowest first
    std::optional<SlipZone<R>> slip;      // where the last step ended slipping, if it did
    R work = R(0);                        // int Q d(delta) / (A/pi) so far, where tracked (above)
    // the memory the fields read (friction.hpp): widths and coefficients, zero pieces at either
    // end left out
    void memory(std::vector<R>& width, std::vector<R>& g) const {
        width.clear(), g.clear();
        size_t first = 0, last = pieces.size();
        while (first < last && pieces[first].g == 0) ++first;
        while (last > first && pieces[last - 1].g == 0) --last;
        if (first == last) return;
        width.push_back(first == 0 ? R(0) : pieces[first - 1].upper);
        for (size_t k = first; k < last; ++k) width.push_back(pieces[k].upper), g.push_back(pieces[k].g);
    }
};

template <class R>
R history_abs(const R& v) {
    return v < 0 ? R(-v) : v;
}

// A zone of the contact at a step's end: stick, or slip in `direction` (the sign of q there).
template <class R>
struct ContactZone {
    bool stick;
    R left, right;
    int direction;
};

// The zones of the contact from x0 to x0 + a whose stick zone is `stick` (none after full slip):
// slip on either side of it in `direction`, empty zones left out.
template <class R>
std::vector<ContactZone<R>> contact_zones(const R& x0, const R& a, const std::optional<std::pair<R, R>>& stick,
                                          int direction) {
    std::vector<ContactZone<R>> zones;
    auto zone = [&](bool s, const R& from, const R& to) {
        if (from < to) zones.push_back({s, from, to, s ? 0 : direction});
    };
    if (!stick) {
        zone(false, x0, R(x0 + a));
        return zones;
    }
    zone(false, x0, stick->first);
    zone(true, stick->first, stick->second);
    zone(false, stick->second, R(x0 + a));
    return zones;
}

// Whether `now` is the state `before` again (a closed cycle): the same contact, forces and memory,
// to `tol` of the forces' scale (Masing's erasure restores the earlier widths themselves, so only
// rounding tells them apart).
template <class R>
bool same_state(const HistoryState<R>& before, const HistoryState<R>& now, const R& f, const R& tol) {
    const R force = tol * (f * now.P + history_abs(now.Q)), width = tol * now.a, unit = tol * f;
    auto near = [](const R& u, const R& v, const R& by) { return !(history_abs(R(u - v)) > by); };
    if (!near(before.a, now.a, width) || !near(before.P, now.P, force) || !near(before.Q, now.Q, force)) return false;
    std::vector<R> w0, g0, w1, g1;
    before.memory(w0, g0), now.memory(w1, g1);
    if (w0.size() != w1.size()) return false;
    for (size_t k = 0; k < w0.size(); ++k)
        if (!near(w0[k], w1[k], width)) return false;
    for (size_t k = 0; k < g0.size(); ++k)
        if (!near(g0[k], g1[k], unit)) return false;
    return true;
}

// The closed cycles of a history's states after each step: for each state that is an earlier one
// again (the latest such), that state's index; nothing where it is not.
template <class R>
std::vector<std::optional<size_t>> closed_cycles(const std::vector<HistoryState<R>>& states, const R& f, const R& tol) {
    std::vector<std::optional<size_t>> from(states.size());
    for (size_t j = 1; j < states.size(); ++j)
        for (size_t i = j; i-- > 0;)
            if (same_state(states[i], states[j], f, tol)) {
                from[j] = i;
                break;
            }
    return from;
}

template <class R, class Normal>
class History {
public:
    // f: the friction coefficient; tol: the relative tolerance of the comparisons (a few units in
    // the last place of R at its working precision); track_work: accumulate `work` (Normal's
    // log_work, a quadrature per front)
    History(const Normal& normal, R f, R tol, bool track_work = false)
        : n_(normal), f_(f), tol_(tol), track_(track_work) {}
    const HistoryState<R>& state() const { return s_; }
    const R& friction() const { return f_; }

    // To contact a1 (normal force P1 = P(a1)) and tangential force Q1 along a straight line.
    void step(const R& a1, const R& P1, const R& Q1) {
        if (history_abs(Q1) > f_ * P1 + scale() * tol_)
            throw HistoryRefusal("|Q| exceeds f P: the punch slides, no stick zone holds it");
        s_.slip.reset();
        if (a1 == s_.a) slip_by(Q1 - s_.Q);
        else if (s_.a < a1) advance(a1, Q1);
        else recede(a1, Q1);
        s_.a = a1, s_.P = P1, s_.Q = Q1;
        merge();
    }

    // Monotonic loading at constant P to stick length c: every width above c slips to +f (the
    // form `stick = a*`, which says where the stick zone ends, not which force it carries).
    void slip_to(const R& c) {
        s_.slip.reset();
        size_t k = piece_of(c);
        if (k == s_.pieces.size()) return;
        if (stick_end() < c)
            throw HistoryRefusal(
                "the stick zone would grow: 'stick' describes monotonic loading only; give the "
                "tangential force instead");
        split_at(k, c);
        const size_t first = k + (c == lower(k) ? 0 : 1);
        for (size_t j = s_.pieces.size(); j-- > first;) {  // the front moves down from the top
            HistoryPiece<R>& p = s_.pieces[j];
            const R gamma = p.g - f_;
            moved(p.upper, lower(j), s_.Q, gamma, gamma);
            s_.Q -= gamma * p.force;
            p.g = f_;
        }
        if (c < s_.a) s_.slip = SlipZone<R>{c, 1};
        merge();
    }

private:
    const Normal& n_;
    R f_, tol_;
    bool track_;
    HistoryState<R> s_;

    // A front moved from width `from` to `to`: the tangential force there changed by gamma dP(v)
    // while Q = q0 + k (P(v) - P(from)) (see the top of this file).
    void moved(const R& from, const R& to, const R& q0, const R& gamma, const R& k) {
        if (track_ && !(from == to) && !(gamma == 0)) s_.work -= gamma * n_.log_work(from, to, q0, k);
    }

    R scale() const { return f_ * s_.P + history_abs(s_.Q); }
    R lower(size_t k) const { return k == 0 ? R(0) : s_.pieces[k - 1].upper; }

    // the piece whose widths hold c (pieces.size() if c is the contact or beyond)
    size_t piece_of(const R& c) const {
        for (size_t k = 0; k < s_.pieces.size(); ++k)
            if (c < s_.pieces[k].upper) return k;
        return s_.pieces.size();
    }
    // where the widest run of pieces at +f begins (a: none)
    R stick_end() const {
        size_t k = s_.pieces.size();
        while (k > 0 && s_.pieces[k - 1].g == f_) --k;
        return k == s_.pieces.size() ? s_.a : lower(k);
    }
    // piece k split at width c, lower(k) < c < upper: the upper part keeps index k + 1
    void split_at(size_t k, const R& c) {
        if (!(lower(k) < c)) return;
        HistoryPiece<R>& p = s_.pieces[k];
        const R top = n_.between(p.upper, c, R(1));
        const HistoryPiece<R> low{c, R(p.force - top), p.g};
        p.force = top;
        s_.pieces.insert(s_.pieces.begin() + std::ptrdiff_t(k), low);
    }
    void merge() {
        std::vector<HistoryPiece<R>> out;
        for (const HistoryPiece<R>& p : s_.pieces)
            if (!out.empty() && out.back().g == p.g) out.back().upper = p.upper, out.back().force += p.force;
            else out.push_back(p);
        s_.pieces.swap(out);
    }

    // dQ by slip of the widest pieces (Mindlin-Deresiewicz), at constant P (rho = 1) or beside an
    // advancing edge: then Q = q0 + rho (the slip's tangential force so far) along the path.
    void slip_by(const R& dq, const R& rho = R(1), const std::optional<R>& q0 = std::nullopt) {
        if (dq == 0) return;
        const int sign = dq > 0 ? 1 : -1;
        const R limit = R(sign) * f_;
        R left = dq, q = q0 ? *q0 : s_.Q;
        const R close_enough = tol_ * scale();
        for (size_t k = s_.pieces.size(); k-- > 0;) {
            HistoryPiece<R>& p = s_.pieces[k];
            if (history_abs(left) <= close_enough) {  // a turning point reached: erased, no sliver left
                if (k + 1 < s_.pieces.size()) s_.slip = SlipZone<R>{p.upper, sign};
                return;
            }
            const R room = (limit - p.g) * p.force;  // what the whole piece can still take
            const R gamma = p.g - limit;             // per unit of P(v) - P(upper), v falling
            if (history_abs(left) < history_abs(room) - close_enough) {
                const R c = n_.width_below(p.upper, R(limit - p.g), left);
                moved(p.upper, c, q, gamma, rho * gamma);
                split_at(k, c);
                set_above(c, limit);
                s_.slip = SlipZone<R>{c, sign};
                return;
            }
            moved(p.upper, lower(k), q, gamma, rho * gamma);
            left -= room, q += rho * room;
            p.g = limit;
        }
        if (history_abs(left) > close_enough)
            throw HistoryRefusal("|Q| reaches f P: the punch slides, no stick zone holds it");
        s_.slip = SlipZone<R>{R(0), sign};  // the limit, full slip (stick = 0)
    }
    void set_above(const R& c, const R& limit) {
        for (HistoryPiece<R>& p : s_.pieces)
            if (c < p.upper) p.g = limit;
    }

    // Rising P from a to a1: new widths stick at k = dQ/dP where |k| <= f, else slip with sign(k) f.
    void advance(const R& a1, const R& Q1) {
        const R e = n_.between(a1, s_.a, R(1));
        const R k = (Q1 - s_.Q) / e;
        if (history_abs(k) <= f_ + tol_ * f_) {
            const R g = history_abs(k) <= f_ ? k : R(k > 0 ? f_ : R(-f_));
            moved(s_.a, a1, s_.Q, g, k);
            s_.pieces.push_back({a1, e, g});
            return;
        }
        // two fronts at once: the edge at the limit, and the slip of the rest, (k - limit) dP(a)
        const R limit = k > 0 ? f_ : R(-f_);
        moved(s_.a, a1, s_.Q, limit, k);
        s_.pieces.push_back({a1, e, limit});
        slip_by(Q1 - (s_.Q + limit * e), k / (k - limit), s_.Q);
        if (!s_.slip) s_.slip = SlipZone<R>{s_.a, k > 0 ? 1 : -1};
    }

    // Falling P from a to a1: the event-driven receding step (see the top of this file). The slip
    // zone, while there is one, is the top piece (at the limit s f; pieces merge as they reach it).
    void recede(const R& a1, const R& Q1) {
        const R total = n_.between(s_.a, a1, R(1));
        const R k = (s_.Q - Q1) / total;  // Q falls by k for each unit of force removed
        R left = total, q = s_.Q;         // force still to remove; Q on the path
        int sign = 0;
        for (int guard = 0; left > tol_ * total; ++guard) {
            if (guard > 100000) throw HistoryRefusal("the receding step did not settle");
            const R edge = s_.pieces.back().upper;
            if (sign == 0) {
                const HistoryPiece<R>& top = s_.pieces.back();
                // the widths leave with the path's own ratio: no slip (compared in force: k is a
                // difference of forces over `total`, as accurate as they are)
                if (history_abs(top.g - k) * total <= tol_ * scale()) {
                    const R d = left < top.force ? left : top.force, g = top.g;
                    left -= d;
                    remove_top(d, left <= tol_ * total ? &a1 : nullptr);
                    moved(edge, s_.pieces.back().upper, q, g, k);
                    q -= k * d;
                    continue;
                }
                sign = top.g > k ? 1 : -1;
            }
            const R limit = R(sign) * f_;
            const bool zone = s_.pieces.back().g == limit;
            if (zone && s_.pieces.size() < 2)
                throw HistoryRefusal("|Q| reaches f P while the contact recedes: the punch slides");
            const size_t j = zone ? s_.pieces.size() - 2 : s_.pieces.size() - 1;
            const R room = s_.pieces[j].force, z = zone ? s_.pieces.back().force : R(0);
            const R g = s_.pieces[j].g, top_j = s_.pieces[j].upper;
            const R rate = (limit - k) / (limit - g);  // > 0: conversion per unit removed
            R d = left;
            bool consumed = false;
            if (room / rate < d) d = room / rate, consumed = true;
            if (rate < 1 && z / (R(1) - rate) < d) d = z / (R(1) - rate), consumed = false;  // the zone vanishes
            // two fronts: the zone's inner end converting piece j, the edge leaving at the limit
            moved(top_j, convert(j, consumed ? room : R(rate * d), limit), q, R(g - limit), R(k / rate));
            left -= d;
            const bool last = left <= tol_ * total;
            // the zone after the removal (a piece below already at the limit has joined it)
            if (!(s_.pieces.back().force - d > tol_ * total)) {  // the contact's edge overtakes the zone
                s_.pieces.pop_back();
                if (last) s_.pieces.back().upper = a1;
                sign = 0;
            } else {
                remove_top(d, last ? &a1 : nullptr);
            }
            moved(edge, s_.pieces.back().upper, q, limit, k);
            q -= k * d;
        }
        s_.pieces.back().upper = a1;
        if (sign != 0 && s_.pieces.back().g == R(sign) * f_) s_.slip = SlipZone<R>{lower(s_.pieces.size() - 1), sign};
    }
    // the top `amount` of piece j's force to the slip zone's coefficient (the zone on top: merged
    // in); returns the width where the conversion ends
    R convert(size_t j, const R& amount, const R& limit) {
        HistoryPiece<R>& p = s_.pieces[j];
        R c = lower(j);
        if (!(amount < p.force)) {
            p.g = limit;
        } else {
            c = n_.width_below(p.upper, R(1), amount);
            split_at(j, c);
            s_.pieces[j + 1].g = limit;
        }
        merge();
        return c;
    }
    // the top `amount` of force removed: the contact recedes (to *exactly, at the step's end)
    void remove_top(const R& amount, const R* exactly) {
        HistoryPiece<R>& p = s_.pieces.back();
        if (!(amount < p.force)) {
            if (s_.pieces.size() == 1) throw HistoryRefusal("the contact recedes below its first width");
            s_.pieces.pop_back();
            if (exactly) s_.pieces.back().upper = *exactly;
            return;
        }
        p.upper = exactly ? *exactly : n_.width_below(p.upper, R(1), amount);
        p.force -= amount;
    }
};

// A [[tangential]] step of the older scene form at the state's contact (scene.hpp): `stick`, monotonic
// loading to that stick length, or a force Q. A Q rising from monotonic loading (or from none) is the
// monotonic solution, its stick length `from_top(Q)` solved as it was before histories existed (so
// those scenes keep their bytes); any other Q follows the rules. The caller refuses |Q| >= f P.
template <class R, class Normal, class FromTop>
void older_tangential_step(History<R, Normal>& h, const std::optional<R>& stick, const std::optional<R>& force,
                           const FromTop& from_top) {
    const HistoryState<R>& s = h.state();
    if (stick && (*stick < R(0) || s.a < *stick)) throw HistoryRefusal("the stick length must be in [0, a]");
    std::vector<R> w, g;
    s.memory(w, g);
    const bool monotonic = g.empty() || (g.size() == 1 && g[0] == h.friction() && w.back() == s.a);
    if (stick || (monotonic && !(*force < s.Q))) h.slip_to(stick ? *stick : R(from_top(*force)));
    else h.step(s.a, s.P, *force);
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_HISTORY
