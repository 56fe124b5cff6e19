// The load history on the compiled kernels (load_history.hpp): runtime/history.hpp instantiated with
// doubles and the compiled normal problem.
#include "punchline/load_history.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "../codegen/runtime/history.hpp"
#include "punchline/admissibility.hpp"
#include "punchline/compiled_backend.hpp"
#include "punchline/errors.hpp"
#include "punchline/number_format.hpp"

namespace punchline {

namespace rt = punchline_runtime;

namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();

// The normal problem as the history solver reads it: force differences through the memory's
// accurate sums (theory.md §10), widths by bisection to rounding, the work's integral by parts with
// GSL's adaptive Gauss-Kronrod rule (QAGS: it subdivides at the kinks of P where p'(s) switches on).
struct CompiledNormal {
    const CompiledBackend& b;
    double between(double upper, double lower, double c) const {
        return b.tforce(FrictionMemory<double>{{lower, upper}, {c}});
    }
    double width_below(double upper, double c, double target) const {
        double lo = 0, hi = upper;  // between(upper, w, c) falls from its value at 0 to 0 at `upper`
        for (int i = 0; i < 200 && hi - lo > 2 * eps * upper; ++i) {
            const double mid = (lo + hi) / 2;
            ((c * (between(upper, mid, 1)) > target) == (c > 0) ? lo : hi) = mid;
        }
        return (lo + hi) / 2;
    }
    // int_from^to (q0 + k u) ln v du, u = P(v) - P(from), as the exact back end's (scene_runner.cpp):
    // +-(G(hi) ln hi - int_lo^hi G(v)/v dv), G(v) = F(u(v)) - F(u(lo)), F(u) = q0 u + k u^2/2
    double log_work(double from, double to, double q0, double k) const {
        const double lo = std::min(from, to), hi = std::max(from, to);
        struct Data {
            const CompiledNormal* n;
            double from, q0, k, base;
            double u(double v) const {
                return v == from ? 0 : v > from ? n->between(v, from, 1) : -n->between(from, v, 1);
            }
            double F(double x) const { return q0 * x + k * x * x / 2; }
        } d{this, from, q0, k, 0};
        d.base = d.F(d.u(lo));
        gsl_function g;
        g.function = [](double v, void* p) {
            const auto* q = static_cast<const Data*>(p);
            return v > 0 ? (q->F(q->u(v)) - q->base) / v : 0.0;
        };
        g.params = &d;
        std::unique_ptr<gsl_integration_workspace, void (*)(gsl_integration_workspace*)> w(
            gsl_integration_workspace_alloc(200), gsl_integration_workspace_free);
        double inner = 0, error = 0;
        gsl_error_handler_t* old = gsl_set_error_handler_off();
        const int status = gsl_integration_qags(&g, lo, hi, 0, 1e-12, 200, w.get(), &inner, &error);
        gsl_set_error_handler(old);
        if (status != GSL_SUCCESS && status != GSL_EROUND)
            throw AdmissibilityError("the energy's integral over the widths did not converge");
        const double value = (d.F(d.u(hi)) - d.base) * std::log(hi) - inner;
        return from < to ? value : -value;
    }
};

// The contact length where P(a) = P: bracketed by doubling, then bisected to rounding.
double contact_at(const CompiledBackend& b, double P) {
    auto force = [&](double v) { return b.has_contact(v) ? b.force(v) : 0.0; };
    double lo = 0, hi = 1;
    for (int k = 0; force(hi) < P; ++k) {
        if (k > 200) throw AdmissibilityError("no contact length reaches the given force");
        lo = hi, hi *= 2;
    }
    for (int i = 0; i < 200 && hi - lo > 4 * eps * hi; ++i) (force((lo + hi) / 2) < P ? lo : hi) = (lo + hi) / 2;
    return (lo + hi) / 2;
}

using Solver = rt::History<double, CompiledNormal>;

// The length where an increasing function reaches `target` in [lo, hi], bisected to rounding.
double bisect(const std::function<double(double)>& value, double target, double lo, double hi) {
    if (value(hi) < target || value(lo) > target)
        throw AdmissibilityError("the given force is out of range for this contact");
    for (int i = 0; i < 200 && hi - lo > 4 * eps * hi; ++i) (value((lo + hi) / 2) < target ? lo : hi) = (lo + hi) / 2;
    return (lo + hi) / 2;
}

// A [[tangential]] step of the older form (load_history.hpp's HistoryInput): runtime/history.hpp's
// rule, a rising force from monotonic loading solved from the top as before, its slip length a - a*
// bisected on Q = f (P(a) - P(a*)).
void tangential_step(Solver& h, const CompiledBackend& b, double f, const HistoryInput& st) {
    const double a = h.state().a, P = h.state().P;
    if (st.tangential && !(*st.tangential < f * P))
        throw AdmissibilityError(slides_message(short_number(*st.tangential), short_number(f * P), short_number(f)));
    rt::older_tangential_step(h, st.stick, st.tangential, [&](double Q) {
        return a - bisect([&](double v) { return b.tforce(a, a - v, f); }, Q, 0, a);
    });
}

// Step n of the history: its end's contact, forces, checked (throws AdmissibilityError naming it);
// `part` in (0, 1]: only that part of its straight segment in (P, Q).
void take_step(Solver& h, const CompiledBackend& b, double friction, const HistoryInput& st, std::size_t n,
               double part = 1) {
    const std::string where = "step " + std::to_string(n + 1);
    try {
        if (st.tangential_step) return tangential_step(h, b, friction, st);
        const double a0 = h.state().a;
        if (n == 0 && !st.contact && !st.force) throw AdmissibilityError("the first step needs a normal load");
        double a1 = st.contact ? *st.contact : st.force ? contact_at(b, *st.force) : a0;
        if (!(a1 > 0)) throw AdmissibilityError("the contact length must be > 0");
        if (a1 != a0 && part == 1)
            if (const auto p = compiled_contact_problem(b, a1, 16, true)) throw AdmissibilityError(*p);
        double P1 = b.force(a1), Q1 = st.tangential ? *st.tangential : h.state().Q;
        if (part < 1) {  // a point of the segment: P and Q on the line, a where P(a) = P
            P1 = h.state().P + part * (P1 - h.state().P), Q1 = h.state().Q + part * (Q1 - h.state().Q);
            if (a1 != a0) a1 = contact_at(b, P1), P1 = b.force(a1);
        }
        if (!(std::abs(Q1) < friction * P1) && !(Q1 == 0 && friction == 0))
            throw AdmissibilityError(
                slides_message(short_number(Q1), short_number(friction * P1), short_number(friction)));
        h.step(a1, P1, Q1);
    } catch (const rt::HistoryRefusal& e) {
        throw AdmissibilityError(where + ": " + e.what());
    } catch (const AdmissibilityError& e) {
        throw AdmissibilityError(where + ": " + e.what());
    }
}

HistoryOutcome outcome(const rt::HistoryState<double>& s, const CompiledBackend& b) {
    HistoryOutcome o;
    o.a = s.a, o.P = s.P, o.Q = s.Q;
    s.memory(o.memory.width, o.memory.g);
    o.stick = s.slip ? s.slip->width : s.a;
    o.slip = s.slip ? s.slip->sign : 0;
    std::optional<std::pair<double, double>> stick;  // none after full slip (no contact of that width)
    if (o.stick > 0 && b.has_contact(o.stick)) stick = std::pair{b.frame_x0(o.stick), b.frame_x0(o.stick) + o.stick};
    for (const auto& z : rt::contact_zones(b.frame_x0(o.a), o.a, stick, o.slip))
        o.zones.push_back({z.stick, z.left, z.right, z.direction});
    return o;
}

}  // namespace

