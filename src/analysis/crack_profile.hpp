#pragma once
// Where the cracks are (reading 7 and Fig. 3's claims): the share of the kept crack
// powders in each of `bands` equal height bands between the lowest and the highest
// powder centre. Evenly scattered cracks give 1/bands per band; failure along the
// fixed (black) layer puts most of them in the lowest band.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace crumble {

// y: every powder's centre height; kept: 1 for a kept crack powder. Empty result when
// no powder is kept. Throws std::invalid_argument when the sizes differ or bands < 1.
std::vector<double> crack_height_profile(std::span<const double> y, std::span<const std::uint8_t> kept,
                                         std::size_t bands = 10);

}  // namespace crumble
