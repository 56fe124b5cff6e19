// The LaTeX export: closed forms as a paper prints them. A print context of our own (print_paper,
// derived from GiNaC's print_latex, so the engine's functions keep their LaTeX printers) writes
// rational powers as a^{3/2} and imaginary coefficients as \frac{i}{2}; long terms are broken
// over lines at the sums inside them, so that a standalone document fits the page.
#pragma once

#include <ginac/ginac.h>

#include <string>
#include <vector>

namespace punchline {

// e in LaTeX, on one line.
std::string paper_latex(const GiNaC::ex& e);

// e in LaTeX as lines that concatenate to e's LaTeX, each within `width` (the estimated width of a
// line in characters) where e can be broken: at its summands (with their signs) and inside a
// factor's sum (between \Big( and \Big)), as many pieces on a line as fit.
std::vector<std::string> paper_latex_lines(const GiNaC::ex& e, double width);

// The estimated printed width of a LaTeX formula, in characters (a fraction as wide as its wider
// part, scripts at 70%, a command as one glyph).
double latex_width(const std::string& latex);

}  // namespace punchline
