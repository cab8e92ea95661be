/* pair_style crumble (docs/lammps.md). One pair (i, j), n from i to j, t = z x n in 2D:
   overlap d = a_i + a_j - r, Hertz f_el = k_H d^1.5 (eq. 3), f_in = max(0, f_el + eta_n dd/dt)
   (eq. 1), the departure shift f_in - k_H d0^1.5 (section 2), the tangential spring
   f_s = K_s d_s + eta_s dd_s/dt capped at the Coulomb limit (eq. 2). In 2D the law is
   crumble::ContactLaw itself, on the pair's scalar kinematics; in 3D the normal part and
   the cap are crumble's and d_s is a vector, turned into the contact plane each step. */
#include "pair_crumble.h"

#include <cmath>
#include <cstring>
#include <string>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

using namespace LAMMPS_NS;
using crumble::BranchRule;
using crumble::FrictionCap;

PairCrumble::PairCrumble(LAMMPS* lmp) : Pair(lmp), maxc(12), hist_index(-1), maxrad(0.0) {
  single_enable = 0;
  restartinfo = 1;
  no_virial_fdotr_compute = 1;
  finitecutflag = 1;
  // crumble's defaults (crumble params): Table 1, chi 1, mu 0.1, unloading, magnitude.
  law.hertz.E = 4.9e9;
  law.hertz.nu = 0.23;
  law.chi = 1.0;
  law.eta_n = 8.0e-5;
  law.eta_s = 5.0e-5;
  law.s = 0.41;
  law.mu = 0.1;
  law.cap_mode = FrictionCap::Magnitude;
  law.branch = BranchRule::Unloading;
}

PairCrumble::~PairCrumble() {
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

Pair* PairCrumble::creator(LAMMPS* lmp) { return new PairCrumble(lmp); }

void PairCrumble::register_style(LAMMPS* lmp) { (*lmp->force->pair_map)["crumble"] = &PairCrumble::creator; }

void PairCrumble::allocate() {
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
}

// pair_style crumble [E v] [nu v] [chi v] [eta_n v] [eta_s v] [s v] [mu v]
//                    [cap magnitude|shifted|repulsive] [branch velocity|unloading] [maxcontacts n]
void PairCrumble::settings(int narg, char** arg) {
  if (narg % 2) error->all(FLERR, std::string("Illegal pair_style crumble command: keyword without value"));
  for (int a = 0; a < narg; a += 2) {
    const std::string k = arg[a];
    const char* v = arg[a + 1];
    auto num = [&](double lo) {
      const double x = utils::numeric(FLERR, v, false, lmp);
      if (!(x >= lo)) error->all(FLERR, "Illegal pair_style crumble " + k + " " + v);
      return x;
    };
    if (k == "E")
      law.hertz.E = num(0.0);
    else if (k == "nu") {
      law.hertz.nu = num(0.0);
      if (law.hertz.nu >= 1.0) error->all(FLERR, std::string("Illegal pair_style crumble nu: must be below 1"));
    } else if (k == "chi")
      law.chi = num(0.0);
    else if (k == "eta_n")
      law.eta_n = num(0.0);
    else if (k == "eta_s")
      law.eta_s = num(0.0);
    else if (k == "s")
      law.s = num(0.0);
    else if (k == "mu")
      law.mu = num(0.0);
    else if (k == "cap") {
      if (strcmp(v, "magnitude") == 0)
        law.cap_mode = FrictionCap::Magnitude;
      else if (strcmp(v, "shifted") == 0)
        law.cap_mode = FrictionCap::Shifted;
      else if (strcmp(v, "repulsive") == 0)
        law.cap_mode = FrictionCap::Repulsive;
      else
        error->all(FLERR, std::string("Illegal pair_style crumble cap ") + v + ": magnitude, shifted or repulsive");
    } else if (k == "branch") {
      if (strcmp(v, "velocity") == 0)
        law.branch = BranchRule::Velocity;
      else if (strcmp(v, "unloading") == 0)
        law.branch = BranchRule::Unloading;
      else
        error->all(FLERR, std::string("Illegal pair_style crumble branch ") + v + ": velocity or unloading");
    } else if (k == "maxcontacts") {
      maxc = utils::inumeric(FLERR, v, false, lmp);
      if (maxc < 1) error->all(FLERR, std::string("Illegal pair_style crumble maxcontacts: at least 1"));
    } else
      error->all(FLERR, "Illegal pair_style crumble keyword " + k);
  }
}

void PairCrumble::coeff(int narg, char** arg) {
  if (narg != 2)
    error->all(FLERR, std::string("Incorrect args for pair coefficients: pair_coeff I J (the law is global)"));
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = std::max(jlo, i); j <= jhi; j++) {
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, std::string("Incorrect args for pair coefficients"));
}

