// Text split into its fields: a comma-separated list of names, as options and case keys give them
// ("front,top", "release,time_origin"), and the cells of a line of cohesim's own CSV files (no quoting).
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace cohesim {

// The items between the commas, in order; empty items dropped ("a,,b" is {a, b}).
inline std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) items.push_back(item);
  return items;
}

// The cells of one CSV line, empty cells kept but a trailing one ("a,b," is {a, b}).
inline std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

}  // namespace cohesim
