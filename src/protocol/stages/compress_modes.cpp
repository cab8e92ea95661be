// The compression modes: one line each. The position is the id stored in checkpoints:
// append new modes, never reorder.
#include "protocol/stages/compress_modes.hpp"

#include <stdexcept>

namespace crumble {

namespace {
struct Entry {
  const char* name;
  std::unique_ptr<CompressMode> (*make)();
};
constexpr Entry registry[] = {
    {"piston", &make_piston_mode},        // a flat top wall pushed by P_e (a compaction front)
    {"affine", &make_affine_mode},        // the height shrinks, every y remapped, rate driven to P_e
    {"isotropic", &make_isotropic_mode},  // height and periodic width shrink, each rate driven to P_e
};
constexpr std::size_t count = sizeof(registry) / sizeof(registry[0]);
}  // namespace

std::uint8_t compress_mode_id(const std::string& name) {
  for (std::size_t k = 0; k < count; ++k)
    if (name == registry[k].name) return static_cast<std::uint8_t>(k);
  std::string known;
  for (const auto& r : registry) known += (known.empty() ? "" : ", ") + std::string(r.name);
  throw std::runtime_error("stage.compress.mode = '" + name + "' is not a compression mode (known: " + known + ")");
}

std::unique_ptr<CompressMode> make_compress_mode(const std::string& name) { return registry[compress_mode_id(name)].make(); }

std::unique_ptr<CompressMode> make_compress_mode(std::uint8_t id) {
  if (id >= count) throw std::runtime_error("inconsistent content: compression mode id " + std::to_string(id) + " is unknown");
  return registry[id].make();
}

std::vector<std::string> registered_compress_modes() {
  std::vector<std::string> out;
  for (const auto& r : registry) out.emplace_back(r.name);
  return out;
}

}  // namespace crumble
