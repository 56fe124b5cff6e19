// The `compiled` back end: generated C++ kernels in double precision (codegen.hpp), same fields
// and frame rules as the exact back end.
#pragma once

#include <array>
#include <complex>
#include <map>
#include <mutex>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "punchline/codegen.hpp"
#include "punchline/exact_backend.hpp"
#include "punchline/friction.hpp"

namespace punchline_runtime {
struct Growth;
struct LaneLoops;
}  // namespace punchline_runtime

namespace punchline {

class CompiledBackend {
public:
    // `d` must outlive the backend.
    // Generates (or finds in the cache, or built in) the kernels for `fields`. For a 'solve'
    // profile the unknown is solved per contact length in double (Illinois false position on
    // K_left - K_right), and p'(s) takes the implicit derivative through it.
    // `same_kernels`: a backend of the same derivation and fields whose kernels this one shares
    // (other parameter values: a sweep's points), instead of finding them again (~0.5 ms).
    CompiledBackend(Derivation& d, const ValueMap& values, std::vector<FieldKind> fields,
                    const CompiledBackend* same_kernels = nullptr);

    double dforce(double s) const;
    double force(double a) const;
    std::pair<double, double> edge_factors(double a) const;
    // Punch frame; 0 outside, inf at a square edge. Within 1e-3 a of a smooth edge the closed form
    // cancels (its 1/sqrt terms sum to a sqrt): there the pressure is the superposition of the
    // flat punches that the contact grew through, p = int p'(s) p_flat(s, x) ds over the last
    // widths s, which has no cancellation (theory.md §2).
    double pressure_at(double a, double x) const;
    // The same at n points of one contact length: the set-up once, the points where the closed
    // form holds through the block kernel, those of other routes one by one (pressure_at is a
    // block of one). Thread-safe; no allocation. `nodes`: the points are a quadrature's
    // (runtime/routes_double.hpp's PressureLine::nodes)
    void pressure_line(double a, const double* x, double* out, size_t n, bool nodes = false) const;
    std::complex<double> potential_at(double a, std::complex<double> w) const;
    std::complex<double> dpotential_at(double a, std::complex<double> w) const;
    double contact_length() const;
    // a contact of this length exists (as ExactBackend::has_contact: a 'solve' profile's interval
    // is open there)
    bool has_contact(double len) const;
    // the left contact edge x0(a) in the punch frame, and a 'solve' profile's unknown at a
    double frame_x0(double a) const;
    double unknown(double a) const { return solve_unknown(a); }

    // Potentials at w off the contact segment (punch frame); within 1e-3 a of a smooth edge by
    // the growth superposition, like the pressure.

