#include "engine/vtk_writer.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/run_manifest.hpp"

namespace cohesim {
namespace {

struct Array {
  std::string name, type;
  int components;
  std::string bytes;
};

template <class T>
Array make_array(std::string name, const char* type, int components, const std::vector<T>& values) {
  Array a{std::move(name), type, components, {}};
  a.bytes.resize(values.size() * sizeof(T));
  std::memcpy(a.bytes.data(), values.data(), a.bytes.size());
  return a;
}

template <class T = double>
std::vector<T> flatten(const std::vector<Vec3>& v, const std::vector<size_t>& order) {
  std::vector<T> out;
  out.reserve(3 * order.size());
  for (size_t i : order) out.insert(out.end(), {T(v[i].x), T(v[i].y), T(v[i].z)});
  return out;
}

template <class T = double>
std::vector<T> pick(const std::vector<double>& v, const std::vector<size_t>& order, double scale = 1.0) {
  std::vector<T> out;
  out.reserve(order.size());
  for (size_t i : order) out.push_back(T(v[i] * scale));
  return out;
}

}  // namespace

void write_particles_vtu(const std::string& path, const DemSolver& dem) {
  const Particles& p = dem.particles();
  const size_t n = p.size();
  std::vector<size_t> by_id(n);
  for (size_t i = 0; i < n; ++i) by_id[p.id[i]] = i;

  // Contacts per particle (particle–particle, touching).
  std::vector<double> contacts(n, 0.0);
  const auto& nl = dem.neighbors();
  if (nl.offset.size() == n + 1)
    for (size_t i = 0; i < n; ++i)
      for (uint32_t s = nl.offset[i]; s < nl.offset[i + 1]; ++s) {
        const uint32_t j = nl.partner[s];
        const Vec3 d = p.position[i] - p.position[j];
        const double touch = p.radius[i] + p.radius[j];
        if (dot(d, d) < touch * touch) contacts[i] += 1.0, contacts[j] += 1.0;
      }

  std::vector<int32_t> ids(n);
  std::vector<int64_t> connectivity(n), offsets(n);
  std::vector<uint8_t> types(n, 1);  // VTK_VERTEX
  for (size_t k = 0; k < n; ++k) {
    ids[k] = int32_t(p.id[by_id[k]]);
    connectivity[k] = int64_t(k);
    offsets[k] = int64_t(k + 1);
  }
  // Positions and radii exactly (Float64); the rest, for viewing, in Float32.
  const Array points = make_array("Points", "Float64", 3, flatten(p.position, by_id));
  const std::vector<Array> point_data = {
      make_array("id", "Int32", 1, ids),
      make_array("radius", "Float64", 1, pick(p.radius, by_id)),
      make_array("diameter", "Float32", 1, pick<float>(p.radius, by_id, 2.0)),
      make_array("density", "Float32", 1, pick<float>(p.density, by_id)),
      make_array("velocity", "Float32", 3, flatten<float>(p.velocity, by_id)),
      make_array("angular_velocity", "Float32", 3, flatten<float>(p.angular_velocity, by_id)),
      make_array("force", "Float32", 3, flatten<float>(p.force, by_id)),
      make_array("fluid_force", "Float32", 3, flatten<float>(p.fluid_force, by_id)),
      make_array("contacts", "Float32", 1, pick<float>(contacts, by_id)),
      make_array("cohesive_force", "Float32", 1, pick<float>(dem.cohesive_force_per_particle(), by_id)),
  };
  const std::vector<Array> cells = {make_array("connectivity", "Int64", 1, connectivity),
                                    make_array("offsets", "Int64", 1, offsets), make_array("types", "UInt8", 1, types)};

  std::ostringstream xml;
  std::string appended;
  auto data_array = [&](const Array& a) {
    xml << "        <DataArray type=\"" << a.type << "\" Name=\"" << a.name << "\" NumberOfComponents=\""
        << a.components << "\" format=\"appended\" offset=\"" << appended.size() << "\"/>\n";
    const uint64_t bytes = a.bytes.size();
    appended.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    appended += a.bytes;
  };
  xml << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
         "  <UnstructuredGrid>\n"
      << "    <FieldData>\n";
  {
    const double t = double(dem.step()) * dem.dt();
    xml << "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">" << t
        << "</DataArray>\n";
  }
  xml << "    </FieldData>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n"
      << "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  for (const auto& a : point_data) data_array(a);
  xml << "      </PointData>\n      <Points>\n";
  data_array(points);
  xml << "      </Points>\n      <Cells>\n";
  for (const auto& a : cells) data_array(a);
  xml << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";
  std::string out = xml.str();
  out += appended;
  out += "\n  </AppendedData>\n</VTKFile>\n";
  write_file_atomically(path, out);
}

void write_cell_image(const std::string& path, const Vec3& origin, const Vec3& spacing, const std::array<int, 3>& cells,
                      const std::vector<CellArray>& arrays, double time) {
  std::ostringstream xml;
  std::string appended;
  xml.precision(10);
  xml << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "  <ImageData WholeExtent=\"0 " << cells[0] << " 0 " << cells[1] << " 0 " << cells[2] << "\" Origin=\""
      << origin.x << " " << origin.y << " " << origin.z << "\" Spacing=\"" << spacing.x << " " << spacing.y << " "
      << spacing.z << "\">\n"
      << "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">"
      << time << "</DataArray>\n    </FieldData>\n"
      << "    <Piece Extent=\"0 " << cells[0] << " 0 " << cells[1] << " 0 " << cells[2] << "\">\n      <CellData>\n";
  for (const auto& a : arrays) {
    xml << "        <DataArray type=\"Float32\" Name=\"" << a.name << "\" NumberOfComponents=\"" << a.components
        << "\" format=\"appended\" offset=\"" << appended.size() << "\"/>\n";
    const uint64_t bytes = a.values.size() * sizeof(float);
    appended.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    appended.append(reinterpret_cast<const char*>(a.values.data()), bytes);
  }
  xml << "      </CellData>\n    </Piece>\n  </ImageData>\n  <AppendedData encoding=\"raw\">\n   _";
  std::string out = xml.str();
  out += appended;
  out += "\n  </AppendedData>\n</VTKFile>\n";
  write_file_atomically(path, out);
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries) {
  std::ostringstream xml;
  xml.precision(10);
  xml << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
  for (const auto& [t, file] : entries)
    xml << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << file << "\"/>\n";
  xml << "  </Collection>\n</VTKFile>\n";
  write_file_atomically(path, xml.str());
}

const std::vector<double>* VtuData::find(const std::string& name) const {
  for (const auto& [n, v] : arrays)
    if (n == name) return &v;
  return nullptr;
}

namespace {

// The value of attribute `key` in an XML tag ("" when absent).
std::string xml_attribute(const std::string& tag, const std::string& key) {
  const auto k = tag.find(" " + key + "=\"");
  if (k == std::string::npos) return {};
  const auto b = k + key.size() + 3;
  return tag.substr(b, tag.find('"', b) - b);
}

// The raw appended arrays of a VTK XML file cohesim wrote: the points (if any) and the named arrays.
VtuData read_appended(const std::string& path, const std::string& text) {
  const auto mark = text.find("<AppendedData encoding=\"raw\">");
  const auto underscore = mark == std::string::npos ? mark : text.find('_', mark);
  if (underscore == std::string::npos) throw InputError(path + ": not a cohesim VTK file");
  const char* base = text.data() + underscore + 1;
  VtuData out;
  size_t pos = 0;
  bool in_points = false;
  while ((pos = text.find('<', pos)) != std::string::npos && pos < mark) {
    const auto end = text.find('>', pos);
    const std::string tag = text.substr(pos, end - pos + 1);
    pos = end;
    if (tag.rfind("<Points", 0) == 0) in_points = true;
    if (tag.rfind("</Points", 0) == 0) in_points = false;
    if (tag.rfind("<DataArray", 0) != 0 || xml_attribute(tag, "format") != "appended") continue;
    const size_t offset = std::stoull(xml_attribute(tag, "offset"));
    uint64_t bytes = 0;
    if (underscore + 1 + offset + 8 > text.size()) throw InputError(path + ": truncated file");
    std::memcpy(&bytes, base + offset, 8);
    if (underscore + 1 + offset + 8 + bytes > text.size()) throw InputError(path + ": truncated file");
    const std::string type = xml_attribute(tag, "type");
    std::vector<double> values;
    if (type == "Float64") {
      values.resize(bytes / 8);
      std::memcpy(values.data(), base + offset + 8, bytes);
    } else if (type == "Float32") {
      std::vector<float> floats(bytes / 4);
      std::memcpy(floats.data(), base + offset + 8, bytes);
      values.assign(floats.begin(), floats.end());
    } else if (type == "Int32") {
      std::vector<int32_t> ints(bytes / 4);
      std::memcpy(ints.data(), base + offset + 8, bytes);
      values.assign(ints.begin(), ints.end());
    } else if (type == "Int64") {
      std::vector<int64_t> ints(bytes / 8);
      std::memcpy(ints.data(), base + offset + 8, bytes);
      values.assign(ints.begin(), ints.end());
    } else {
      continue;
    }
    if (in_points) {
      for (size_t k = 0; k + 2 < values.size(); k += 3) out.points.push_back({values[k], values[k + 1], values[k + 2]});
    } else {
      out.arrays.emplace_back(xml_attribute(tag, "Name"), std::move(values));
    }
  }
  return out;
}

}  // namespace

std::vector<std::pair<double, std::string>> read_pvd(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": no such file");
  check_run_file(path);
  const std::string text = read_file(path);
  if (text.find("<VTKFile type=\"Collection\"") == std::string::npos)
    throw InputError(path + ": not a .pvd collection");
  std::vector<std::pair<double, std::string>> entries;
  for (size_t at = text.find("<DataSet"); at != std::string::npos; at = text.find("<DataSet", at + 1)) {
    const std::string tag = text.substr(at, text.find('>', at) - at);
    const std::string t = xml_attribute(tag, "timestep"), file = xml_attribute(tag, "file");
    char* end = nullptr;
    const double time = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || file.empty()) throw InputError(path + ": a DataSet without timestep or file");
    entries.emplace_back(time, file);
  }
  return entries;
}

