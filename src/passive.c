/* passive.c: springs, dampers, dead loads and gravity. */
#include "passive.h"

#include <string.h>

double sq__ramp(double t, double ramp_s) {
  if (ramp_s <= 0.0 || t >= ramp_s) return t >= 0.0 || ramp_s <= 0.0 ? 1.0 : 0.0;
  if (t <= 0.0) return 0.0;
  double u = t / ramp_s;
  return u * u * (3.0 - 2.0 * u); /* smoothstep: no jerk at either end of the ramp */
}

double sq__load_factor(const sqLoadDef *l, double t) { return sq__ramp(t, l->ramp_s); }

void sq__carrier_force(const sqCarrierModel *c, double t, double f[2]) {
  double u = t < c->release ? 0.0 : sq__ramp(t - c->release, c->ramp);
  f[0] = u * c->force[0];
  f[1] = u * c->force[1];
}

void sq__external_forces(const sqModel *m, double t, double scale, sqScratch *w) {
  for (int l = 0; l < m->load_count; l++) {
    const sqLoadDef *ld = &m->loads[l];
    double f = scale >= 0.0 ? scale : sq__load_factor(ld, t);
    sq__add_force(&m->bodies[ld->body], w, ld->segment - 1, ld->r_mm, f * ld->fx_N, f * ld->fy_N);
  }
  if (m->gravity[0] != 0.0 || m->gravity[1] != 0.0) {
    for (int b = 0; b < m->body_count; b++) {
      const sqBodyModel *bm = &m->bodies[b];
      if (bm->kinematic) continue;
      for (int j = 0; j < bm->n; j++)
        sq__add_force(bm, w, j, 0.5 * bm->ds[j], bm->mass[j] * m->gravity[0],
                      bm->mass[j] * m->gravity[1]);
    }
  }
}

/* Q of body bm from its accumulated point forces and its springs, into
 * q[0..n-1] (the dynamics' solve forms its own; this is the static one). */
static void generalised(const sqBodyModel *bm, const double *ang, const sqScratch *w, double *q) {
  int n = bm->n, g0 = bm->seg0;
  double sx = 0.0, sy = 0.0; /* sum of forces on segments beyond j */
  for (int j = n - 1; j >= 0; j--) {
    int g = g0 + j;
    q[j] = w->tau[g] + bm->ds[j] * (-w->sn[g] * sx + w->cs[g] * sy);
    sx += w->fx[g];
    sy += w->fy[g];
  }
  double prev = bm->rest0;
  for (int j = 0; j < n; j++) {
    double mom = bm->k[j] * (ang[j] - prev);
    q[j] -= mom;
    if (j > 0) q[j - 1] += mom;
    prev = ang[j];
  }
}

/* The dead loads and gravity of the static problem at `angles`. */
static void static_loads(const sqModel *m, const double *angles, double load_scale, sqScratch *w) {
  sq__clear_forces(m, w);
  sq__trig(m, angles, w);
  sq__external_forces(m, 0.0, load_scale, w);
}

/* A rigid body's static equations: the sum of its generalised forces (the
 * moment about its base) in its first row, and its joints held straight,
 * phi_j - phi_{j-1} = 0, in the others. */
static void rigid_rows(const sqBodyModel *bm, const double *ang, double *q) {
  double sum = 0.0;
  for (int j = 0; j < bm->n; j++) sum += q[j];
  q[0] = sum;
  for (int j = 1; j < bm->n; j++) q[j] = ang[j] - ang[j - 1];
}

void sq__static_forces(const sqModel *m, const double *angles, double load_scale, double *q,
                       sqScratch *w) {
  static_loads(m, angles, load_scale, w);
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic) continue;
    generalised(bm, angles + bm->dof0, w, q + bm->dof0);
    if (bm->rigid) rigid_rows(bm, angles + bm->dof0, q + bm->dof0);
  }
}

void sq__static_jacobian(const sqModel *m, const double *angles, double load_scale, double *jac,
                         sqScratch *w) {
  int dof = m->angle_dof;
  memset(jac, 0, sizeof(double) * (size_t)dof * (size_t)dof);
  static_loads(m, angles, load_scale, w);
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    if (bm->kinematic) continue;
    int o = bm->dof0;
    double sx = 0.0, sy = 0.0;
    for (int j = bm->n - 1; j >= 0; j--) {
      int g = bm->seg0 + j;
      /* d(r n_j.F + ds_j n_j.S_j)/dphi_j = -(r e_j.F + ds_j e_j.S_j); dead forces */
      jac[(o + j) * dof + o + j] = -(w->cs[g] * (w->rfx[g] + bm->ds[j] * sx) +
                                     w->sn[g] * (w->rfy[g] + bm->ds[j] * sy));
      sx += w->fx[g];
      sy += w->fy[g];
    }
    for (int j = 0; j < bm->n; j++) {
      jac[(o + j) * dof + o + j] -= bm->k[j];
      if (j > 0) {
        jac[(o + j - 1) * dof + o + j - 1] -= bm->k[j];
        jac[(o + j) * dof + o + j - 1] += bm->k[j];
        jac[(o + j - 1) * dof + o + j] += bm->k[j];
      }
    }
    if (bm->rigid) { /* the rows of rigid_rows: their sum, then the straight joints */
      for (int j = 1; j < bm->n; j++)
        for (int i = 0; i < bm->n; i++) {
          jac[o * dof + o + i] += jac[(o + j) * dof + o + i];
          jac[(o + j) * dof + o + i] = i == j ? 1.0 : i == j - 1 ? -1.0 : 0.0;
        }
    }
  }
}
