// `import punchline`: profiles, their closed forms and their fields from Python, with NumPy arrays.
// A thin layer over the library: every request goes through the code the CLI runs (Evaluation,
// derivation_text, export_closed_forms, check_contact, run_scene), so the two cannot disagree.
// The engine's symbolic side (GiNaC) is not thread-safe: one request at a time holds engine_mutex,
// with the GIL released so that other Python threads run while it works, and Ctrl-C stops it.
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <condition_variable>
#include <cmath>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "punchline/admissibility.hpp"
#include "punchline/codegen.hpp"
#include "punchline/derivation.hpp"
#include "punchline/errors.hpp"
#include "punchline/evaluation.hpp"
#include "punchline/fields.hpp"
#include "punchline/load_history.hpp"
#include "punchline/number_format.hpp"
#include "punchline/output.hpp"
#include "punchline/profile.hpp"
#include "punchline/scene.hpp"

namespace py = pybind11;
using namespace punchline;

namespace {

std::mutex engine_mutex;
std::vector<std::string> pending_warnings;  // the engine's warnings, held by engine_mutex

void keep_warning(const std::string& message) { pending_warnings.push_back(message); }

// Runs f with the GIL released and the engine held (the C++ side touches no Python object), then
// gives its warnings to Python's warnings module as punchline.Warning. f runs on a worker thread
// while this one looks for signals every 50 ms: Ctrl-C asks the engine to stop at its next point
// (request_interrupt) and raises KeyboardInterrupt once it has.
template <class F>
auto engine(F&& f) {
    std::optional<decltype(f())> result;
    std::exception_ptr failure;
    std::vector<std::string> warnings;
    PyObject *type = nullptr, *value = nullptr, *trace = nullptr;  // the signal handler's exception
    {
        py::gil_scoped_release unlocked;
        const std::lock_guard<std::mutex> held(engine_mutex);
        pending_warnings.clear();
        request_interrupt(false);
        std::mutex m;
        std::condition_variable finished;
        bool done = false;
        std::thread worker([&] {
            try {
                result.emplace(f());
            } catch (...) {
                failure = std::current_exception();
            }
            const std::lock_guard<std::mutex> lock(m);
            done = true;
            finished.notify_one();
        });
        std::unique_lock<std::mutex> lock(m);
        while (!finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; }))
            if (!type) {
                const py::gil_scoped_acquire python;
                if (PyErr_CheckSignals() != 0) PyErr_Fetch(&type, &value, &trace), request_interrupt(true);
            }
        lock.unlock();
        worker.join();
        request_interrupt(false);
        warnings.swap(pending_warnings);
    }
    if (type) {
        PyErr_Restore(type, value, trace);
        throw py::error_already_set();
    }
    if (failure) std::rethrow_exception(failure);
    const py::object warn = py::module_::import("warnings").attr("warn");
    for (const std::string& w : warnings) warn(w, py::module_::import("punchline").attr("Warning"), 2);
    return std::move(*result);
}

// The exception classes, written in Python so that they carry attributes and subclass the builtins.
const char* exceptions_source = R"(
class Error(Exception):
    """Base class of punchline's errors; str(e) is the message the command line prints."""

class UsageError(Error, ValueError):
    """A bad request: an unknown field or parameter, a value out of range."""

class ProfileError(Error):
    """A bad profile: .file, .line and .column say where, .message what."""
    def __init__(self, text, file, line, column, message):
        super().__init__(text)
        self.file, self.line, self.column, self.message = file, line, column, message

class NotAdmissible(Error):
    """A well-formed profile that is not a contact solution for the request."""

class OutputError(Error, OSError):
    """An output (or the kernel cache) could not be written."""

class CompileError(Error):
    """The run-time kernels could not be generated or compiled."""

class Warning(UserWarning):
    """What the command line prints as 'punchline: warning: ...' (a fallback taken, an approximation)."""
)";

void raise(const char* cls, const std::string& message) {
    PyErr_SetObject(py::module_::import("punchline").attr(cls).ptr(), py::str(message).ptr());
}

