#include "core/particles.hpp"

#include "core/reduce.hpp"
#include "core/units.hpp"

namespace crumble {

void Particles::resize(std::size_t n) {
  for (auto* v : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &radius, &inv_mass, &inv_inertia, &mass})
    v->resize(n, 0.0);
  group.resize(n, 0);
  id.resize(n, 0);
}

void Particles::add(double px, double py, double a, double pvx, double pvy, double w, Group g, double rho,
                    std::int64_t pid) {
  x.push_back(px);
  y.push_back(py);
  vx.push_back(pvx);
  vy.push_back(pvy);
  omega.push_back(w);
  fx.push_back(0.0);
  fy.push_back(0.0);
  torque.push_back(0.0);
  radius.push_back(a);
  const double m = sphere_mass(rho, a);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / sphere_inertia(m, a));
  group.push_back(static_cast<std::uint8_t>(g));
  id.push_back(pid);
}

template <class T>
static void apply_order(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& tmp) {
  tmp.resize(v.size());
  const std::size_t n = order.size();
#pragma omp parallel for schedule(static) if (n > parallel_min)
  for (std::size_t k = 0; k < n; ++k) tmp[k] = v[order[k]];
  v.swap(tmp);
}

void Particles::permute(const std::vector<std::uint32_t>& order) {
  std::vector<double> td;
  for (auto* v : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &radius, &inv_mass, &inv_inertia, &mass})
    apply_order(*v, order, td);
  std::vector<std::uint8_t> tg;
  apply_order(group, order, tg);
  std::vector<std::int64_t> ti;
  apply_order(id, order, ti);
}

}  // namespace crumble
