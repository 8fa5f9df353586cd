#include "engine/particle_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "engine/errors.hpp"
#include "engine/file_util.hpp"

namespace cohesim {
namespace {

constexpr uint64_t kMaxParticleIds = 4294967295;  // ids are 32-bit

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  if (sep == ' ') {
    while (in >> field) out.push_back(field);
    return out;
  }
  while (std::getline(in, field, sep)) {
    field.erase(0, field.find_first_not_of(" \t\r"));
    field.erase(field.find_last_not_of(" \t\r") + 1);
    out.push_back(field);
  }
  return out;
}

double parse_number(const std::string& text, const std::string& where) {
  size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    throw InputError(where + ": '" + text + "' is not a number");
  return v;
}

void check_particle(const Vec3&, double r, double rho, const std::string& where) {
  if (!(r > 0.0)) throw InputError(where + ": radius must be > 0");
  if (!(rho > 0.0)) throw InputError(where + ": density must be > 0");
}

}  // namespace

Particles read_particle_csv(const std::string& path, double default_density) {
  if (std::filesystem::is_directory(path)) throw InputError(path + ": is a directory, not a particle file");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the particle file");
  return read_particle_csv(in, path, default_density);
}

Particles parse_particle_csv(const std::string& text, const std::string& path, double default_density) {
  std::istringstream in(text);
  return read_particle_csv(in, path, default_density);
}

Particles read_particle_csv(std::istream& in, const std::string& path, double default_density) {
  std::string line;
  std::map<std::string, size_t> column;
  size_t line_no = 0;
  Particles p;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto fields = split(line, ',');
    const std::string where = path + ":" + std::to_string(line_no);
    if (column.empty()) {
      for (size_t c = 0; c < fields.size(); ++c) column[fields[c]] = c;
      for (const char* need : {"x_m", "y_m", "z_m", "radius_m"})
        if (!column.count(need))
          throw InputError(where + ": header lacks column '" + need + "' (need x_m,y_m,z_m,radius_m[,density_kg_m3])");
      continue;
    }
    if (fields.size() != column.size())
      throw InputError(where + ": expected " + std::to_string(column.size()) + " fields, found " +
                       std::to_string(fields.size()));
    const Vec3 x{parse_number(fields[column["x_m"]], where), parse_number(fields[column["y_m"]], where),
                 parse_number(fields[column["z_m"]], where)};
    const double r = parse_number(fields[column["radius_m"]], where);
    const double rho =
        column.count("density_kg_m3") ? parse_number(fields[column["density_kg_m3"]], where) : default_density;
    check_particle(x, r, rho, where);
    if (p.size() >= size_t(kMaxParticleIds)) throw InputError(where + ": more particles than 32-bit ids can number");
    p.add(x, r, rho);
  }
  if (column.empty()) throw InputError(path + ": empty particle file (no header)");
  if (p.size() == 0) throw InputError(path + ": no particles");
  return p;
}

void write_particle_csv(const std::string& path, const Particles& p, const std::string& comment) {
  write_file_atomically(path, particle_csv_text(p, comment));
}

std::string particle_csv_text(const Particles& p, const std::string& comment) {
  std::vector<size_t> by_id(p.size());
  for (size_t i = 0; i < p.size(); ++i) by_id[p.id[i]] = i;
  std::ostringstream out;
  out.precision(17);
  if (!comment.empty()) out << "# " << comment << "\n";
  out << "x_m,y_m,z_m,radius_m,density_kg_m3\n";
  for (size_t i : by_id)
    out << p.position[i].x << "," << p.position[i].y << "," << p.position[i].z << "," << p.radius[i] << ","
        << p.density[i] << "\n";
  return out.str();
}

Particles read_liggghts_dump(const std::string& path, double default_density) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the LIGGGHTS dump");
  std::string line;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows, last;
  size_t line_no = 0;
  bool in_atoms = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.rfind("ITEM:", 0) == 0) {
      in_atoms = line.rfind("ITEM: ATOMS", 0) == 0;
      if (line.rfind("ITEM: TIMESTEP", 0) == 0 && !rows.empty()) last.swap(rows), rows.clear();
      if (in_atoms) {
        auto f = split(line.substr(11), ' ');
        columns = f;
      }
      continue;
    }
    if (!in_atoms) continue;
    auto f = split(line, ' ');
    if (f.empty()) continue;
    if (f.size() != columns.size())
      throw InputError(path + ":" + std::to_string(line_no) + ": expected " + std::to_string(columns.size()) +
                       " fields");
    std::vector<double> row;
    for (auto& s : f) row.push_back(parse_number(s, path + ":" + std::to_string(line_no)));
    rows.push_back(std::move(row));
  }
  if (!rows.empty()) last.swap(rows);
  auto col = [&](const char* name) -> long {
    auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? -1 : long(it - columns.begin());
  };
  const long cx = col("x"), cy = col("y"), cz = col("z"), cr = col("radius"), cid = col("id"), crho = col("density");
  if (cx < 0 || cy < 0 || cz < 0 || cr < 0)
    throw InputError(path + ": the dump needs columns x y z radius (dump custom ... id x y z radius)");
  if (last.empty()) throw InputError(path + ": no atoms in the dump");
  if (cid >= 0)
    std::stable_sort(last.begin(), last.end(), [&](auto& a, auto& b) { return a[size_t(cid)] < b[size_t(cid)]; });
  Particles p;
  for (const auto& row : last) {
    const double rho = crho >= 0 ? row[size_t(crho)] : default_density;
    check_particle({}, row[size_t(cr)], rho, path);
    p.add({row[size_t(cx)], row[size_t(cy)], row[size_t(cz)]}, row[size_t(cr)], rho);
  }
  return p;
}

}  // namespace cohesim
