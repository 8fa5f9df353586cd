// A line chart from a CSV of series, drawn with the project's chart code (render/chart.hpp), for the figures
// the study scripts make (bench/paper_reproduction.py).
//
// Usage: bench_chart_csv SERIES.csv OUT.png TITLE X_LABEL Y_LABEL [WIDTH HEIGHT]
// SERIES.csv: a header line, then rows `label,colour,style,x,y,lo,hi`; rows of one label form one series, in
// file order (labels hold no comma). colour: #rrggbb; style: line, thin (a 1-px line left out of the legend) or
// markers; lo and hi: a band under the line, or empty.
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "render/chart.hpp"
#include "video/image_io.hpp"

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string field;
  while (std::getline(s, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double number(const std::string& text, const std::string& where) {
  size_t used = 0;
  const double v = std::stod(text, &used);
  if (used != text.size()) throw std::runtime_error(where + ": '" + text + "' is not a number");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6 && argc != 8) {
    std::fprintf(stderr, "usage: bench_chart_csv SERIES.csv OUT.png TITLE X_LABEL Y_LABEL [WIDTH HEIGHT]\n");
    return 2;
  }
  try {
    std::ifstream in(argv[1]);
    if (!in) throw std::runtime_error(std::string(argv[1]) + ": cannot read");
    cohesim::render::Chart chart;
    chart.title = argv[3], chart.x_label = argv[4], chart.y_label = argv[5];
    std::map<std::string, size_t> index;
    std::string line;
    std::getline(in, line);  // header
    for (int row = 2; std::getline(in, line); ++row) {
      if (line.empty()) continue;
      const std::string where = std::string(argv[1]) + ":" + std::to_string(row);
      const auto f = split(line);
      if (f.size() != 7) throw std::runtime_error(where + ": expected 7 fields, found " + std::to_string(f.size()));
      auto [it, fresh] = index.try_emplace(f[0], chart.series.size());
      if (fresh) {
        cohesim::render::ChartSeries s;
        s.label = f[2] == "thin" ? "" : f[0];
        unsigned rgb = 0;
        if (f[1].size() != 7 || f[1][0] != '#' || std::sscanf(f[1].c_str() + 1, "%x", &rgb) != 1)
          throw std::runtime_error(where + ": colour '" + f[1] + "' is not #rrggbb");
        s.colour = {float((rgb >> 16) & 255) / 255.f, float((rgb >> 8) & 255) / 255.f, float(rgb & 255) / 255.f};
        if (f[2] != "line" && f[2] != "thin" && f[2] != "markers")
          throw std::runtime_error(where + ": style '" + f[2] + "' is not line, thin or markers");
        s.markers = f[2] == "markers";
        s.width = f[2] == "thin" ? 1.0f : 2.5f;
        chart.series.push_back(s);
      }
      auto& s = chart.series[it->second];
      s.x.push_back(number(f[3], where)), s.y.push_back(number(f[4], where));
      if (!f[5].empty()) s.lo.push_back(number(f[5], where)), s.hi.push_back(number(f[6], where));
      if (!s.lo.empty() && s.lo.size() != s.x.size())
        throw std::runtime_error(where + ": series '" + f[0] + "' has a band on some rows only");
    }
    const int w = argc == 8 ? std::stoi(argv[6]) : 1200, h = argc == 8 ? std::stoi(argv[7]) : 700;
    const auto image = cohesim::render::draw_chart(chart, w, h);
    cohesim::video::write_png(argv[2], image.width, image.height, image.rgb.data());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_chart_csv: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
