// A sweep's files (sweep.hpp): the CSV, its JSON sidecar and the figures' folder.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "punchline/number_format.hpp"
#include "punchline/output.hpp"
#include "punchline/plot.hpp"
#include "punchline/sweep.hpp"

namespace punchline {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t max_curves = 12;  // of one figure: more are not readable

std::string stem_of(const std::string& csv) {
    const fs::path p(csv);
    return (p.parent_path() / p.stem()).string();
}

// Whether `csv` is a sweep's CSV that punchline wrote, as it wrote it: its sidecar is punchline's,
// lists it and has its content's hash.
bool written_by_sweep(const std::string& csv, const std::string& json) {
    if (fs::symlink_status(csv).type() != fs::file_type::regular || !is_punchline_output_file(json)) return false;
    try {
        const nlohmann::json j = nlohmann::json::parse(read_text(json));
        const auto& files = j.at("files");
        return std::find(files.begin(), files.end(), fs::path(csv).filename().string()) != files.end() &&
               j.value("csv_content_hash", std::string()) == content_hash(read_text(csv));
    } catch (const std::exception&) {
        return false;
    }
}

// The curves of the figures: one per combination of the other axes' values (the first axis along x).
struct CurveData {
    std::string file, title;
    std::string text;
};

std::vector<CurveData> curve_data(const Sweep& s, const std::vector<SweepRow>& rows) {
    const std::vector<SweepAxis>& axes = s.axes();
    const std::size_t n0 = axes[0].values.size(), curves = s.size() / n0;
    std::vector<CurveData> out;
    for (std::size_t c = 0; c < curves; ++c) {
        CurveData d;
        d.file = "curve_" + std::to_string(c + 1) + ".csv";
        d.text = axes[0].name;
        for (const std::string& col : s.value_columns()) d.text += "," + col;
        d.text += "\n";
        for (std::size_t i = 0; i < n0; ++i) {
            const std::size_t point = i * curves + c;  // the first axis slowest
            const std::vector<std::size_t> ix = s.index(point);
            if (i == 0)
                for (std::size_t k = 1; k < axes.size(); ++k)
                    d.title += (d.title.empty() ? "" : ", ") + axes[k].name + " = " + s.value_text(k, ix[k]);
            d.text += s.value_text(0, ix[0]);
            for (const double v : rows[point].values) d.text += "," + (std::isfinite(v) ? shortest_text(v) : "");
            d.text += "\n";
        }
        out.push_back(d);
    }
    return out;
}

}  // namespace

SweepOutput::SweepOutput(const Sweep& sweep, const std::string& csv_path, bool force)
    : csv_path_(csv_path), json_path_(stem_of(csv_path) + ".json"), figures_path_(stem_of(csv_path) + ".figures") {
    const std::vector<std::string> inputs = {sweep.scene().file, sweep.scene().profile.file};
    const bool ours = written_by_sweep(csv_path_, json_path_);
    csv_ = std::make_unique<OutputFile>(csv_path_, force || ours, inputs, false);
    // --force replaces what the user named, the CSV: its sidecar and figures only when punchline wrote them
    const auto theirs = [&](const std::string& path, bool folder) {
        const auto t = fs::symlink_status(path).type();
        if (t == fs::file_type::not_found) return;
        if (folder ? is_punchline_output_folder(path) : is_punchline_output_file(path)) return;
        throw UsageError("'" + path + "' exists and was not written by punchline: a sweep writes its " +
                         (folder ? "figures" : "sidecar") + " there, beside " + csv_path_ +
                         ", and --force applies to " + csv_path_ + " only; move it, or give -o another name");
    };
    theirs(json_path_, false);
    theirs(figures_path_, true);
    json_ = std::make_unique<OutputFile>(json_path_, false, inputs);
    figures_ = std::make_unique<OutputFolder>(figures_path_, false, inputs);
}

SweepOutput::~SweepOutput() = default;

