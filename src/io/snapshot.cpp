#include "io/snapshot.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <stdexcept>

#include <fmt/format.h>

namespace crumble {

namespace {
struct File {
  explicit File(const std::string& p) : f(std::fopen(p.c_str(), "w")), path(p) {
    if (!f) throw std::runtime_error(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
  }
  ~File() {
    if (f) std::fclose(f);
  }
  // Closes; a failed write anywhere before (e.g. a full disk) is reported here.
  void finish() {
    const bool bad = std::ferror(f) != 0;
    const int err = errno;
    const int rc = std::fclose(f);
    f = nullptr;
    if (bad || rc != 0) throw std::runtime_error(fmt::format("cannot write '{}': {}", path, std::strerror(bad ? err : errno)));
  }
  std::FILE* f;
  std::string path;
};

template <class F>
void data_array(std::FILE* f, const char* type, const char* name, int comps, std::size_t n, F&& value) {
  fmt::print(f, "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">\n", type, name,
             comps);
  for (std::size_t i = 0; i < n; ++i) fmt::print(f, "{}\n", value(i));
  fmt::print(f, "        </DataArray>\n");
}
}  // namespace

void write_vtu(const std::string& path, const Particles& p, const SnapshotFields& sf, double time, std::int64_t step) {
  File out(path);
  std::FILE* f = out.f;
  const std::size_t n = p.size();
  fmt::print(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
  fmt::print(f, "  <UnstructuredGrid>\n    <FieldData>\n");
  fmt::print(f, "      <DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" format=\"ascii\">{:.17g}</DataArray>\n", time);
  fmt::print(f, "      <DataArray type=\"Int64\" Name=\"STEP\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>\n", step);
  fmt::print(f, "    </FieldData>\n    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  fmt::print(f, "      <Points>\n");
  data_array(f, "Float64", "position", 3, n, [&](std::size_t i) { return fmt::format("{:.10g} {:.10g} 0", p.x[i], p.y[i]); });
  fmt::print(f, "      </Points>\n      <Cells>\n");
  data_array(f, "Int64", "connectivity", 1, n, [&](std::size_t i) { return fmt::format("{}", i); });
  data_array(f, "Int64", "offsets", 1, n, [&](std::size_t i) { return fmt::format("{}", i + 1); });
  data_array(f, "UInt8", "types", 1, n, [&](std::size_t) { return std::string("1"); });  // VTK_VERTEX
  fmt::print(f, "      </Cells>\n      <PointData Scalars=\"radius\">\n");
  data_array(f, "Int64", "id", 1, n, [&](std::size_t i) { return fmt::format("{}", p.id[i]); });
  data_array(f, "Float64", "radius", 1, n, [&](std::size_t i) { return fmt::format("{:.10g}", p.radius[i]); });
  data_array(f, "Float64", "velocity", 3, n, [&](std::size_t i) { return fmt::format("{:.10g} {:.10g} 0", p.vx[i], p.vy[i]); });
  data_array(f, "Float64", "omega", 1, n, [&](std::size_t i) { return fmt::format("{:.10g}", p.omega[i]); });
  data_array(f, "Int32", "group", 1, n, [&](std::size_t i) { return fmt::format("{}", int(p.group[i])); });
  data_array(f, "Int32", "contacts", 1, n, [&](std::size_t i) { return fmt::format("{}", sf.contacts.empty() ? 0 : sf.contacts[i]); });
  data_array(f, "Int32", "broken", 1, n, [&](std::size_t i) { return fmt::format("{}", sf.broken.empty() ? 0 : sf.broken[i]); });
  fmt::print(f, "      </PointData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
  out.finish();
}

void write_lammps_dump(const std::string& path, const Particles& p, const Box& box, const SnapshotFields& sf,
                       std::int64_t step) {
  File out(path);
  std::FILE* f = out.f;
  const std::size_t n = p.size();
  double ylo = box.ylo, yhi = box.yhi;
  if (n) {
    const auto [mn, mx] = std::minmax_element(p.y.begin(), p.y.end());
    const double amax = *std::max_element(p.radius.begin(), p.radius.end());
    ylo = std::min(ylo, *mn - amax);
    yhi = std::max(yhi, *mx + amax);
  }
  fmt::print(f, "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\n", step, n);
  fmt::print(f, "ITEM: BOX BOUNDS pp {} pp\n{:.10g} {:.10g}\n{:.10g} {:.10g}\n-1e-4 1e-4\n", box.periodic_y ? "pp" : "ff",
             box.xlo, box.xhi, ylo, yhi);
  fmt::print(f, "ITEM: ATOMS id type x y z radius vx vy omegaz contacts broken\n");
  for (std::size_t i = 0; i < n; ++i)
    fmt::print(f, "{} {} {:.17g} {:.17g} 0 {:.10g} {:.17g} {:.17g} {:.17g} {} {}\n", p.id[i], int(p.group[i]) + 1, p.x[i],
               p.y[i], p.radius[i], p.vx[i], p.vy[i], p.omega[i], sf.contacts.empty() ? 0 : sf.contacts[i],
               sf.broken.empty() ? 0 : sf.broken[i]);
  out.finish();
}

}  // namespace crumble