    // Mechanics on the compiled fields (theory.md §6, §7), as in ExactMechanics.
    double traction_at(double a, double astar, double f, double x) const;
    void traction_line(double a, double astar, double f, const double* x, double* out, size_t n) const;
    // Q = f (P(a) - P(a*)); within 5% of a* = a the growth from a* to a, integrated directly
    double tforce(double a, double astar, double f) const;
    // The same under any load history's memory (friction.hpp): the sums of its pieces
    void traction_line(const FrictionMemory<double>& m, const double* x, double* out, size_t n) const;
    double tforce(const FrictionMemory<double>& m) const;
    void uz_line(double a, const FrictionMemory<double>& m, double beta, const double* x, size_t n, double xref,
                 double* out) const;
    void ux_line(double a, const FrictionMemory<double>& m, double beta, const double* x, size_t n, double xref,
                 double* out) const;
    void stress_line(double a, const FrictionMemory<double>& m, const double* x, const double* z, size_t n, double nu,
                     bool plane_strain, double* out) const;
    // Surface displacements along a line relative to xref, as ExactMechanics::uz_line / ux_line:
    // uz = u(a) + beta A f (F(a) - F(a*)), ux = f (u(a) - u(a*)) - beta A F(a) (f = 0: no
    // tangential load; beta: Dundurs' coupling). Inside the contact u follows the profile (the
    // gap relation), outside it is int -2A Im phi(t) dt marched out from each edge.
    std::vector<double> uz_line(double a, double astar, double f, double beta, const std::vector<double>& xs,
                                double xref) const;
    std::vector<double> ux_line(double a, double astar, double f, double beta, const std::vector<double>& xs,
                                double xref) const;
    // The separation beyond the contact at n points x outside it (punch frame), as admissibility.hpp's
    // separation(): (uz(a,x) - uz(a,xL)) + (z(x) - z(xL)), > 0 where the surface stays below the punch.
    void separation_line(double a, const double* x, size_t n, double* out) const;
    // the same at n points into out (no allocation inside the contact)
    void uz_line(double a, double astar, double f, double beta, const double* x, size_t n, double xref,
                 double* out) const;
    void ux_line(double a, double astar, double f, double beta, const double* x, size_t n, double xref,
                 double* out) const;
    // F(len, x) = int_xL^x p(len, t) dt, the force left of each x
    std::vector<double> cumulative_force(double len, const std::vector<double>& xs) const;
    // sigma_x, sigma_z, tau_xz, von Mises at x + i z; f = 0 for no tangential load
    std::array<double, 4> stress_at(double a, double astar, double f, double x, double z, double nu,
                                    bool plane_strain) const;
    // the same at n points x + i z, out[4 i .. 4 i + 3]: the potentials by block kernels
    void stress_line(double a, double astar, double f, const double* x, const double* z, size_t n, double nu,
                     bool plane_strain, double* out) const;
    // phi(a, w) (or phi') at n points, each by its route (exact, growth, closed form in blocks)
    void potential_line(double a, const std::complex<double>* w, std::complex<double>* out, size_t n,
                        bool derivative) const;
    // both at once (either may be null): one block kernel computes what they share. `nodes`: the
    // points are a quadrature's (runtime/routes_double.hpp's PotentialLine::nodes)
    void potentials_line(double a, const std::complex<double>* w, std::complex<double>* phi, std::complex<double>* dphi,
                         size_t n, bool nodes = false) const;

