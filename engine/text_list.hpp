// A comma-separated list of names, as options and case keys give them ("front,top", "release,time_origin").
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

}  // namespace cohesim