void translate(std::exception_ptr p) {
    try {
        std::rethrow_exception(p);
    } catch (const ProfileError& e) {
        const py::object err =
            py::module_::import("punchline")
                .attr("ProfileError")(e.what(), e.where().file, e.where().line, e.where().column, e.message());
        PyErr_SetObject(err.get_type().ptr(), err.ptr());
    } catch (const UsageError& e) {
        raise("UsageError", e.what());
    } catch (const AdmissibilityError& e) {
        raise("NotAdmissible", e.what());
    } catch (const OutputError& e) {
        raise("OutputError", e.what());
    } catch (const CompileError& e) {
        raise("CompileError", e.what());
    } catch (const std::filesystem::filesystem_error& e) {
        raise("OutputError", filesystem_message(e));
    } catch (const Interrupted&) {
        PyErr_SetNone(PyExc_KeyboardInterrupt);
    }
}

// A Python value as the CLI's --set text: a float as its shortest decimal (12.4 is 62/5, as typed).
std::string value_text(const std::string& name, const py::handle& v) {
    if (py::isinstance<py::bool_>(v)) throw UsageError("bad value of " + name + ": a number, not a bool");
    if (py::isinstance<py::int_>(v)) return py::str(v);
    if (py::isinstance<py::float_>(v)) return shortest_text(v.cast<double>());
    if (py::isinstance<py::str>(v)) return v.cast<std::string>();
    throw UsageError("bad value of " + name + ": a number (int, float or decimal text)");
}

std::vector<std::string> sets_of(const py::dict& values) {
    std::vector<std::string> sets;
    for (const auto& [k, v] : values) {
        const std::string name = py::str(k);
        sets.push_back(name + "=" + value_text(name, v));
    }
    return sets;
}

// A profile as Python holds it: the parsed file (derivations are made per request, at its values).
struct PyProfile {
    Profile p;
    std::shared_ptr<AdmissibleContacts> admissible = std::make_shared<AdmissibleContacts>();  // checked once

    py::dict parameters() const {
        py::dict d;
        for (const ParamDecl& q : p.params) d[py::str(q.name)] = q.value.to_double();
        return d;
    }

    // derive's and export's text comes from a fresh generator process (kept_text): the same bytes
    // on every call, where this process's GiNaC orders terms by the symbols made before
    TextRequest text_request(TextRequest::Kind kind, const std::vector<std::string>& sets) const {
        TextRequest r;
        r.kind = kind, r.sets = sets, r.file = p.file, r.profile_text = p.text;
        return r;
    }

    py::dict derive(const py::dict& values) const {
        const std::vector<std::string> sets = sets_of(values);
        TextRequest text = text_request(TextRequest::Kind::derive, sets),
                    latex = text_request(TextRequest::Kind::export_, sets), json = latex;
        latex.exported.to = "latex", json.exported.to = "json";
        const auto texts = engine([&] {
            return std::array<std::string, 3>{kept_text(text), kept_text(latex), kept_text(json)};
        });
        py::dict out;
        out["text"] = texts[0];
        out["latex"] = texts[1];
        out["json"] = py::module_::import("json").attr("loads")(texts[2]);
        return out;
    }

    std::string export_text(const std::string& to, const std::vector<std::string>& fields,
                            const std::string& name_space, bool standalone, const py::dict& values) const {
        TextRequest r = text_request(TextRequest::Kind::export_, sets_of(values));
        r.exported = {to, fields, name_space, standalone};
        return engine([&] { return kept_text(r); });
    }

    std::vector<std::string> check(const std::vector<double>& lengths, int samples, const py::dict& values) const {
        if (lengths.empty()) throw UsageError("check needs at least one contact length");
        if (samples < 4 || samples > 100000) throw UsageError("samples must be from 4 to 100000");
        for (const double a : lengths)
            if (!(a > 0 && std::isfinite(a)))
                throw UsageError("check: a contact length must be > 0, not " + shortest_text(a));
        const std::vector<std::string> sets = sets_of(values);
        return engine([&] {  // (GiNaC numbers too are made inside: the engine is not thread-safe)
            std::vector<GiNaC::numeric> exact;
            for (const double a : lengths) exact.push_back(shortest_decimal(a));
            std::vector<std::string> summaries;
            for (const AdmissibilityReport& r : check_lengths(p, parse_sets(p, sets), exact, samples))
                summaries.push_back(r.summary());
            return summaries;
        });
    }