    const KernelLibrary& library() const { return *lib_; }
    const Derivation& derivation() const { return *derivation_; }

private:
    // A 'solve' profile just past the contact length where its solve interval opens (the contact
    // grows from there): its closed forms cancel like ((a - start)/a)^-2 in double, and it has no
    // growth route (its frame is not linear in a). Within 5% of the start the fields come from the
    // exact back end at 20 digits instead (~0.5 ms a value), one evaluation at a time: GiNaC and
    // CLN are not thread-safe.
    bool near_solve_start(double a) const { return solve_start_ && a - *solve_start_ < 0.05 * a; }
    // Without a growth route, points within radius * a of a smooth edge, where the closed forms
    // cancel: the exact back end's values there (pressure: 1e-3, potentials: 1e-2).
    bool near_smooth_edge_without_growth(double a, double x0, std::complex<double> w, double radius) const;
    bool potential_needs_exact(double a, double x0, std::complex<double> w) const;  // x0: the frame at a
    // f(exact back end) under the lock, returning doubles (converted inside f, still under it)
    template <class F>
    auto exact(const F& f) const;
    std::optional<double> solve_start_;
    Derivation* derivation_ = nullptr;
    ValueMap values_;
    mutable std::unique_ptr<ExactBackend> exact_;
    // The kernels' inputs at contact length a: the parameters, and for a 'solve' profile the
    // unknown solved at a (cached per a; the cache is shared by threads, under a lock).
    struct Inputs {
        std::vector<double> own;  // parameters + unknown (solve profiles)
        const double* fixed;      // the parameters otherwise
        const double* get() const { return own.empty() ? fixed : own.data(); }
    };
    Inputs at(double a) const;
    double solve_unknown(double a) const;
    bool solve_ = false;
    bool left_square_ = true, right_square_ = false;  // the profile's edges
    mutable std::mutex roots_mutex_;
    mutable std::map<double, double> roots_;
    using Scalar = double (*)(const double*, double);
    Scalar residual_ = nullptr, solve_lo_ = nullptr, solve_hi_ = nullptr, force_du_ = nullptr, residual_da_ = nullptr,
           residual_du_ = nullptr;
    // the fields as runtime/mechanics_double.hpp reads them (traction, tforce, displacements)
    struct MechanicsFields;
    // where the pressure has kinks (a rounding starts): local positions r0 + r1 a + r2 u (u the
    // unknown), from the gap's gates; `kinks_linear_` false: not of that form (then the exact
    // back end gives them)
    std::vector<std::array<double, 3>> kink_lines_;
    bool kinks_linear_ = true;
    std::vector<double> pressure_kinks(double a) const;  // local positions in (0, a)
    double compliance_ = 0;                              // A
    // the potential (or its derivative) by whichever route holds at (a, w): exact, growth, closed form
    std::complex<double> potential_value(double a, std::complex<double> w, bool derivative) const;
    // the growth route's data (runtime/growth_double.hpp): when the frame x0(a) = alpha + beta a
    // is linear in a and the punch keeps its shape (the route needs both)
    std::shared_ptr<const punchline_runtime::Growth> growth_;
    // the growth routes' density p'(origin + sigma): the kernel of p'(start + sigma) for the
    // width where the growth starts (exact offsets right at the start), else p'(s)
    double growth_density(double sigma) const;
    void growth_densities(const double* sigma, double* out, size_t n) const;  // one block call
    // the density as the growth routes take it: one offset, or a quadrature rule's in one call
    struct Density {
        const CompiledBackend* b;
        double operator()(double sigma) const { return b->growth_density(sigma); }
        void operator()(const double* sigma, double* out, size_t n) const { b->growth_densities(sigma, out, n); }
    };
    std::vector<double> P_;
    std::optional<double> a_;
    std::shared_ptr<const KernelLibrary> lib_;  // shared with the backends made `same_kernels`
    // resolved once (dlsym takes a lock: per-call look-ups would serialise the threads)
    using Point = double (*)(const double*, double, double);
    using Complex = void (*)(const double*, double, double, double, double*);
    Scalar frame_ = nullptr, force_ = nullptr, dforce_ = nullptr, edge_left_ = nullptr, edge_right_ = nullptr;
    Scalar from_start_ = nullptr;  // p'(start + sigma) for the growth's own start, if generated
    Point pressure_ = nullptr, gap_ = nullptr;
    // block kernels (kernel_generator.hpp), null in libraries generated before them
    using Block = void (*)(const double*, double, const double*, double*, long);
    Block pressure_block_ = nullptr, gap_block_ = nullptr;
    // the kernel module's loops around the block kernels, at its SIMD set (null: libpunchline's own)
    bool (*shift_outside_)(const double*, double, double, double, double*, long) = nullptr;
    bool (*any_nan_)(const double*, long) = nullptr;
    bool (*coulomb_)(const double*, const double*, double, double*, long) = nullptr;
    void (*chebyshev_)(const double*, long, double, double, const double*, double*, long) = nullptr;
    punchline_runtime::LaneLoops lane_loops() const;  // these, or libpunchline's own where null
    using DensityBlock = void (*)(const double*, const double*, double*, long);  // pl_dforce_block alike
    DensityBlock dforce_block_ = nullptr, from_start_block_ = nullptr;
    using Block2 = void (*)(const double*, double, const double*, const double*, double*, long);
    Block2 potential_block_ = nullptr, dpotential_block_ = nullptr, potentials_block_ = nullptr;
    std::complex<double> exact_potential(double a, std::complex<double> w, bool derivative) const;
    Complex potential_ = nullptr, dpotential_ = nullptr;
};

// The quadrature backend's set-up: the profile derived by its quadrature routes (Routes::quadrature:
// every term but the flat punches integrated from its slope, in double precision, with breakpoints
// where a rounding starts), its tolerance (default 1e-10) a kernel input, for a CompiledBackend
// over `derivation` and `values`. The closed forms are not used: an independent evaluation, and
// the speed-accuracy trade of the tolerance.
struct QuadratureRoutes {
    QuadratureRoutes(const Profile& p, const ValueMap& values, std::optional<double> tol);
    Derivation derivation;
    ValueMap values;
};

}  // namespace punchline
