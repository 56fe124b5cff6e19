// Whether a derived solution is a contact solution at contact length a (theory.md §2, §6):
// p'(s) >= 0 on (0, a) (contact and Coulomb's inequalities), p >= 0 in the contact, and the
// separation condition outside it: the deformed surface stays below the punch,
// (uz(a,x) - uz(a,xL)) + (z(x) - z(xL)) > 0 (zero inside by the gap relation).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "punchline/mechanics.hpp"

namespace punchline {

struct AdmissibilityReport {
    int dforce_points = 0, pressure_points = 0, separation_points = 0;
    std::string summary() const;
};

// The separation beyond the contact, (uz(a,x) - uz(a,xL)) + (z(x) - z(xL)) at each x (punch
// frame, outside the contact), z the profile continued beyond the edges: > 0 where the deformed
// surface stays below the punch. To about 10 digits (it serves a sign test).
std::vector<GiNaC::numeric> separation(ExactBackend& b, const GiNaC::numeric& a, const std::vector<GiNaC::numeric>& xs);

// Sampled checks; throws AdmissibilityError saying what fails and where.
AdmissibilityReport check_contact(ExactBackend& b, const GiNaC::numeric& a, int samples = 32);
class CompiledBackend;
// The same sampled checks on a compiled backend in double precision, for jobs that run contacts on
// all cores (a sweep's points: GiNaC is not thread-safe). `contact`: all of them, as check_contact;
// else p'(s) >= 0 and P > 0 only, as at a stick length. The limit condition of 'edges smooth smooth'
// (no unknown) holds where |K_left - K_right| <= 1e-8 P / sqrt(a) (an edge factor's natural unit);
// a value that is not finite fails (a formula term outside its domain). Returns what fails and
// where, or nullopt.
std::optional<std::string> compiled_contact_problem(const CompiledBackend& b, double a, int samples, bool contact);

// `punchline check`: the profile at `values`, checked at each contact length in turn (17 digits).
std::vector<AdmissibilityReport> check_lengths(const Profile& p, const ValueMap& values,
                                               const std::vector<GiNaC::numeric>& lengths, int samples);

}  // namespace punchline