size_t nearest_entry(const std::vector<std::pair<double, std::string>>& entries, double t) {
  size_t best = 0;
  for (size_t i = 1; i < entries.size(); ++i)
    if (std::fabs(entries[i].first - t) < std::fabs(entries[best].first - t)) best = i;
  return best;
}

VtuData read_particles_vtu(const std::string& path) {
  check_run_file(path);
  return read_appended(path, read_file(path));
}

CellImage read_cell_image(const std::string& path) {
  check_run_file(path);
  const std::string text = read_file(path);
  const auto at = text.find("<ImageData");
  if (at == std::string::npos) throw InputError(path + ": not a VTK image (.vti)");
  const std::string tag = text.substr(at, text.find('>', at) - at);
  CellImage img;
  int e[6] = {0, 0, 0, 0, 0, 0};
  double o[3] = {0, 0, 0}, s[3] = {0, 0, 0};
  if (std::sscanf(xml_attribute(tag, "WholeExtent").c_str(), "%d %d %d %d %d %d", &e[0], &e[1], &e[2], &e[3], &e[4],
                  &e[5]) != 6 ||
      std::sscanf(xml_attribute(tag, "Origin").c_str(), "%lf %lf %lf", &o[0], &o[1], &o[2]) != 3 ||
      std::sscanf(xml_attribute(tag, "Spacing").c_str(), "%lf %lf %lf", &s[0], &s[1], &s[2]) != 3)
    throw InputError(path + ": ImageData without extent, origin or spacing");
  img.origin = {o[0], o[1], o[2]}, img.spacing = {s[0], s[1], s[2]};
  img.cells = {e[1] - e[0], e[3] - e[2], e[5] - e[4]};
  img.data = read_appended(path, text);
  return img;
}

}  // namespace cohesim
