// Debian's LAMMPS 2022 headers call fmt::make_args_checked, which fmt 9 removed; this
// restores it so they compile. Include before any LAMMPS header. liblammps itself was
// built with LAMMPS's own fmt 7 (fmt::v7_lmp): its formatting overloads (error->all(FLERR,
// "format {}", x), utils::logmesg(lmp, "{}", x)) do not link; pass a std::string instead.
#pragma once
#include <fmt/format.h>
#if FMT_VERSION >= 90000
namespace fmt {
template <typename... Args, typename S>
auto make_args_checked(const S&, const remove_reference_t<Args>&... args) {
  return make_format_args(args...);
}
}  // namespace fmt
#endif