std::string slides_message(const std::string& Q, const std::string& fP, const std::string& friction) {
    return "Q = " + Q + " reaches f P = " + fP + " (friction " + friction +
           "): the punch slides, no stick zone holds it";
}

std::vector<HistoryOutcome> solve_history(const CompiledBackend& b, double friction, double compliance,
                                          const std::vector<HistoryInput>& steps, bool energy) {
    // comparisons some thousand ulps of the forces' scale: above the widths' bisection and the
    // rounding of many steps, so that a turning point reached again is erased
    const CompiledNormal normal{b};
    Solver history(normal, friction, 1e-12, energy);
    std::vector<HistoryOutcome> out;
    std::vector<rt::HistoryState<double>> states;
    for (std::size_t n = 0; n < steps.size(); ++n) {
        take_step(history, b, friction, steps[n], n);
        HistoryOutcome o = outcome(history.state(), b);
        if (steps[n].tangential_step) o.Q = b.tforce(o.memory);  // as the exact runner's, from the memory
        if (o.stick > 0 && o.stick < o.a && b.has_contact(o.stick))
            if (const auto p = compiled_contact_problem(b, o.stick, 16, false))
                throw AdmissibilityError("step " + std::to_string(n + 1) + ": " + *p);
        out.push_back(o);
        states.push_back(history.state());
    }
    const auto from = rt::closed_cycles(states, friction, 1e-9);
    for (std::size_t j = 0; j < out.size(); ++j)
        if (from[j] && energy) {
            out[j].cycle = *from[j];
            out[j].energy = compliance / M_PI * (states[j].work - states[*from[j]].work);
        }
    return out;
}

std::vector<HistoryOutcome> trace_history(const CompiledBackend& b, double friction,
                                          const std::vector<HistoryInput>& steps, int samples) {
    const CompiledNormal normal{b};
    Solver history(normal, friction, 1e-12);
    std::vector<HistoryOutcome> out;
    for (std::size_t n = 0; n < steps.size(); ++n) {
        for (int k = 1; n > 0 && k < samples; ++k) {  // each part from the step's start
            Solver part = history;
            take_step(part, b, friction, steps[n], n, double(k) / samples);
            out.push_back(outcome(part.state(), b));
        }
        take_step(history, b, friction, steps[n], n);
        out.push_back(outcome(history.state(), b));
    }
    return out;
}

}  // namespace punchline
