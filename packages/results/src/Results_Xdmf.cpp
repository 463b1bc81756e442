#include "Results_Xdmf.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "Results_Reader.hpp"
#include "Model_Text.hpp"

namespace catena::results {

namespace {

std::string baseName(const std::string& path)
{
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

std::string xdmfPathFor(const std::string& resultsPath)
{
  const std::string ext = ".h5";
  if (resultsPath.size() > ext.size() && resultsPath.compare(resultsPath.size() - ext.size(), ext.size(), ext) == 0)
    return resultsPath.substr(0, resultsPath.size() - ext.size()) + ".xdmf";
  return resultsPath + ".xdmf";
}

std::string writeXdmf(const std::string& resultsPath, const std::string& xdmfPathIn)
{
  const std::string xdmfPath = xdmfPathIn.empty() ? xdmfPathFor(resultsPath) : xdmfPathIn;
  const std::string ctx = "results file '" + resultsPath + "'";
  const ResultsReader r(resultsPath);
  for (const char* name : {"time", "visual/points", "visual/topology", "visual/cell_body"})
    if (!r.exists(name))
      throw std::runtime_error(ctx + " has no /" + std::string(name) +
                               " (written with Output/'Poses' = false?): no geometry for an XDMF file");
  const ResultsReader::Series time = r.readSeries("time");
  const std::vector<unsigned long long> points = r.shape("visual/points"), topology = r.shape("visual/topology"),
                                        cells = r.shape("visual/cell_body");
  if (points.size() != 2 || points[1] % 3 != 0 || topology.size() != 1 || cells.size() != 1)
    throw std::runtime_error(ctx + ": /visual/points, /visual/topology or /visual/cell_body has an unexpected shape");
  const unsigned long long rows = static_cast<unsigned long long>(time.rows), width = points[1];
  if (points[0] < rows) throw std::runtime_error(ctx + ": /visual/points holds fewer rows than /time");

  const std::string h5 = model::xmlEscaped(baseName(resultsPath));
  const std::string partial = xdmfPath + ".partial";
  {
    std::ofstream out(partial);
    if (!out) throw std::runtime_error("XDMF file '" + partial + "': cannot write it: " + std::strerror(errno));
    out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
        << "<!-- the motion of " << h5 << " (catena run), one grid per output row; open in ParaView -->\n"
        << "<Xdmf Version=\"2.0\">\n <Domain>\n"
        << "  <Grid Name=\"motion\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    char t[32];
    for (unsigned long long row = 0; row < rows; ++row) {
      std::snprintf(t, sizeof t, "%.17g", time.values[row]);
      out << "   <Grid Name=\"row " << row << "\" GridType=\"Uniform\">\n"
          << "    <Time Value=\"" << t << "\"/>\n"
          << "    <Topology TopologyType=\"Mixed\" NumberOfElements=\"" << cells[0] << "\">\n"
          << "     <DataItem Dimensions=\"" << topology[0] << "\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">"
          << h5 << ":/visual/topology</DataItem>\n    </Topology>\n"
          << "    <Geometry GeometryType=\"XYZ\">\n"
          // the comment names the row: VTK's XDMF reader keys its geometry
          // cache on the first text in the geometry's DataItem
          << "     <DataItem ItemType=\"HyperSlab\" Dimensions=\"" << width / 3 << " 3\" Type=\"HyperSlab\"><!-- "
          << h5 << ":/visual/points row " << row << " -->\n"
          << "      <DataItem Dimensions=\"3 2\" Format=\"XML\">" << row << " 0 1 1 1 " << width << "</DataItem>\n"
          << "      <DataItem Dimensions=\"" << points[0] << " " << width
          << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":/visual/points</DataItem>\n"
          << "     </DataItem>\n    </Geometry>\n"
          << "    <Attribute Name=\"body\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
          << "     <DataItem Dimensions=\"" << cells[0] << "\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">" << h5
          << ":/visual/cell_body</DataItem>\n    </Attribute>\n"
          << "   </Grid>\n";
    }
    out << "  </Grid>\n </Domain>\n</Xdmf>\n";
    out.close();
    if (!out) throw std::runtime_error("XDMF file '" + partial + "': write failed");
  }
  if (std::rename(partial.c_str(), xdmfPath.c_str()) != 0)
    throw std::runtime_error("XDMF file '" + xdmfPath + "': cannot rename '" + partial + "' to it: " + std::strerror(errno));
  return xdmfPath;
}

}  // namespace catena::results
