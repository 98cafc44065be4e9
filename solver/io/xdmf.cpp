#include "solver/io/xdmf.hpp"

#include <filesystem>
#include <iomanip>
#include <locale>
#include <sstream>

namespace grt {
namespace {

std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// Shortest decimal text that reads back as the same double, in the C locale.
std::string number(double value) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << std::setprecision(17) << value;
  return out.str();
}

std::string joined(const std::vector<std::size_t>& values) {
  std::string out;
  for (std::size_t k = 0; k < values.size(); ++k) out += (k ? " " : "") + std::to_string(values[k]);
  return out;
}

class Writer {
 public:
  explicit Writer(const XdmfSeries& series) : series_(series), file_(escaped(series.hdf5_file)) {}

  std::string document() {
    out_ << "<?xml version=\"1.0\" ?>\n"
         << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
         << "<Xdmf Version=\"2.0\">\n"
         << " <Domain>\n";
    write_series("grains", &Writer::write_grains);
    write_series("fields", &Writer::write_fields);
    out_ << " </Domain>\n"
         << "</Xdmf>\n";
    return out_.str();
  }

 private:
  /// One temporal collection per kind of grid, so that ParaView shows two blocks whose names
  /// ("grains", "fields") stay the same at every time (it renames repeated names inside one).
  void write_series(const char* name, void (Writer::*write_grid)(std::size_t)) {
    out_ << "  <Grid Name=\"" << name << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t frame = 0; frame < series_.times_s.size(); ++frame) (this->*write_grid)(frame);
    out_ << "  </Grid>\n";
  }

  void write_time(std::size_t frame) { out_ << "    <Time Value=\"" << number(series_.times_s[frame]) << "\"/>\n"; }

  void write_grains(std::size_t frame) {
    const std::size_t n = series_.grain_count;
    out_ << "   <Grid Name=\"grains_" << frame << "\" GridType=\"Uniform\">\n";
    write_time(frame);
    out_ << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
         << "    <Geometry GeometryType=\"XY\">\n";
    write_view(frame, "/particles/position");
    out_ << "    </Geometry>\n";
    write_attribute("velocity", "Vector", frame, "/particles/velocity");
    write_attribute("angular_velocity", "Scalar", frame, "/particles/angular_velocity");
    out_ << "    <Attribute Name=\"diameter\" AttributeType=\"Scalar\" Center=\"Node\">\n";
    write_dataset("/particles/diameter", {n}, series_.real_bytes);
    out_ << "    </Attribute>\n"
         << "   </Grid>\n";
  }

  void write_fields(std::size_t frame) {
    const OutputGrid& g = series_.grid;
    // A grid one node thick: XDMF lists extents, origin and spacing slowest axis first (z y x).
    const std::vector<std::size_t> nodes{1, std::size_t(g.ny), std::size_t(g.nx)};
    out_ << "   <Grid Name=\"fields_" << frame << "\" GridType=\"Uniform\">\n";
    write_time(frame);
    out_ << "    <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << joined(nodes) << "\"/>\n"
         << "    <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n";
    write_xml_triple("Origin", 0.0, g.origin_y_m, g.origin_x_m);
    write_xml_triple("Spacing", g.dx_m, g.dy_m, g.dx_m);
    out_ << "    </Geometry>\n";
    write_attribute("solid_fraction", "Scalar", frame, "/fields/solid_fraction");
    write_attribute("pressure", "Scalar", frame, "/fields/pressure");
    write_attribute("grain_velocity", "Vector", frame, "/fields/grain_velocity");
    out_ << "   </Grid>\n";
  }

  void write_xml_triple(const char* name, double z, double y, double x) {
    out_ << "     <DataItem Name=\"" << name << "\" Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
         << "Format=\"XML\">" << number(z) << " " << number(y) << " " << number(x) << "</DataItem>\n";
  }

  void write_attribute(const char* name, const char* type, std::size_t frame, const std::string& source) {
    out_ << "    <Attribute Name=\"" << name << "\" AttributeType=\"" << type << "\" Center=\"Node\">\n";
    write_view(frame, source);
    out_ << "    </Attribute>\n";
  }

  /// The frame's view of `source`; pressure is always float64, the other datasets Real.
  void write_view(std::size_t frame, const std::string& source) {
    for (const XdmfFrameView& v : xdmf_frame_views(frame, series_.grid, series_.grain_count))
      if (v.source == source) write_dataset(v.view, v.shape, source == "/fields/pressure" ? 8 : series_.real_bytes);
  }

  void write_dataset(const std::string& dataset, const std::vector<std::size_t>& shape, int precision_bytes) {
    out_ << "     <DataItem Dimensions=\"" << joined(shape) << "\" NumberType=\"Float\" Precision=\"" << precision_bytes
         << "\" Format=\"HDF\">" << file_ << ":" << dataset << "</DataItem>\n";
  }

  const XdmfSeries& series_;
  const std::string file_;
  std::ostringstream out_;
};

}  // namespace

std::vector<XdmfFrameView> xdmf_frame_views(std::size_t frame, const OutputGrid& grid, std::size_t grain_count) {
  const std::size_t nx = std::size_t(grid.nx), ny = std::size_t(grid.ny);
  const std::string prefix = "/xdmf/frame_" + std::to_string(frame);
  std::vector<XdmfFrameView> views;
  for (const auto& [source, shape] :
       std::vector<std::pair<std::string, std::vector<std::size_t>>>{{"/fields/solid_fraction", {1, ny, nx}},
                                                                     {"/fields/pressure", {1, ny, nx}},
                                                                     {"/fields/grain_velocity", {1, ny, nx, 2}},
                                                                     {"/particles/position", {grain_count, 2}},
                                                                     {"/particles/velocity", {grain_count, 2}},
                                                                     {"/particles/angular_velocity", {grain_count}}})
    views.push_back({prefix + source, source, shape});
  return views;
}

std::string xdmf_document(const XdmfSeries& series) {
  return Writer(series).document();
}

void write_xdmf(const std::string& xmf_path, const XdmfSeries& series) {
  const std::string text = xdmf_document(series);
  // Not synced: it is regenerated after every frame, and a sync per frame would cost more.
  write_file_atomically(xmf_path, text.data(), text.size(), Durability::atomic_only);
}

std::string xdmf_path_for(const std::string& hdf5_path) {
  return std::filesystem::path(hdf5_path).replace_extension(".xmf").string();
}

}  // namespace grt
