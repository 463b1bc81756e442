#pragma once
/// \file Results_Xdmf.hpp
/// The XDMF file beside a results file: a temporal collection with one grid
/// per complete row, whose points, cells and attributes are references into
/// the HDF5 file (/visual/points, /visual/topology, /visual/cell_body; no
/// data is copied), so ParaView or VisIt opens it and plays the motion.
#include <string>

namespace catena::results {

/// The XDMF file that goes with `resultsPath`: its name with .xdmf for .h5
/// (or .xdmf appended).
std::string xdmfPathFor(const std::string& resultsPath);

/// Writes the XDMF file for the results file at `resultsPath` (the rows it
/// holds completely) to `xdmfPath` (default: xdmfPathFor(resultsPath)),
/// referring to the results file by its name alone (both files travel
/// together). Written to "<xdmfPath>.partial" and renamed. Throws
/// std::runtime_error naming the file when the results have no geometry
/// (written with Output/'Poses' = false) or cannot be read or written.
/// Returns the path written.
std::string writeXdmf(const std::string& resultsPath, const std::string& xdmfPath = "");

}  // namespace catena::results