void PairCrumble::init_style() {
  if (!atom->sphere_flag) error->all(FLERR, std::string("Pair crumble requires atom style sphere"));
  if (comm->ghost_velocity == 0)
    error->all(FLERR, std::string("Pair crumble requires ghost atoms store velocity (comm_modify vel yes)"));
  // Each atom keeps its own copy of every contact's history; with newton pair off every
  // pair with a ghost is also computed by the ghost's owner, which updates its copy.
  if (force->newton_pair) error->all(FLERR, std::string("Pair crumble requires newton pair off"));
  neighbor->request(this, instance_me);

  if (modify->find_fix(kFixId) < 0)
    modify->add_fix(fmt::format("{} all property/atom d2_{} {} ghost no", kFixId, kArray, maxc * kSlot));
  int flag = -1, cols = -1;
  hist_index = atom->find_custom(kArray, flag, cols);
  if (hist_index < 0 || flag != 1 || cols != maxc * kSlot)
    error->all(FLERR, fmt::format("Pair crumble: per-atom array d2_{} missing or not {} columns (maxcontacts {})",
                                  kArray, maxc * kSlot, maxc));

  double r = 0.0;
  for (int i = 0; i < atom->nlocal; i++) r = std::max(r, atom->radius[i]);
  MPI_Allreduce(&r, &maxrad, 1, MPI_DOUBLE, MPI_MAX, world);
}

double PairCrumble::init_one(int, int) { return 2.0 * maxrad; }

double* PairCrumble::slot_of(double* h, double tag) const {
  for (int k = 0; k < maxc; k++) {
    double* s = h + k * kSlot;
    if (s[0] == 0.0) return nullptr;  // slots are filled from the front
    if (s[0] == tag) return s;
  }
  return nullptr;
}

void PairCrumble::store(int i, double tag, double dmax, const double* ds) {
  if (nnext[i] >= maxc)
    error->one(FLERR, fmt::format("Pair crumble: atom {} has more than maxcontacts {} contacts", atom->tag[i], maxc));
  double* s = &next[(static_cast<size_t>(i) * maxc + nnext[i]++) * kSlot];
  s[0] = tag;
  s[1] = dmax;
  s[2] = ds[0];
  s[3] = ds[1];
  s[4] = ds[2];
}

void PairCrumble::compute(int eflag, int vflag) {
  const bool adh = law.chi > 0.0;
  const bool two_d = domain->dimension == 2;
  crumble::dispatch_law(law, [&]<BranchRule B, FrictionCap C>() {
    if (adh && two_d)
      compute_t<crumble::PaperAdhesion, B, C, 2>(eflag, vflag);
    else if (adh)
      compute_t<crumble::PaperAdhesion, B, C, 3>(eflag, vflag);
    else if (two_d)
      compute_t<crumble::NoAdhesion, B, C, 2>(eflag, vflag);
    else
      compute_t<crumble::NoAdhesion, B, C, 3>(eflag, vflag);
  });
}

