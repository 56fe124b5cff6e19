// VTK XML (vtk.hpp): rectilinear grids from grid CSV, and their collection over load steps.
#include "punchline/vtk.hpp"

#include "punchline/output.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace punchline {

namespace {

// One DataArray of the CSV's column k over the rows `keep` selects (a VTK reader parses "inf"
// and "nan" as the IEEE values: a square edge's stress is infinite).
void array(const std::filesystem::path& csv, const std::string& name, size_t k, const std::function<bool(size_t)>& keep,
           const std::function<void(const std::string&)>& emit) {
    std::ifstream in(csv);
    std::string line, piece = "        <DataArray type=\"Float64\" Name=\"" + name + "\" format=\"ascii\">\n";
    std::getline(in, line);  // the header
    size_t row = 0, written = 0;
    while (std::getline(in, line)) {
        if (keep(row++)) {
            const std::vector<std::string> c = split_text(line, ',');
            if (k >= c.size()) throw std::logic_error("vtr_from_csv: a short row in " + csv.string());
            piece += (written++ % 8 == 0 ? "\n          " : " ") + c[k];
        }
        if (piece.size() > (1 << 20)) emit(piece), piece.clear();
    }
    emit(piece + "\n        </DataArray>\n");
}

}  // namespace

void vtr_from_csv(const std::filesystem::path& csv, size_t nx, size_t nz,
                  const std::function<void(const std::string&)>& emit) {
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = split_text(line, ',');
    if (header.size() < 3 || header[0] != "x" || header[1] != "z")
        throw std::logic_error("vtr_from_csv: not a grid CSV: " + csv.string());
    const std::string extent = "0 " + std::to_string(nx - 1) + " 0 " + std::to_string(nz - 1) + " 0 0";
    emit(
        "<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"RectilinearGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        "  <RectilinearGrid WholeExtent=\"" +
        extent + "\">\n    <Piece Extent=\"" + extent + "\">\n      <PointData>\n");
    auto all = [](size_t) { return true; };
    for (size_t k = 2; k < header.size(); ++k) array(csv, header[k], k, all, emit);
    emit("      </PointData>\n      <Coordinates>\n");
    array(
        csv, "x", 0, [&](size_t row) { return row < nx; }, emit);
    array(
        csv, "z", 1, [&](size_t row) { return row % nx == 0; }, emit);  // VTK's y coordinate
    emit(
        "        <DataArray type=\"Float64\" Name=\"y\" format=\"ascii\">0</DataArray>\n"
        "      </Coordinates>\n    </Piece>\n  </RectilinearGrid>\n</VTKFile>\n");
}

std::string pvd_collection(const std::vector<std::pair<int, std::string>>& steps) {
    std::ostringstream out;
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    for (const auto& [step, file] : steps)
        out << "    <DataSet timestep=\"" << step << "\" part=\"0\" file=\"" << file << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
    return out.str();
}

}  // namespace punchline