SweepOutput::Written SweepOutput::write(const Sweep& s, const std::vector<SweepRow>& rows, const std::string& command) {
    Written w;
    const std::vector<SweepAxis>& axes = s.axes();
    // the figures: each quantity's first column against the first axis
    std::vector<std::string> figure_files;
    nlohmann::json figures = nlohmann::json::array();
    const std::vector<CurveData> curves = curve_data(s, rows);
    if (axes[0].values.size() < 2) {
        w.warnings.push_back("no figures: the first varied quantity, " + axes[0].name + ", has one value");
    } else if (curves.size() > max_curves) {
        w.warnings.push_back("no figures: " + std::to_string(curves.size()) + " curves each (more than " +
                             std::to_string(max_curves) + "); vary fewer values after the first");
    } else {
        for (const CurveData& c : curves) figures_->write(c.file, c.text), figure_files.push_back(c.file);
        std::optional<std::string> failed;
        const std::vector<std::string> columns = s.value_columns();
        for (const std::string& q : s.quantities()) {
            const auto spec = std::find_if(sweep_quantities().begin(), sweep_quantities().end(),
                                           [&](const SweepQuantity& k) { return k.name == q; });
            const std::string& first = spec->columns.front();  // the quantity's first column, drawn
            const std::size_t column = std::size_t(std::find(columns.begin(), columns.end(), first) - columns.begin());
            const bool finite = std::any_of(rows.begin(), rows.end(), [&](const SweepRow& r) {
                return column < r.values.size() && std::isfinite(r.values[column]);
            });
            if (!finite) {  // nothing to draw (every point inf, at a loaded square edge, or not admissible)
                w.warnings.push_back("no figure of " + q + ": no point has a finite value");
                figures.push_back({{"quantity", q}, {"script", nullptr}, {"png", nullptr}});
                continue;
            }
            Figure f;
            f.name = q;
            f.title = q + " at step " + std::to_string(s.step()) + ", " + fs::path(s.scene().file).filename().string();
            f.xlabel = axes[0].name;
            f.ylabel = q;
            f.column = 2 + static_cast<int>(column);
            for (const CurveData& c : curves) f.curves.push_back({c.file, c.title, "linespoints pointtype 7"});
            const bool drawn = write_figure(*figures_, f, failed, figure_files);
            if (drawn) w.figures.push_back(figures_path_ + "/" + q + ".png");
            figures.push_back(
                {{"quantity", q}, {"script", q + ".gp"}, {"png", drawn ? nlohmann::json(q + ".png") : nullptr}});
        }
        if (failed)
            w.warnings.push_back("figures not drawn: " + *failed + "; their data and scripts are in " + figures_path_);
    }
    figure_files.push_back("manifest.json");
    figures_->write("manifest.json", nlohmann::json{{"generator", output_generator},
                                                    {"version", PUNCHLINE_VERSION},
                                                    {"sweep", fs::path(csv_path_).filename().string()},
                                                    {"figures", figures},
                                                    {"files", figure_files}}
                                             .dump(2) +
                                         "\n");
    // the sidecar
    nlohmann::json varied = nlohmann::json::array();
    for (std::size_t k = 0; k < axes.size(); ++k) {
        nlohmann::json values = nlohmann::json::array();
        for (std::size_t i = 0; i < axes[k].values.size(); ++i) values.push_back(s.value_text(k, i));
        varied.push_back({{"name", axes[k].name}, {"values", values}});
    }
    std::size_t admissible = 0;
    for (const SweepRow& r : rows) admissible += r.admissible == "yes";
    const std::vector<std::string> warnings = [&] {
        std::vector<std::string> all = s.warnings();
        all.insert(all.end(), w.warnings.begin(), w.warnings.end());
        return all;
    }();
    const std::string csv = s.csv(rows);
    const nlohmann::json sidecar = {
        {"generator", output_generator},
        {"version", PUNCHLINE_VERSION},
        {"command", command},
        {"scene", s.scene().file},
        {"profile", s.scene().profile.file},
        {"backend", "compiled"},
        {"step",
         {{"number", s.step()},
          {"kind", s.scene().steps[size_t(s.step()) - 1].kind == LoadStep::Kind::normal ? "normal" : "tangential"}}},
        {"varied", varied},
        {"order", "the first varied quantity slowest"},
        {"report", s.quantities()},
        {"points", rows.size()},
        {"admissible", admissible},
        {"derivations", s.derivations()},
        {"optimiser",
         {{"peak_pressure", "256 points across the contact, then Brent's method (GSL) to 1e-6 a"},
          {"max_von_mises",
           "an 81 x 40 grid over x0 - a/2 <= x <= x0 + 3a/2, -a <= z <= -1e-9 a (denser "
           "towards the surface), then Nelder-Mead (GSL nmsimplex2) from its best local maxima "
           "(up to three, within 5% of the best), to a simplex of about 1e-6 a"},
          {"cycle_von_mises", "as max_von_mises, at each of the cycle's two extreme steps"}}},
        {"warnings", warnings},
        {"files", {fs::path(csv_path_).filename().string(), fs::path(figures_path_).filename().string()}},
        {"csv_content_hash", content_hash(csv)},  // the CSV is replaced without --force while it is as written
    };
    csv_->write(csv);
    json_->write(marked_text(sidecar.dump(2) + "\n", true));
    figures_->commit();
    csv_->commit();
    json_->commit();
    w.files = {csv_path_, json_path_, figures_path_};
    w.warnings = warnings;
    return w;
}

}  // namespace punchline