    py::dict eval(const std::string& field, const py::object& at, const py::object& backend, const py::object& digits,
                  const py::object& tol, const std::string& plane, const py::object& memory,
                  const py::dict& values) const;
};

py::dict evaluate(const PyProfile& prof, const py::object& at, const EvalSettings& s,
                  const std::vector<std::string>& sets, const std::optional<FrictionMemory<double>>& memory);

EvalSettings settings_of(const std::string& field, const py::object& backend, const py::object& digits,
                         const py::object& tol, const std::string& plane) {
    if (!backend.is_none() && !py::isinstance<py::str>(backend))
        throw UsageError("backend must be 'compiled', 'exact' or 'quadrature'");
    if (!digits.is_none() && (!py::isinstance<py::int_>(digits) || py::isinstance<py::bool_>(digits)))
        throw UsageError("digits must be an int");
    if (!tol.is_none() && !py::isinstance<py::float_>(tol) && !py::isinstance<py::int_>(tol))
        throw UsageError("tol must be a float");
    EvalSettings s{field, backend.is_none() ? "" : backend.cast<std::string>(), plane,
                   digits.is_none() ? -1 : digits.cast<int>(), tol.is_none() ? -1 : tol.cast<double>()};
    if (!digits.is_none() && s.digits == -1) throw UsageError("digits must be between 1 and 2000");
    if (!tol.is_none() && s.tol == -1) throw UsageError("tol must be from 1e-16 to 1e-2");
    check_settings(s);
    return s;
}

// The points of `at` (any array shape): real numbers, or complex x + i z for a field in the body.
EvalPoints points_of(const FieldSpec& spec, const py::array& any) {
    const bool complex = any.dtype().kind() == 'c';
    if (spec.point && !complex)
        throw UsageError(spec.name + " is a field in the body: at = x + 1j*z, complex points with z < 0");
    if (!spec.point && complex) throw UsageError(spec.name + " takes real points (" + spec.inputs + ")");
    EvalPoints pts;
    if (complex) {
        const auto w = py::array_t<std::complex<double>, py::array::c_style | py::array::forcecast>(any);
        const auto* d = w.data();
        for (py::ssize_t i = 0; i < w.size(); ++i) pts.x.push_back(d[i].real()), pts.z.push_back(d[i].imag());
    } else {
        const auto x = py::array_t<double, py::array::c_style | py::array::forcecast>(any);
        pts.x.assign(x.data(), x.data() + x.size());
    }
    return pts;
}

// An array of `shape` over column `column` of a row-major table of `width` columns, owning it.
py::array_t<double> owned_array(std::shared_ptr<std::vector<double>> table, const std::vector<py::ssize_t>& shape,
                                size_t width, size_t column) {
    std::vector<py::ssize_t> strides(shape.size());
    for (size_t k = shape.size(), step = width * sizeof(double); k-- > 0; step *= size_t(shape[k]))
        strides[k] = py::ssize_t(step);
    double* data = table->data() + column;
    auto* owner = new std::shared_ptr<std::vector<double>>(std::move(table));
    const py::capsule keep(owner, [](void* o) { delete static_cast<std::shared_ptr<std::vector<double>>*>(o); });
    return py::array_t<double>(shape, strides, data, keep);
}
py::array_t<double> owned_array(std::vector<double>&& values, const std::vector<py::ssize_t>& shape, size_t width,
                                size_t column) {
    return owned_array(std::make_shared<std::vector<double>>(std::move(values)), shape, width, column);
}