template <class Adh, BranchRule B, FrictionCap C, int DIM>
void PairCrumble::compute_t(int eflag, int vflag) {
  ev_init(eflag, vflag);
  double **x = atom->x, **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
  const double* radius = atom->radius;
  const tagint* tag = atom->tag;
  const int nlocal = atom->nlocal;
  double** hist = atom->darray[hist_index];
  // Setup passes (run, run pre no) evaluate the stored springs without advancing them,
  // as crumble's initial force pass does (dt = 0).
  const double dt = update->setupflag ? 0.0 : update->dt;
  const double material = crumble::Hertz::material(law.hertz);
  const crumble::LawConstants lc(law);

  next.assign(static_cast<size_t>(nlocal) * maxc * kSlot, 0.0);
  nnext.assign(nlocal, 0);

  const int inum = list->inum;
  for (int ii = 0; ii < inum; ii++) {
    const int i = list->ilist[ii];
    const int* jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1], dz = DIM == 3 ? x[j][2] - x[i][2] : 0.0;
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double ai = radius[i], aj = radius[j], sa = ai + aj;
      if (r >= sa) continue;  // the contact, and its history, end at d <= 0
      const double kH = crumble::Hertz::k_H(material, ai, aj);
      const double pull =
          Adh::enabled ? crumble::PaperAdhesion::pull(kH, crumble::PaperAdhesion::d0(law.chi, ai, aj)) : 0.0;
      crumble::ContactHistory h{};
      double dsv[3] = {0.0, 0.0, 0.0};
      if (const double* s = slot_of(hist[i], static_cast<double>(tag[j]))) {
        h.dmax = s[1];
        dsv[0] = s[2];
        dsv[1] = s[3];
        dsv[2] = s[4];
      }
      const double nx = dx / r, ny = dy / r, nz = dz / r;
      const double dvx = v[j][0] - v[i][0], dvy = v[j][1] - v[i][1], dvz = DIM == 3 ? v[j][2] - v[i][2] : 0.0;
      double fx, fy, fz = 0.0, tix = 0.0, tiy = 0.0, tiz, tjx = 0.0, tjy = 0.0, tjz;
      if constexpr (DIM == 2) {
        // crumble's reference kernel, term for term: t = z x n, d_s along t.
        const crumble::PairKinematics kin{sa - r, -(dvx * nx + dvy * ny),
                                          (dvy * nx - dvx * ny) - (omega[i][2] * ai + omega[j][2] * aj)};
        h.ds = dsv[0];
        const crumble::PairForce pf = crumble::ContactLaw<Adh>::template eval_t<B, C>(lc, kH, pull, kin, dt, h);
        dsv[0] = h.ds;
        fx = -pf.fn * nx - pf.fs * ny;
        fy = -pf.fn * ny + pf.fs * nx;
        tiz = ai * pf.fs;
        tjz = aj * pf.fs;
      } else {
        const double d = sa - r, sd = std::sqrt(d), ddot = -(dvx * nx + dvy * ny + dvz * nz);
        // Velocity of j's contact point relative to i's: dv - (a_i w_i + a_j w_j) x n.
        const double wx = ai * omega[i][0] + aj * omega[j][0], wy = ai * omega[i][1] + aj * omega[j][1],
                     wz = ai * omega[i][2] + aj * omega[j][2];
        double vx = dvx - (wy * nz - wz * ny), vy = dvy - (wz * nx - wx * nz), vz = dvz - (wx * ny - wy * nx);
        const double vn = vx * nx + vy * ny + vz * nz;
        vx -= vn * nx;
        vy -= vn * ny;
        vz -= vn * nz;
        // The spring turned into the new contact plane, its length kept.
        const double len2 = dsv[0] * dsv[0] + dsv[1] * dsv[1] + dsv[2] * dsv[2];
        if (len2 > 0.0) {
          const double sn = dsv[0] * nx + dsv[1] * ny + dsv[2] * nz;
          for (int c = 0; c < 3; c++) dsv[c] -= sn * (c == 0 ? nx : c == 1 ? ny : nz);
          const double l2 = dsv[0] * dsv[0] + dsv[1] * dsv[1] + dsv[2] * dsv[2];
          if (l2 > 0.0) {
            const double scale = std::sqrt(len2 / l2);
            for (double& c : dsv) c *= scale;
          }
        }
        dsv[0] += vx * dt;
        dsv[1] += vy * dt;
        dsv[2] += vz * dt;
        // Normal force and cap: crumble's structs, as ContactLaw::eval_v combines them.
        const double fin = crumble::NormalDamping::f_in(crumble::Hertz::elastic(kH, d, sd), law.eta_n, ddot);
        bool departing = ddot < 0.0;
        if constexpr (B == BranchRule::Unloading) {
          h.dmax = d > h.dmax ? d : h.dmax;
          departing = d < h.dmax;
        }
        const double fn = Adh::f_n(fin, pull, departing);
        const double cap = crumble::CoulombSpring::cap_t<C>(law.mu, fin, fn, pull);
        const double Ks = law.s * crumble::Hertz::secant(kH, sd);
        double fs[3] = {Ks * dsv[0] + law.eta_s * vx, Ks * dsv[1] + law.eta_s * vy, Ks * dsv[2] + law.eta_s * vz};
        const double fsm = std::sqrt(fs[0] * fs[0] + fs[1] * fs[1] + fs[2] * fs[2]);
        if (!(fsm <= cap)) {  // Cundall-Strack: the spring alone holds the cap
          for (int c = 0; c < 3; c++) {
            fs[c] *= cap / fsm;
            dsv[c] = Ks > 0.0 ? fs[c] / Ks : 0.0;
          }
        }
        fx = -fn * nx + fs[0];
        fy = -fn * ny + fs[1];
        fz = -fn * nz + fs[2];
        // Torques a n x f_s on i and on j.
        const double cx = ny * fs[2] - nz * fs[1], cy = nz * fs[0] - nx * fs[2], cz = nx * fs[1] - ny * fs[0];
        tix = ai * cx;
        tiy = ai * cy;
        tiz = ai * cz;
        tjx = aj * cx;
        tjy = aj * cy;
        tjz = aj * cz;
      }
      f[i][0] += fx;
      f[i][1] += fy;
      f[i][2] += fz;
      torque[i][0] += tix;
      torque[i][1] += tiy;
      torque[i][2] += tiz;
      store(i, static_cast<double>(tag[j]), h.dmax, dsv);
      if (j < nlocal) {
        f[j][0] -= fx;
        f[j][1] -= fy;
        f[j][2] -= fz;
        torque[j][0] += tjx;
        torque[j][1] += tjy;
        torque[j][2] += tjz;
        // j's copy, seen from j: the 2D scalar d_s is symmetric, the 3D vector changes sign.
        const double dsj[3] = {DIM == 2 ? dsv[0] : -dsv[0], -dsv[1], -dsv[2]};
        store(j, static_cast<double>(tag[i]), h.dmax, dsj);
      }
      if (evflag) ev_tally_xyz(i, j, nlocal, 0, 0.0, 0.0, fx, fy, fz, -dx, -dy, -dz);
    }
  }
  for (int i = 0; i < nlocal; i++)
    std::memcpy(hist[i], &next[static_cast<size_t>(i) * maxc * kSlot], sizeof(double) * maxc * kSlot);
}

