#pragma once
// One contact of a contact network: two powders, named by id or by index as the
// function taking it says. Order within the pair does not matter.
#include <cstdint>

namespace crumble {

struct ContactPair {
  std::int64_t a = 0, b = 0;
};

}  // namespace crumble