// A memory given to Profile.eval: None, or a dict of 'widths' and 'coefficients' (History.memory's
// entries), each a sequence of real numbers.
std::optional<FrictionMemory<double>> memory_from(const py::object& m) {
    if (m.is_none()) return std::nullopt;
    const char* form = "memory must be a dict of 'widths' and 'coefficients' (as History.memory gives)";
    if (!py::isinstance<py::dict>(m)) throw UsageError(form);
    const py::dict d = m.cast<py::dict>();
    if (d.size() != 2 || !d.contains("widths") || !d.contains("coefficients")) throw UsageError(form);
    FrictionMemory<double> r;
    for (const auto& [key, into] : {std::pair{"widths", &r.width}, std::pair{"coefficients", &r.g}}) {
        const py::array_t<double, py::array::c_style | py::array::forcecast> v(
            py::module_::import("numpy").attr("atleast_1d")(d[key]));
        if (v.ndim() != 1) throw UsageError(std::string("memory: '") + key + "' must be a sequence of numbers");
        for (py::ssize_t k = 0; k < v.size(); ++k) {
            if (!std::isfinite(v.data()[k])) throw UsageError(std::string("memory: '") + key + "' must be finite");
            into->push_back(v.data()[k]);
        }
    }
    return r;
}

py::dict PyProfile::eval(const std::string& field, const py::object& at, const py::object& backend,
                         const py::object& digits, const py::object& tol, const std::string& plane,
                         const py::object& memory, const py::dict& values) const {
    return evaluate(*this, at, settings_of(field, backend, digits, tol, plane), sets_of(values), memory_from(memory));
}

// One field at `at` as `punchline eval` (the --set texts `sets`), under a load history's memory where
// one is given (widths and coefficients as doubles: exact at their shortest decimals).
py::dict evaluate(const PyProfile& prof, const py::object& at, const EvalSettings& s,
                  const std::vector<std::string>& sets, const std::optional<FrictionMemory<double>>& memory) {
    const Profile& p = prof.p;
    const FieldSpec& spec = check_settings(s);
    const py::module_ np = py::module_::import("numpy");
    const py::array any = np.attr("asarray")(at);
    const std::vector<py::ssize_t> shape(any.shape(), any.shape() + any.ndim());
    EvalPoints pts = points_of(spec, any);
    auto [t, given] = engine([&] {
        std::optional<FrictionMemory<GiNaC::numeric>> m;
        if (memory) {
            m.emplace();
            for (const double w : memory->width) m->width.push_back(shortest_decimal(w));
            for (const double g : memory->g) m->g.push_back(shortest_decimal(g));
        }
        Evaluation e(p, parse_sets(p, sets, evaluation_value_names()), s, std::move(pts), prof.admissible.get(), m);
        const std::unique_ptr<CompiledBackend> cb = e.compiled(s.tol);
        EvalTable table = e.table(cb.get());
        return std::pair{std::move(table), e.take_points()};
    });
    py::dict out;
    const std::vector<std::string> inputs = split_text(spec.inputs, ',');  // the points, as float arrays
    out[py::str(inputs[0])] = owned_array(std::move(given.x), shape, 1, 0);
    if (spec.point) out[py::str(inputs[1])] = owned_array(std::move(given.z), shape, 1, 0);
    // the values, without a copy: a column is a strided view of the table, which the arrays own
    const size_t width = t.columns.size();
    const auto table = std::make_shared<std::vector<double>>(std::move(t.values));
    for (size_t c = 0; c < width; ++c) {
        out[py::str(t.columns[c])] = owned_array(table, shape, width, c);
        if (t.text.empty()) continue;
        py::list text;
        for (size_t i = 0; i < t.rows; ++i) text.append(t.text[i * width + c]);
        out[py::str(t.columns[c] + "_text")] = np.attr("array")(text).attr("reshape")(shape);
    }
    return out;
}

// A load history of a profile (Profile.history): load_history.hpp's solver on the compiled kernels,
// the same rules as a scene's [[step]] entries; each step's state, and its fields through eval.
struct PyHistory {
    PyProfile profile;
    std::vector<std::string> sets;  // the profile's values, as --set texts
    double friction = 0;
    std::vector<HistoryOutcome> steps;

