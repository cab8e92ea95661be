#include <fmt/format.h>

#include "app/commands.hpp"
#include "io/config.hpp"

namespace crumble {

int params_command() {
  fmt::print("{}", parameter_help());
  return 0;
}

}  // namespace crumble
