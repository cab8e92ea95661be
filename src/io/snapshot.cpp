#include "io/snapshot.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace crumble {

namespace {
struct File {
  explicit File(const std::string& p) : f(std::fopen(p.c_str(), "wb")), path(p) {
    if (!f) throw std::runtime_error(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
  }
  ~File() {
    if (f) std::fclose(f);
  }
  void write(const void* data, std::size_t n) {
    if (n && std::fwrite(data, 1, n, f) != n)
      throw std::runtime_error(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
  }
  void write(const fmt::memory_buffer& b) { write(b.data(), b.size()); }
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

// One VTU data array: its header attributes and the values as raw bytes.
struct Array {
  const char* type;
  const char* name;
  int comps;
  std::size_t elem;  // bytes per value
  std::vector<unsigned char> bytes;
  void (*text)(fmt::memory_buffer&, const unsigned char*, std::size_t n);  // ASCII of n values
};

template <class T>
Array make_array(const char* type, const char* name, int comps, const std::vector<T>& v) {
  Array a{type, name, comps, sizeof(T), std::vector<unsigned char>(v.size() * sizeof(T)), nullptr};
  if (!v.empty()) std::memcpy(a.bytes.data(), v.data(), a.bytes.size());
  a.text = [](fmt::memory_buffer& b, const unsigned char* data, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      T x;
      std::memcpy(&x, data + i * sizeof(T), sizeof(T));
      if constexpr (std::is_floating_point_v<T>) fmt::format_to(std::back_inserter(b), "{:.10g} ", x);
      else fmt::format_to(std::back_inserter(b), "{} ", static_cast<long long>(x));
      if ((i + 1) % 12 == 0) b.push_back('\n');
    }
    b.push_back('\n');
  };
  return a;
}

template <class T>
std::vector<T> per_slot(std::size_t n, const std::vector<std::uint32_t>& v) {
  std::vector<T> o(n, 0);
  for (std::size_t i = 0; i < n && i < v.size(); ++i) o[i] = static_cast<T>(v[i]);
  return o;
}
}  // namespace

VtuFormat vtu_format_from(const std::string& name) {
  if (name == "binary") return VtuFormat::Binary;
  if (name == "ascii") return VtuFormat::Ascii;
  throw std::invalid_argument(fmt::format("output.vtu_format = \"{}\" is not one of: binary, ascii", name));
}

void write_vtu(const std::string& path, const Particles& p, const SnapshotFields& sf, double time, std::int64_t step,
               VtuFormat format) {
  const std::size_t n = p.size();
  std::vector<double> xyz(3 * n, 0.0), v3(3 * n, 0.0);
  if (n >= (1ull << 31)) throw std::runtime_error("write_vtu: more than 2^31 powders");
  std::vector<std::int32_t> conn(n), offs(n);
  std::vector<std::int32_t> group(n);
  for (std::size_t i = 0; i < n; ++i) {
    xyz[3 * i] = p.x[i], xyz[3 * i + 1] = p.y[i];
    v3[3 * i] = p.vx[i], v3[3 * i + 1] = p.vy[i];
    conn[i] = static_cast<std::int32_t>(i), offs[i] = static_cast<std::int32_t>(i + 1);
    group[i] = p.group[i];
  }
  Array points = make_array("Float64", "position", 3, xyz);
  std::vector<Array> cells;
  cells.push_back(make_array("Int32", "connectivity", 1, conn));
  cells.push_back(make_array("Int32", "offsets", 1, offs));
  cells.push_back(make_array("UInt8", "types", 1, std::vector<std::uint8_t>(n, 1)));  // VTK_VERTEX
  std::vector<Array> data;
  data.push_back(make_array("Int64", "id", 1, p.id));
  data.push_back(make_array("Float64", "radius", 1, p.radius));
  data.push_back(make_array("Float64", "velocity", 3, v3));
  data.push_back(make_array("Float64", "omega", 1, p.omega));
  data.push_back(make_array("Int32", "group", 1, group));
  data.push_back(make_array("Int32", "contacts", 1, per_slot<std::int32_t>(n, sf.contacts)));
  data.push_back(make_array("Int32", "broken", 1, per_slot<std::int32_t>(n, sf.broken)));

  const bool bin = format == VtuFormat::Binary;
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  std::uint64_t offset = 0;  // of the next array in the appended block
  auto header = [&](const Array& a) {
    fmt::format_to(out, "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" ", a.type, a.name, a.comps);
    if (bin) {
      fmt::format_to(out, "format=\"appended\" offset=\"{}\"/>\n", offset);
      offset += sizeof(std::uint64_t) + a.bytes.size();
    } else {
      fmt::format_to(out, "format=\"ascii\">\n");
      a.text(b, a.bytes.data(), a.bytes.size() / a.elem);
      fmt::format_to(out, "        </DataArray>\n");
    }
  };
  fmt::format_to(out, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                      "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n");
  fmt::format_to(out, "  <UnstructuredGrid>\n    <FieldData>\n");
  fmt::format_to(out, "      <DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" format=\"ascii\">{:.17g}</DataArray>\n", time);
  fmt::format_to(out, "      <DataArray type=\"Int64\" Name=\"STEP\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>\n", step);
  fmt::format_to(out, "    </FieldData>\n    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n      <Points>\n", n, n);
  header(points);
  fmt::format_to(out, "      </Points>\n      <Cells>\n");
  for (const auto& a : cells) header(a);
  fmt::format_to(out, "      </Cells>\n      <PointData Scalars=\"radius\">\n");
  for (const auto& a : data) header(a);
  fmt::format_to(out, "      </PointData>\n    </Piece>\n  </UnstructuredGrid>\n");
  File f(path);
  if (bin) {
    fmt::format_to(out, "  <AppendedData encoding=\"raw\">\n   _");
    f.write(b);
    auto raw = [&](const Array& a) {
      const std::uint64_t size = a.bytes.size();
      f.write(&size, sizeof size);
      f.write(a.bytes.data(), a.bytes.size());
    };
    raw(points);
    for (const auto& a : cells) raw(a);
    for (const auto& a : data) raw(a);
    b.clear();
    fmt::format_to(out, "\n  </AppendedData>\n");
  }
  fmt::format_to(out, "</VTKFile>\n");
  f.write(b);
  f.finish();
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
    fmt::print(f, "{} {} {:.17g} {:.17g} 0 {:.10g} {:.17g} {:.17g} {:.17g} {} {}\n", p.id[i] + 1, int(p.group[i]) + 1, p.x[i],
               p.y[i], p.radius[i], p.vx[i], p.vy[i], p.omega[i], sf.contacts.empty() ? 0 : sf.contacts[i],
               sf.broken.empty() ? 0 : sf.broken[i]);
  out.finish();
}

}  // namespace crumble
