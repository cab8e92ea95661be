#include "contact/pair_kernel.hpp"

#include "core/reduce.hpp"

#include <cmath>

namespace crumble {

namespace {

template <class Adh>
std::size_t pair_forces_impl(const Particles& p, const Box& box, ContactList& cl, const ContactParams& cp,
                             double dt) {
  const std::size_t np = cl.size();
  const double lx = box.lx(), ly = box.ly();
  const double* __restrict X = p.x.data();
  const double* __restrict Y = p.y.data();
  const double* __restrict VX = p.vx.data();
  const double* __restrict VY = p.vy.data();
  const double* __restrict W = p.omega.data();
  const double* __restrict R = p.radius.data();
  const std::uint32_t* __restrict I = cl.i.data();
  const std::uint32_t* __restrict J = cl.j.data();
  const std::int8_t* __restrict IMX = cl.imx.data();
  const std::int8_t* __restrict IMY = cl.imy.data();
  const double* __restrict KH = cl.kh.data();
  const double* __restrict PULL = cl.pull.data();
  double* __restrict DS = cl.ds.data();
  double* __restrict DMAX = cl.dmax.data();
  double* __restrict FX = cl.fx.data();
  double* __restrict FY = cl.fy.data();
  double* __restrict FS = cl.fs.data();
  std::uint8_t* __restrict TOUCH = cl.touching.data();
  const ContactParams c = cp;
  std::size_t count = 0;
#pragma omp parallel for simd schedule(static) reduction(+ : count) if (np > parallel_min)
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t a = I[k], b = J[k];
    const double dx = X[b] + IMX[k] * lx - X[a];
    const double dy = Y[b] + IMY[k] * ly - Y[a];
    const double r2 = dx * dx + dy * dy;
    const double sa = R[a] + R[b];
    const bool touch = r2 < sa * sa;
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    const double nx = dx * inv_r, ny = dy * inv_r;
    const double dvx = VX[b] - VX[a], dvy = VY[b] - VY[a];
    PairKinematics kin;
    kin.d = touch ? sa - r : 0.0;
    kin.ddot = -(dvx * nx + dvy * ny);
    kin.vt = (dvy * nx - dvx * ny) - (W[a] * R[a] + W[b] * R[b]);
    ContactHistory h{DS[k], DMAX[k]};
    const PairForce f = ContactLaw<Adh>::eval(c, KH[k], PULL[k], kin, dt, h);
    const double fn = touch ? f.fn : 0.0;
    const double fs = touch ? f.fs : 0.0;
    DS[k] = touch ? h.ds : 0.0;
    DMAX[k] = touch ? h.dmax : 0.0;
    FX[k] = -fn * nx - fs * ny;
    FY[k] = -fn * ny + fs * nx;
    FS[k] = fs;
    TOUCH[k] = touch;
    count += touch ? 1 : 0;
  }
  return count;
}

}  // namespace

std::size_t pair_forces(const Particles& p, const Box& box, ContactList& cl, const ContactParams& cp, double dt) {
  return cp.chi > 0.0 ? pair_forces_impl<PaperAdhesion>(p, box, cl, cp, dt)
                      : pair_forces_impl<NoAdhesion>(p, box, cl, cp, dt);
}

void gather_forces(Particles& p, const ContactList& cl) {
  const std::size_t n = p.size();
  const std::uint32_t* __restrict IS = cl.istart.data();
  const std::uint32_t* __restrict JS = cl.jstart.data();
  const std::uint32_t* __restrict JP = cl.jpairs.data();
  const double* __restrict FX = cl.fx.data();
  const double* __restrict FY = cl.fy.data();
  const double* __restrict FS = cl.fs.data();
  double* __restrict PFX = p.fx.data();
  double* __restrict PFY = p.fy.data();
  double* __restrict PT = p.torque.data();
  const double* __restrict R = p.radius.data();
#pragma omp parallel for schedule(static) if (n > parallel_min)
  for (std::size_t a = 0; a < n; ++a) {
    double fx = 0.0, fy = 0.0, ts = 0.0;
    for (std::uint32_t k = IS[a]; k < IS[a + 1]; ++k) {
      fx += FX[k];
      fy += FY[k];
      ts += FS[k];
    }
    for (std::uint32_t q = JS[a]; q < JS[a + 1]; ++q) {
      const std::uint32_t k = JP[q];
      fx -= FX[k];
      fy -= FY[k];
      ts += FS[k];
    }
    PFX[a] = fx;
    PFY[a] = fy;
    PT[a] = R[a] * ts;  // torque a_i f_s (MODEL.md "Tangential force")
  }
}

}  // namespace crumble
