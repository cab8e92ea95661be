// The stage types: one line each.
#include "protocol/stage.hpp"

#include <stdexcept>

#include "protocol/stages/stages.hpp"

namespace crumble {

namespace {
struct Entry {
  const char* type;
  std::unique_ptr<Stage> (*make)();
};
template <class S>
std::unique_ptr<Stage> make() { return std::make_unique<S>(); }

constexpr Entry registry[] = {
    {"free", &make<FreeStage>},          // free flight for a given time
    {"compress", &make<CompressStage>},  // Fig. 2 (1)
    {"relax", &make<RelaxStage>},        // Fig. 2 (2)
    {"fracture", &make<FractureStage>},  // Fig. 2 (3)
};
}  // namespace

std::unique_ptr<Stage> make_stage(const std::string& type) {
  for (const auto& r : registry)
    if (type == r.type) return r.make();
  throw std::runtime_error("unknown stage type '" + type + "'");
}

std::vector<std::string> registered_stage_types() {
  std::vector<std::string> out;
  for (const auto& r : registry) out.emplace_back(r.type);
  return out;
}

}  // namespace crumble
