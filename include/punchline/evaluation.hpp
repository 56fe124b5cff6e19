// One field of a profile at many points, on the backend asked for: what `punchline eval` prints
// and what the Python module returns. The request is checked (field, backend, digits, values, the
// contact's admissibility) before any point is evaluated, so that an error leaves nothing half
// done; the result is a table of numbers, formatted by whoever shows it.
#pragma once

#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "punchline/compiled_backend.hpp"
#include "punchline/fields.hpp"
#include "punchline/material.hpp"
#include "punchline/mechanics.hpp"

namespace punchline {

// NAME=VALUE settings ("a=12.4", as `--set` takes them), checked against the profile's parameters
// and `a`; `extra`: the other names the caller accepts (astar, f, nu, ...). Throws UsageError.
ValueMap parse_sets(const Profile& p, const std::vector<std::string>& sets, const std::set<std::string>& extra = {});
// The names an evaluation accepts besides the profile's parameters and a.
const std::set<std::string>& evaluation_value_names();

// How to evaluate: the field (fields.hpp), the backend ("exact", "compiled", "quadrature"; "": compiled
// where digits <= 17, else exact), significant digits (-1: 20 exact, 17 compiled), the quadrature
// tolerance (-1: its default) and the plane of the stresses ("strain" or "stress").
struct EvalSettings {
    std::string field, backend, plane = "strain";
    int digits = -1;
    double tol = -1;
};
// Checks the settings on their own (before a profile is read); the field's spec. Throws UsageError.
const FieldSpec& check_settings(const EvalSettings& s);

// The points: one number each (s, a, x or a*), or x, z pairs for the fields in the body. The
// compiled backends read the doubles; the exact backend the exact values where given (the decimals
// a user typed), else each double's shortest decimal (what it prints as).
struct EvalPoints {
    std::vector<double> x, z;
    std::vector<GiNaC::numeric> exact_x, exact_z;
    size_t size() const { return x.size(); }
};

// A field's values: `columns` (the CSV's output columns, fields.cpp) by `rows`, row-major; from the
// exact backend also as text with the digits asked for ("inf" where the field is infinite).
struct EvalTable {
    std::vector<std::string> columns;
    size_t rows = 0;
    std::vector<double> values;
    std::vector<std::string> text;  // empty from a compiled backend
    double at(size_t row, size_t column) const { return values[row * columns.size() + column]; }
};

// The contacts already found admissible: a caller that evaluates one profile many times (the
// Python module) checks each (parameter values, a) once. The check is a pure function of them.
class AdmissibleContacts {
public:
    bool contains(const std::string& key) const;
    void add(const std::string& key);

private:
    mutable std::mutex m_;
    std::set<std::string> keys_;
};

class Evaluation {
public:
    // Derives the profile at `values` (parse_sets) and checks its contact (unless `known` has it);
    // throws UsageError, AdmissibilityError (also for points out of range: z >= 0, a* > a).
    // `memory`: the state of friction of a load history (friction.hpp), in place of astar and f.
    Evaluation(const Profile& p, const ValueMap& values, const EvalSettings& s, EvalPoints points,
               AdmissibleContacts* known = nullptr,
               std::optional<FrictionMemory<GiNaC::numeric>> memory = std::nullopt);
    ~Evaluation();

    // The compiled backend of the request (quadrature: at tolerance tol, -1 its default), or null
    // for the exact one (asked for, or no compiler where the kernels are not built in: a warning).
    std::unique_ptr<CompiledBackend> compiled(double tol);
    // The field at every point on `cb` (null: the exact backend), on all cores where it can.
    EvalTable table(const CompiledBackend* cb);
    // where the contact lies at the request's a: x0 < x < x0 + a (punch frame)
    std::pair<double, double> contact();
    // The points back, for a caller that returns them beside the values (without a copy); the
    // evaluation has none after.
    EvalPoints take_points() { return std::move(points_); }

private:
    bool is_point_field() const;
    GiNaC::numeric need(const std::string& name) const;
    Tangential tangential() const;
    // the memory the fields read: the one given, else monotonic loading to astar with f (`required`:
    // for a field that needs a tangential load), else none
    FrictionMemory<GiNaC::numeric> friction_state(bool required) const;
    GiNaC::numeric coupling() const;
    Plane plane() const;
    GiNaC::numeric exact(size_t i, bool second) const;
    void check_admissible(AdmissibleContacts* known);
    std::string contact_key(const GiNaC::numeric& a) const;
    void compiled_displacements(const CompiledBackend& cb, EvalTable& t) const;
    void compiled_points(const CompiledBackend& cb, EvalTable& t) const;
    void compiled_scalars(const CompiledBackend& cb, EvalTable& t) const;
    void exact_rows(EvalTable& t);
    void retake_non_finite(EvalTable& t);

    const EvalSettings s_;
    const FieldSpec& spec_;
    const std::string f_;
    EvalPoints points_;
    const Profile p_;
    const bool compiled_;
    const int digits_, shown_;
    const ValueMap values_;
    Derivation d_;
    ExactBackend backend_;
    ExactMechanics mech_;
    std::vector<std::unique_ptr<QuadratureRoutes>> routes_;  // the derivations the quadrature backends use
    std::optional<FrictionMemory<GiNaC::numeric>> memory_;
};

}  // namespace punchline
