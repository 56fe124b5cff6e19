// Figures drawn by gnuplot from the CSV files punchline writes (scenes' [[plot]], `punchline plot`).
// A Figure is a plain record; gnuplot_script() prints it as a script kept beside the figure, so a
// user can restyle it and run `gnuplot NAME.gp` again; draw() runs gnuplot on it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace punchline {

struct Curve {
    std::string file;   // relative to the figure's folder
    std::string title;  // its key entry
    std::string style;  // gnuplot's `with` clause ("linespoints pointtype 7"); empty: lines
};

struct Figure {
    // curves: each Curve's file is CSV with x in column 1 and the value in `column`;
    // map: one Curve, its file gnuplot's grid data ("x z value" lines, a blank line between rows),
    // drawn as filled colours with contour lines and equal axes
    enum class Kind { curves, map } kind = Kind::curves;
    std::string name;  // NAME.gp draws NAME.png
    std::string title, xlabel, ylabel, value_label;
    int width = 900, height = 0;  // height 0: 560 for curves; a map's follows `aspect` (equal axes)
    double aspect = 1;            // a map: its z span over its x span
    int column = 2;
    int x_column = 1;                               // curves: the column of x
    bool log_x = false, log_y = false;              // curves: logarithmic axes
    std::string key = "bmargin center horizontal";  // curves: gnuplot's key placement (under the plot)
    std::vector<Curve> curves;
    std::optional<std::pair<double, double>> contact;  // a map: the contact, marked on z = 0
};

std::string gnuplot_script(const Figure& f);

// `text` as a gnuplot string that gnuplot reads back verbatim, whatever it holds: double-quoted,
// with each backquote, double quote and backslash as an octal escape (\140, \042, \134), so that
// the script's text holds no backquote (gnuplot runs `...` as a shell command, even inside double
// quotes) and no quote or backslash that could end the string; @macros are not expanded inside
// quotes. A line break or another control character would end the command: each is a space. Every
// text of a script (titles, labels, keys, file names) goes through it; user text reaches no other part.
std::string gnuplot_literal(const std::string& text);

// The `column` (1-based) of CSV rows "x,z,..." (z outer, x inner) as gnuplot's grid data.
std::string grid_data(const std::string& csv, int column);

// Runs gnuplot ($PUNCHLINE_GNUPLOT, else gnuplot on PATH) on NAME.gp in `dir`. Returns nullopt
// when NAME.png was drawn, else why not (gnuplot missing, its error, a timeout of 120 s).
std::optional<std::string> draw(const std::filesystem::path& dir, const Figure& f);

class OutputFolder;
// A map of the `column` (1-based) of a grid's CSV text: its grid data NAME.dat written into `out`
// (and added to `files`), the contact marked, equal axes at `aspect` (z span over x span), y
// labelled z. The caller sets the title, and labels other than the defaults.
Figure map_figure(const OutputFolder& out, std::vector<std::string>& files, const std::string& name,
                  const std::string& csv, int column, const std::string& value_label, std::pair<double, double> contact,
                  double aspect);
// f's script into `out` and, unless an earlier figure `failed` (then no more attempts: the data
// and scripts stay), its PNG; the files written are added to `files`. Returns whether it was drawn.
bool write_figure(const OutputFolder& out, const Figure& f, std::optional<std::string>& failed,
                  std::vector<std::string>& files);

}  // namespace punchline
