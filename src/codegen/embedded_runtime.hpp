// The runtime sources as text (generated at build time by tools/embed_text.py), pasted into
// exported code: simd_double.hpp (SIMD lanes of the real block kernels), cauchy.hpp + cauchy_double.hpp,
// hyp2f1_arb.hpp (closed forms with 2F1), limit_root.hpp
// ('solve' profiles), gauss_legendre.hpp, growth_double.hpp and routes_double.hpp (the routes),
// stresses.hpp (the stresses from the potentials), panels_double.hpp + march.hpp + mechanics_double.hpp
// (traction, displacements), slope_double.hpp (the slope integrals of formula terms) into C++ headers;
// cauchy_numpy.py, limit_root.py, growth_numpy.py, coulomb_numpy.py, stresses_numpy.py and
// mechanics_numpy.py into Python modules.
#pragma once

namespace punchline::embedded {
extern const char* const simd_double_text;
extern const char* const cauchy_double_text;
extern const char* const hyp2f1_arb_text;
extern const char* const cauchy_numpy_text;
extern const char* const limit_root_text;
extern const char* const limit_root_py_text;
extern const char* const gauss_legendre_text;
extern const char* const growth_double_text;
extern const char* const routes_double_text;
extern const char* const coulomb_text;
extern const char* const coulomb_numpy_text;
extern const char* const stresses_text;
extern const char* const mechanics_double_text;
extern const char* const stresses_numpy_text;
extern const char* const growth_numpy_text;
extern const char* const mechanics_numpy_text;
extern const char* const slope_double_text;
}  // namespace punchline::embedded
