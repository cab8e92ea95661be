#include "io/csv_header.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

namespace crumble {

void widen_csv_header(const std::string& path, const std::string& header) {
  std::ifstream in(path);
  std::string first;
  if (!in || !std::getline(in, first) || first == header) return;
  if (header.rfind(first + ",", 0) != 0)
    throw std::runtime_error(
        fmt::format("'{}': its header is neither the one this build writes nor a prefix of it:\n  {}\n  {}", path, first,
                    header));
  const auto added = std::count(header.begin() + static_cast<std::ptrdiff_t>(first.size()), header.end(), ',');
  const std::string pad(static_cast<std::size_t>(added), ',');
  std::string out = header + "\n", line;
  while (std::getline(in, line)) out += line + pad + "\n";
  in.close();
  std::ofstream f(path, std::ios::trunc);
  f << out;
  if (!f) throw std::runtime_error(fmt::format("cannot rewrite '{}'", path));
}

}  // namespace crumble