void PairCrumble::write_restart(FILE* fp) {
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) fwrite(&setflag[i][j], sizeof(int), 1, fp);
}

void PairCrumble::read_restart(FILE* fp) {
  read_restart_settings(fp);
  allocate();
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (comm->me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
    }
}

void PairCrumble::write_restart_settings(FILE* fp) {
  const double p[7] = {law.hertz.E, law.hertz.nu, law.chi, law.eta_n, law.eta_s, law.s, law.mu};
  const int q[3] = {static_cast<int>(law.cap_mode), static_cast<int>(law.branch), maxc};
  fwrite(p, sizeof(double), 7, fp);
  fwrite(q, sizeof(int), 3, fp);
}

void PairCrumble::read_restart_settings(FILE* fp) {
  double p[7];
  int q[3];
  if (comm->me == 0) {
    utils::sfread(FLERR, p, sizeof(double), 7, fp, nullptr, error);
    utils::sfread(FLERR, q, sizeof(int), 3, fp, nullptr, error);
  }
  MPI_Bcast(p, 7, MPI_DOUBLE, 0, world);
  MPI_Bcast(q, 3, MPI_INT, 0, world);
  law.hertz.E = p[0];
  law.hertz.nu = p[1];
  law.chi = p[2];
  law.eta_n = p[3];
  law.eta_s = p[4];
  law.s = p[5];
  law.mu = p[6];
  law.cap_mode = static_cast<FrictionCap>(q[0]);
  law.branch = static_cast<BranchRule>(q[1]);
  maxc = q[2];
}

double PairCrumble::memory_usage() {
  return Pair::memory_usage() + sizeof(double) * next.capacity() + sizeof(int) * nnext.capacity();
}
