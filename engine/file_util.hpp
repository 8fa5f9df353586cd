// Files that are never seen half-written: write to a temporary name in the same folder, then rename.
#pragma once

#include <string>

namespace cohesim {

void write_file_atomically(const std::string& path, const std::string& content);
std::string read_file(const std::string& path);
// Creates a folder and its parents; InputError naming it and the reason when it cannot be made (an --out under
// a file, on a read-only file system, in /proc).
void make_directories(const std::string& path);

}  // namespace cohesim
