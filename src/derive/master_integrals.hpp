// theory.md §3: the master integrals to which every polynomial profile piece reduces,
// as exact GiNaC expressions (substitution t = v sin^2(theta), theta0 = arcsin sqrt(b/v)).
#pragma once

#include <ginac/ginac.h>

namespace punchline::detail {

// W_m = int_theta0^{pi/2} sin^{2m} = ((2m-1)/(2m)) W_{m-1} + sin^{2m-1} cos / (2m),  W_0 = arccos sqrt(b/v)
GiNaC::ex wallis(int m, const GiNaC::ex& b, const GiNaC::ex& v);
// J_k(v) = int_b^v x^{k+1/2} (v - x)^{-1/2} dx = 2 v^{k+1} W_{k+1}
GiNaC::ex abel_moment(int k, const GiNaC::ex& b, const GiNaC::ex& v);
// int_b^a t^k / sqrt(t (a - t)) dt = 2 a^k W_k   (the edge-factor integral)
GiNaC::ex edge_moment(int k, const GiNaC::ex& b, const GiNaC::ex& a);

}  // namespace punchline::detail