    static PyHistory solve(const PyProfile& prof, const py::list& steps, double friction, const py::dict& values) {
        if (!(friction >= 0) || !std::isfinite(friction)) throw UsageError("friction must be a number >= 0");
        if (steps.empty()) throw UsageError("history: give at least one step");
        std::vector<HistoryInput> in;
        for (size_t k = 0; k < steps.size(); ++k) {
            const std::string where = "history: step " + std::to_string(k + 1);
            if (!py::isinstance<py::dict>(steps[k]))
                throw UsageError(where + " must be a dict (contact, force, tangential)");
            HistoryInput h;
            for (const auto& [key, v] : steps[k].cast<py::dict>()) {
                const std::string name = py::str(key);
                const std::optional<GiNaC::numeric> n = parse_exact_number(value_text(name, v));
                if (!n || !n->is_real()) throw UsageError(where + ": " + name + " must be a number");
                const double d = n->to_double();
                if (name == "contact") h.contact = d;
                else if (name == "force") h.force = d;
                else if (name == "tangential") h.tangential = d;
                else throw UsageError(where + ": no entry '" + name + "' (contact, force, tangential)");
            }
            if (h.contact && h.force) throw UsageError(where + ": contact or force, not both");
            if (!h.contact && !h.force && !h.tangential) throw UsageError(where + " sets nothing");
            if (k == 0 && !h.contact && !h.force) throw UsageError(where + " needs a normal load (contact or force)");
            in.push_back(h);
        }
        PyHistory h{prof, sets_of(values), friction, {}};
        engine([&] {
            const ValueMap v = parse_sets(prof.p, h.sets);
            Derivation d(prof.p, v);
            std::vector<FieldKind> forms = admissibility_closed_forms();
            for (const FieldKind k : find_field("traction")->closed_forms) forms.push_back(k);
            const CompiledBackend cb(d, v, forms);
            GiNaC::exmap at;  // A, a param or a let, at the values
            for (const ParamDecl& q : prof.p.params) at[q.symbol] = v.count(q.name) ? v.at(q.name) : q.value;
            const GiNaC::ex A = prof.p.compliance().subs(at).evalf();
            if (!GiNaC::is_a<GiNaC::numeric>(A)) throw UsageError("history: the compliance A has no value");
            const double compliance = GiNaC::ex_to<GiNaC::numeric>(A).to_double();
            h.steps = solve_history(cb, friction, compliance, in, true);
            return 0;
        });
        return h;
    }

    const HistoryOutcome& at_step(int step) const {
        if (step < 1 || step > static_cast<int>(steps.size()))
            throw UsageError("step " + std::to_string(step) + ": the history has " + std::to_string(steps.size()) +
                             " steps (numbered from 1)");
        return steps[size_t(step) - 1];
    }

    py::dict eval(const std::string& field, const py::object& at, int step, const py::object& backend,
                  const py::object& digits, const py::object& tol, const std::string& plane,
                  const py::dict& values) const {
        const HistoryOutcome& o = at_step(step);
        std::vector<std::string> s = sets;
        for (const std::string& e : sets_of(values)) {
            const std::string name = e.substr(0, e.find('='));
            if (name == "a" || name == "astar" || name == "f")
                throw UsageError("history.eval: '" + name + "' is the history's (its step's contact and memory)");
            s.push_back(e);
        }
        s.push_back("a=" + shortest_text(o.a));
        return evaluate(profile, at, settings_of(field, backend, digits, tol, plane), s,
                        o.memory.empty() ? std::nullopt : std::optional<FrictionMemory<double>>(o.memory));
    }

    py::list zones() const {  // per step: the stick zone and the slip zones, as a scene's manifest
        py::list all;
        for (const HistoryOutcome& o : steps) {
            py::list z;
            for (const HistoryZone& zone : o.zones) {
                py::dict d;
                d["kind"] = zone.stick ? "stick" : "slip", d["x_left"] = zone.x_left, d["x_right"] = zone.x_right;
                if (zone.direction) d["direction"] = zone.direction;
                z.append(d);
            }
            all.append(z);
        }
        return all;
    }

