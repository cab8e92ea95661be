#pragma once
// Crack powders and crack clusters (section 4, Fig. 3).
//
// A powder is a crack powder when it has lost at least `threshold` of the contacts
// it had at the start of the fracture stage (a contact of the initial network that
// is absent from the final one). Crack clusters are the connected components of the
// crack powders in the initial contact network; clusters of fewer than
// `min_cluster` powders are dropped ("small cracks involving less than 7 powders
// are extracted").
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "analysis/contact_pair.hpp"

namespace crumble {

struct CrackOptions {
  int threshold = 1;    // initial contacts a powder must lose to be a crack powder
  int min_cluster = 7;  // smallest cluster kept
};

struct CrackResult {
  std::vector<int> lost;               // per powder: initial contacts lost
  std::vector<std::uint8_t> crack;     // per powder: lost >= threshold (before the size cut)
  std::vector<std::uint8_t> kept;      // per powder: crack powder in a kept cluster
  std::vector<int> cluster;            // per powder: kept cluster label 0.., or -1
  std::vector<std::size_t> cluster_sizes;  // per kept cluster, labels ordered by lowest powder index
  std::size_t n_crack = 0;             // crack powders before the size cut
  std::size_t n_kept = 0;              // crack powders in kept clusters
  std::size_t n_dropped_clusters = 0;  // clusters smaller than min_cluster
  std::size_t n_dropped_powders = 0;   // crack powders in them
};

// Powders named by id: ids[i] is the id of powder i (results are indexed by i);
// contact pairs hold ids. Throws std::invalid_argument on duplicate ids, an unknown
// id, a self-contact, or a threshold / min_cluster below 1. Duplicated pairs (in
// either order) count once. Contacts of the final network absent from the initial
// one are ignored.
CrackResult find_cracks(std::span<const std::int64_t> ids, std::span<const ContactPair> initial,
                        std::span<const ContactPair> final_contacts, const CrackOptions& options = {});

// Powders named by index 0 .. n-1 (contact pairs hold indices).
CrackResult find_cracks(std::size_t n, std::span<const ContactPair> initial, std::span<const ContactPair> final_contacts,
                        const CrackOptions& options = {});

}  // namespace crumble
