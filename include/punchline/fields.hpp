// The fields a user asks for (`eval --field`, a scene's outputs): one list, each with its CSV
// columns and the derived closed forms it evaluates. Every field is on every back end.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "punchline/derivation.hpp"

namespace punchline {

// Resource limits, checked before any work: points of one evaluation (NumPy arrays from Python hold
// about 40 bytes a point), points that the command line and scenes list (each an exact number until
// it is printed: about 350 bytes a point on a line and 650 on a grid, so 3.5-6.5 GB at the limit),
// and digits.
constexpr std::size_t max_points = 100000000;
constexpr std::size_t max_listed_points = 10000000;
constexpr int max_digits = 2000;

// `count` equally spaced exact values from lo to hi (the points of a line: eval's LO:HI:N, a
// scene's [from, to, count]); count 1: lo alone.
std::vector<GiNaC::numeric> equally_spaced(const GiNaC::numeric& lo, const GiNaC::numeric& hi, long count);

struct FieldSpec {
    std::string name;
    bool point;                           // items are x:z pairs (a point in the body), else one number each
    std::string inputs, outputs;          // CSV columns: what an item is, what is computed
    std::vector<FieldKind> closed_forms;  // what it evaluates (kernels of the compiled back end)
    bool scene_output;                    // may be a scene's [[output]]
};

const std::vector<FieldSpec>& field_specs();
const FieldSpec* find_field(const std::string& name);      // nullptr if there is no such field
std::string field_names(bool scene_outputs_only = false);  // "a, b, c" for messages and help

// The closed forms the admissibility checks use (p'(s) >= 0, p >= 0, separation, the limit
// conditions): a job that checks its contact needs these besides its fields'.
const std::vector<FieldKind>& admissibility_closed_forms();

}  // namespace punchline
