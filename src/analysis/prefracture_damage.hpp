#pragma once
// The sample whole before the fracture (the paper: "the powder materials may not be
// broken before the proper shear force"): the contacts of the network the compression
// formed that are gone when the fracture stage begins. Pairs inside one boundary layer
// are left out (the layer is one body; neighbor/contact_list.hpp skip_pair).
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace crumble {

struct PrefractureDamage {
  std::size_t formed_contacts = 0;  // pairs of the formed network (layers' own pairs left out)
  std::size_t lost_contacts = 0;    // ... of which no longer touch
  std::size_t free_powders = 0;     // free powders (not in a layer)
  std::size_t damaged_free = 0;     // ... that lost at least one contact
  std::vector<std::uint8_t> damaged;  // per powder (index of p): lost at least one contact
  // Share of the free powders that lost a contact (0 without free powders).
  double damaged_fraction() const;
  // Keys for summary.json: prefracture_formed_contacts, prefracture_lost_contacts,
  // prefracture_damaged_fraction.
  std::vector<std::pair<std::string, std::string>> json_items() const;
};

// formed, now: id pairs (any order within a pair), e.g. Engine::touching_pairs() at the
// end of the compression and at the start of the fracture; groups are read from p.
// Throws std::invalid_argument on an id that p does not hold.
PrefractureDamage prefracture_damage(const Particles& p, const std::vector<std::pair<std::int64_t, std::int64_t>>& formed,
                                     const std::vector<std::pair<std::int64_t, std::int64_t>>& now);

// A crack map of the state with the damaged powders black (crack_map_relax.png).
void write_prefracture_map(const std::string& path, const Particles& p, const Box& box, const PrefractureDamage& d,
                           int width_px, const std::string& title);

}  // namespace crumble