    py::dict forces() const {
        std::vector<double> a, P, Q;
        for (const HistoryOutcome& o : steps) a.push_back(o.a), P.push_back(o.P), Q.push_back(o.Q);
        py::dict d;
        const py::module_ np = py::module_::import("numpy");
        d["a"] = np.attr("array")(a), d["P"] = np.attr("array")(P), d["Q"] = np.attr("array")(Q);
        return d;
    }

    py::list energy() const {  // the closed cycles: each step that returns to an earlier step's state
        py::list out;
        for (size_t k = 0; k < steps.size(); ++k)
            if (steps[k].cycle) {
                py::dict d;
                d["from_step"] = *steps[k].cycle + 1, d["to_step"] = k + 1, d["energy"] = steps[k].energy;
                out.append(d);
            }
        return out;
    }

    py::list memory() const {
        py::list out;
        for (const HistoryOutcome& o : steps) {
            py::dict d;
            d["widths"] = o.memory.width, d["coefficients"] = o.memory.g;
            out.append(d);
        }
        return out;
    }
};

// A path as Python gives it: a str or an os.PathLike (pathlib.Path).
std::string path_text(const py::object& path) { return py::str(py::module_::import("os").attr("fspath")(path)); }

py::dict run_scene_file(const py::object& scene, const py::object& out, bool force) {
    const std::string path = path_text(scene), dir = out.is_none() ? "" : path_text(out);
    const std::string folder = engine([&] {
        const Scene s = load_scene(path);
        const std::string to = !dir.empty() ? dir : scene_output_folder(path, ".out");
        for (const std::string& w : run_scene(s, to, force).warnings) warn(w);
        return to;
    });
    const py::object manifest = py::module_::import("builtins").attr("open")(folder + "/manifest.json");
    py::dict m = py::module_::import("json").attr("load")(manifest);
    manifest.attr("close")();
    m["folder"] = folder;
    return m;
}

}  // namespace

