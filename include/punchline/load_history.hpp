// A load history of straight segments in (P, Q) solved on the compiled kernels in double precision:
// runtime/history.hpp's rules (theory.md §12), the one solver the scenes run with GiNaC numbers, here
// with the compiled normal problem. Sweeps and the Python module read it.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "punchline/friction.hpp"

namespace punchline {

class CompiledBackend;

// One step: the normal load (a contact length or a force), the tangential force, or both; omitted
// means unchanged. The first step needs a normal load.
struct HistoryInput {
    std::optional<double> contact, force, tangential;
    // A [[tangential]] step of the older scene form (scene.hpp) instead: `stick` (monotonic loading to
    // stick length a*) or `tangential`, which rising from monotonic loading is the monotonic solution
    // (its stick length solved from the top, as before the history) and otherwise follows the rules.
    bool tangential_step = false;
    std::optional<double> stick;
};

// The refusal of a tangential force the contact cannot hold, |Q| >= f P, the numbers as printed.
std::string slides_message(const std::string& Q, const std::string& fP, const std::string& friction);

// A zone of the contact at a step's end: stick, or slip in `direction` (the sign of q there).
struct HistoryZone {
    bool stick;
    double x_left, x_right;
    int direction;
};

// The state after a step.
struct HistoryOutcome {
    double a = 0, P = 0, Q = 0;
    FrictionMemory<double> memory;
    double stick = 0;                  // the stick zone's width (the whole contact where nothing slipped)
    int slip = 0;                      // the last slip's direction, 0: the step ended without slip
    std::vector<HistoryZone> zones;    // the stick zone and the slip zones, left to right
    std::optional<std::size_t> cycle;  // the earlier step (0-based) whose state this one is again
    double energy = 0;                 // with `cycle`: the energy dissipated over the cycle (theory.md §12)
};

// The history's steps in order; throws AdmissibilityError naming the step (1-based) where a step is
// refused (|Q| >= f P, a receding contact the theory does not cover) or a contact is not admissible.
// `energy`: track the work for the cycles' energies (a quadrature per front).
std::vector<HistoryOutcome> solve_history(const CompiledBackend& b, double friction, double compliance,
                                          const std::vector<HistoryInput>& steps, bool energy);

// The same path sampled: `samples` states along each step's straight segment (the last its end),
// each the solution of that part of the segment (for drawing the Q-delta loop).
std::vector<HistoryOutcome> trace_history(const CompiledBackend& b, double friction,
                                          const std::vector<HistoryInput>& steps, int samples);

}  // namespace punchline
