// Figures by gnuplot (plot.hpp): the script from the record, the grid data, the run.
#include "punchline/plot.hpp"

#include <cctype>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "punchline/output.hpp"

namespace punchline {

std::string gnuplot_literal(const std::string& text) {
    std::string q = "\"";
    for (const char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '`') q += "\\140";  // never a backquote in the script's text: it would be expanded first
        else if (c == '"') q += "\\042";
        else if (c == '\\') q += "\\134";
        else q += u < 0x20 || u == 0x7f ? ' ' : c;
    }
    return q + "\"";
}

namespace {

// A file in the figure's folder, as gnuplot reads a file name: "./" first, because gnuplot runs
// '<cmd' and '|cmd' as pipes and takes '-', '+', '++' and '' for inline data, not for files.
std::string file_literal(const std::string& name) { return gnuplot_literal("./" + name); }

// Equal axes leave room for the title and labels only: the height follows the map's shape.
int height(const Figure& f) {
    if (f.height > 0) return f.height;
    if (f.kind == Figure::Kind::curves) return 560;
    return static_cast<int>(std::clamp(0.8 * f.width * std::abs(f.aspect) + 140, 300.0, 4000.0));
}

std::string header(const Figure& f) {
    std::ostringstream s;
    const std::string quoted_name = gnuplot_literal(f.name);  // even a comment must stay on its line
    const std::string name = quoted_name.substr(1, quoted_name.size() - 2);
    s << "# punchline: `gnuplot " << name << ".gp` in this folder redraws " << name << ".png\n"
      << "set terminal pngcairo size " << f.width << "," << height(f) << " font \"Sans,11\" linewidth 1.5 noenhanced\n"
      << "set output " << file_literal(f.name + ".png") << "\n"
      << "set title " << gnuplot_literal(f.title) << "\n"
      << "set xlabel " << gnuplot_literal(f.xlabel) << "\n"
      << "set ylabel " << gnuplot_literal(f.ylabel) << "\n";
    return s.str();
}

std::string curves(const Figure& f) {
    std::ostringstream s;
    s << "set datafile separator comma\n"
      << "set grid\n"
      << "set xzeroaxis\n"
      << "set key " << f.key << "\n"  // by default under the plot: never over a curve
      << "set bmargin 5\n";
    if (f.log_x) s << "set logscale x\nset format x \"%.0e\"\n";
    if (f.log_y) s << "set logscale y\nset format y \"%.0e\"\n";
    s << "plot ";
    for (size_t i = 0; i < f.curves.size(); ++i)
        s << (i ? ", \\\n     " : "") << file_literal(f.curves[i].file) << " skip 1 using " << f.x_column << ":"
          << f.column << " with " << (f.curves[i].style.empty() ? "lines" : f.curves[i].style) << " "
          << (f.curves[i].title.empty() ? "notitle" : "title " + gnuplot_literal(f.curves[i].title));
    return s.str() + "\n";
}

std::string map(const Figure& f) {
    std::ostringstream s;
    s.precision(17);
    s << "set cblabel " << gnuplot_literal(f.value_label) << "\n"
      << "set view map\n"
      << "set size ratio -1\n"
      << "set palette rgbformulae 33,13,10\n"
      << "set contour base\n"
      << "set cntrparam levels auto 10\n"
      << "unset clabel\n"
      << "set key off\n";
    if (f.contact)
        s << "set arrow 1 from " << f.contact->first << ",0,0 to " << f.contact->second
          << ",0,0 nohead linewidth 4 linecolor \"black\" front  # the contact\n";
    const std::string data = file_literal(f.curves.at(0).file);
    s << "splot " << data << " using 1:2:3 with pm3d, \\\n      " << data
      << " using 1:2:3 with lines linecolor \"black\" nosurface\n";
    return s.str();
}

}  // namespace

std::string gnuplot_script(const Figure& f) { return header(f) + (f.kind == Figure::Kind::map ? map(f) : curves(f)); }

std::string grid_data(const std::string& csv, int column) {
    std::istringstream in(csv);
    std::string line, previous_z, out;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
        const std::vector<std::string> cells = split_text(line, ',');
        if (cells.size() < static_cast<size_t>(column)) continue;
        if (!previous_z.empty() && cells[1] != previous_z) out += "\n";  // the next row of the grid
        out += cells[0] + " " + cells[1] + " " + cells[size_t(column) - 1] + "\n";
        previous_z = cells[1];
    }
    return out;
}

std::optional<std::string> draw(const std::filesystem::path& dir, const Figure& f) {
    const char* env = std::getenv("PUNCHLINE_GNUPLOT");
    const std::string gnuplot = env && *env ? env : "gnuplot";
    const std::filesystem::path log = dir / (f.name + ".gnuplot.log");
    // gnuplot resolves the script's file names in its working folder: run it there
    const ChildResult r = run_child_process({gnuplot, "./" + f.name + ".gp"}, log, 120, dir);
    const std::string script = f.name + ".gp";
    std::string text = read_text(log);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
    std::error_code ec;
    std::filesystem::remove(log, ec);
    const std::filesystem::path png = dir / (f.name + ".png");
    std::optional<std::string> failed;
    if (r.state == ChildResult::not_started)
        failed = "cannot run '" + gnuplot + "' (" + r.error + "; Debian: gnuplot-nox)";
    else if (r.state == ChildResult::timed_out) failed = gnuplot + " did not finish " + script + " within 120 s";
    else if (r.status != 0) failed = gnuplot + " failed on " + script + ": " + text;
    else if (!std::filesystem::exists(png)) failed = gnuplot + " wrote no " + f.name + ".png";
    // a failed run may leave the PNG it opened, empty: the folder (punchline's, being written) keeps
    // only what its manifest lists
    if (failed) std::filesystem::remove(png, ec);
    return failed;
}

Figure map_figure(const OutputFolder& out, std::vector<std::string>& files, const std::string& name,
                  const std::string& csv, int column, const std::string& value_label, std::pair<double, double> contact,
                  double aspect) {
    Figure f;
    f.kind = Figure::Kind::map;
    f.name = name;
    f.value_label = value_label;
    f.ylabel = "z";
    f.contact = contact;
    f.aspect = aspect;
    out.write(name + ".dat", grid_data(csv, column));  // gnuplot's grid layout: a blank line between rows
    files.push_back(name + ".dat");
    f.curves = {{name + ".dat", "", ""}};
    return f;
}

bool write_figure(const OutputFolder& out, const Figure& f, std::optional<std::string>& failed,
                  std::vector<std::string>& files) {
    out.write(f.name + ".gp", gnuplot_script(f));
    files.push_back(f.name + ".gp");
    if (!failed) failed = draw(out.path(), f);
    if (failed) return false;
    files.push_back(f.name + ".png");
    return true;
}

}  // namespace punchline