PYBIND11_MODULE(punchline, m) {
    m.doc() = "Exact solutions of plane elastic contact by superposition of flat punches (J. Jaeger 2002).";
    m.attr("__version__") = PUNCHLINE_VERSION;
    py::exec(exceptions_source, m.attr("__dict__"));
    py::register_exception_translator(&translate);
    set_warning_handler(&keep_warning);
    std::vector<std::string> fields;
    for (const FieldSpec& f : field_specs()) fields.push_back(f.name);
    m.attr("fields") = fields;

    py::class_<PyProfile>(m, "Profile", "A punch profile, read from a .prof file or text")
        .def_static(
            "from_file",
            [](const py::object& path) {
                const std::string file = path_text(path);
                return PyProfile{engine([&] { return load_profile(file); })};
            },
            py::arg("path"), "Reads a profile file (ProfileError with file, line and column if it is bad).")
        .def_static(
            "from_text",
            [](const std::string& text, const std::string& name) {
                return PyProfile{engine([&] { return parse_profile(text, name); })};
            },
            py::arg("text"), py::arg("name") = "<text>", "Parses profile text; `name` stands for the file in errors.")
        .def_property_readonly("file", [](const PyProfile& p) { return p.p.file; })
        .def_property_readonly("text", [](const PyProfile& p) { return p.p.text; })
        .def_property_readonly("parameters", &PyProfile::parameters, "The parameters' defaults, by name.")
        .def(
            "derive", [](const PyProfile& p, const py::kwargs& v) { return p.derive(v); },
            "The closed forms at the parameters' values (keywords override them): a dict with 'text' "
            "(punchline derive), 'latex' and 'json' (the JSON export, parsed).")
        .def(
            "eval",
            [](const PyProfile& p, const std::string& field, const py::object& at, const py::object& backend,
               const py::object& digits, const py::object& tol, const std::string& plane, const py::object& memory,
               const py::kwargs& v) { return p.eval(field, at, backend, digits, tol, plane, memory, v); },
            py::arg("field"), py::arg("at"), py::kw_only(), py::arg("backend") = py::none(),
            py::arg("digits") = py::none(), py::arg("tol") = py::none(), py::arg("plane") = "strain",
            py::arg("memory") = py::none(),
            "One field at the points `at` (an array of any shape: s, a or x; complex x + 1j*z for the "
            "fields in the body), as `punchline eval`. Keywords: the --set names (a, astar, f, nu, beta, "
            "xref, the profile's parameters), and `memory` (a dict of 'widths' and 'coefficients', as "
            "History.memory's entries, in place of astar and f: eval --memory). Returns a dict of arrays "
            "of at's shape keyed by the CSV's column names; the exact backend adds NAME_text, each value "
            "with `digits` digits.")
        .def(
            "check",
            [](const PyProfile& p, const py::object& a, int samples, const py::kwargs& v) {
                const py::array_t<double, py::array::c_style | py::array::forcecast> lengths(
                    py::module_::import("numpy").attr("atleast_1d")(a));
                return p.check(std::vector<double>(lengths.data(), lengths.data() + lengths.size()), samples, v);
            },
            py::arg("a"), py::kw_only(), py::arg("samples") = 32,
            "Checks the solution is a contact solution at each contact length (NotAdmissible if not); "
            "the summary of each check.")
        .def(
            "export",
            [](const PyProfile& p, const std::string& to, const std::vector<std::string>& fields,
               const std::string& name_space, bool standalone,
               const py::kwargs& v) { return p.export_text(to, fields, name_space, standalone, v); },
            py::arg("to"), py::kw_only(), py::arg("fields") = std::vector<std::string>{},
            py::arg("namespace") = "punchline_export", py::arg("standalone") = false,
            "The closed forms as `punchline export --to TO` writes them: latex, cpp, python or json.")
        .def(
            "history",
            [](const PyProfile& p, const py::list& steps, double friction, const py::kwargs& v) {
                return PyHistory::solve(p, steps, friction, v);
            },
            py::arg("steps"), py::kw_only(), py::arg("friction"),
            "A load history, as a scene's [[step]] entries: `steps` a list of dicts with 'contact' or "
            "'force' (the normal load) and 'tangential' (Q, signed); omitted: unchanged. Solved on the "
            "compiled kernels (theory.md §12; NotAdmissible naming the step where |Q| >= f P or the "
            "theory does not cover a step). Keywords: the profile's parameters.")
        .def("__repr__", [](const PyProfile& p) { return "<punchline.Profile " + p.p.file + ">"; });

    py::class_<PyHistory>(m, "History", "A load history of a profile: its steps' states and fields")
        .def(
            "eval",
            [](const PyHistory& h, const std::string& field, const py::object& at, int step, const py::object& backend,
               const py::object& digits, const py::object& tol, const std::string& plane,
               const py::kwargs& v) { return h.eval(field, at, step, backend, digits, tol, plane, v); },
            py::arg("field"), py::arg("at"), py::kw_only(), py::arg("step"), py::arg("backend") = py::none(),
            py::arg("digits") = py::none(), py::arg("tol") = py::none(), py::arg("plane") = "strain",
            "A field at step `step` (from 1), as Profile.eval with the step's contact and memory; "
            "keywords: nu, beta, xref.")
        .def_property_readonly("zones", &PyHistory::zones, "Per step, its stick and slip zones (as a manifest's).")
        .def_property_readonly("forces", &PyHistory::forces, "Arrays a, P and Q, one entry per step.")
        .def_property_readonly("energy", &PyHistory::energy,
                               "The closed cycles: from_step, to_step and the energy dissipated over each.")
        .def_property_readonly("memory", &PyHistory::memory, "Per step, the memory's widths and coefficients.")
        .def("__len__", [](const PyHistory& h) { return h.steps.size(); });

    m.def("run_scene", &run_scene_file, py::arg("path"), py::arg("out") = py::none(), py::arg("force") = false,
          "Runs a scene as `punchline run` does, into `out` (default: SCENE_NAME.out here); its manifest "
          "as a dict, with 'folder' added.");
}
