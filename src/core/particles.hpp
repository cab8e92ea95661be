#pragma once
// Particle data as structure of arrays.
#include <cstdint>
#include <vector>

namespace crumble {

enum class Group : std::uint8_t { Free = 0, Fixed = 1, Rigid = 2 };

struct Particles {
  std::vector<double> x, y, vx, vy, omega;   // state
  std::vector<double> fx, fy, torque;        // accumulated loads
  std::vector<double> radius, inv_mass, inv_inertia, mass;
  std::vector<std::uint8_t> group;           // Group
  std::vector<std::int64_t> id;              // stable identity (survives sorting)

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  // Appends one powder with mass and inertia from density rho.
  void add(double x, double y, double a, double vx, double vy, double w, Group g, double rho, std::int64_t id);
  // Reorders all arrays: new slot k holds old slot order[k].
  void permute(const std::vector<std::uint32_t>& order);
  Group group_of(std::size_t i) const { return static_cast<Group>(group[i]); }
};

}  // namespace crumble
