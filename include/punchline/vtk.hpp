// VTK XML files for ParaView and other VTK readers: a grid output as a rectilinear grid (.vtr)
// and a collection of them over the load steps (.pvd).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace punchline {

// The grid CSV `csv` (rows "x,z,c1,c2,...", x fastest: rows of constant z, VTK's point order) as
// a .vtr file, handed to `emit` in pieces: coordinates x and z (VTK's y; the body is z < 0), one
// Float64 point-data array per value column, named by the header. Values are copied as written
// (ASCII), so they equal the CSV's; the CSV is read once per column, so memory stays bounded.
void vtr_from_csv(const std::filesystem::path& csv, size_t nx, size_t nz,
                  const std::function<void(const std::string&)>& emit);

// A .pvd collection: (step number, .vtr file name) in load order; ParaView's time is the step.
std::string pvd_collection(const std::vector<std::pair<int, std::string>>& steps);

}  // namespace punchline
