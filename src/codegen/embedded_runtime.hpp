// The runtime sources as text (generated at build time by tools/embed_text.py), pasted into
// exported code: cauchy_double.hpp and hyp2f1_arb.hpp into C++ headers, cauchy_numpy.py into
// Python modules.
#pragma once

namespace punchline::embedded {
extern const char* const cauchy_double_text;
extern const char* const hyp2f1_arb_text;
extern const char* const cauchy_numpy_text;
}  // namespace punchline::embedded
