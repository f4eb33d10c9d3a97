/*
 * model.c: definitions -> validated, immutable model.
 *
 * Per segment j (0-based; the paper's segment j+1):
 *   mass      m_j = rho A_j ds_j
 *   inertia   I_j = m_j ds_j^2 / 12 + rho ds_j I_A,j   (about the centre of
 *             mass, in-plane: the rod term plus the section's own spread)
 *   joint     k_j = E I_A,j / ds_j  (paper eq. 7), the spring at the joint
 *             at node j between segments j-1 and j; k_0 is the base spring
 *   damping   c_j = 2 zeta sqrt(k_j J_j), J_j = I_j + m_j ds_j^2 / 4, the
 *             inertia about the proximal joint (docs/model.md)
 */
#include "model.h"

#include <gsl/gsl_interp.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <threads.h>


static const sqMaterialDef paper_materials[4] = {{"scale"}, {"plastic"}, {"glass"}, {"wood"}};

sqContactPairDef sq_default_contact_pair(int material_a, int material_b, double mu) {
  sqContactPairDef p;
  p.material_a = material_a;
  p.material_b = material_b;
  p.mu = mu;
  p.Kn_N_per_mm = 930.0;
  p.d_ref_mm = 0.009;
  p.Ks_N_per_mm = 930.0;
  p.damping_Ns_per_mm = 0.0;
  return p;
}

/* The paper's friction: scale on plastic 0.13 (and scale on scale, not
 * printed), scale on glass 0.29; scale on wood not printed: 0.13. */
static const sqContactPairDef paper_pairs[4] = {
    {SQ_MAT_SCALE, SQ_MAT_SCALE, 0.13, 930.0, 0.009, 930.0, 0.0},
    {SQ_MAT_SCALE, SQ_MAT_PLASTIC, 0.13, 930.0, 0.009, 930.0, 0.0},
    {SQ_MAT_SCALE, SQ_MAT_GLASS, 0.29, 930.0, 0.009, 930.0, 0.0},
    {SQ_MAT_SCALE, SQ_MAT_WOOD, 0.13, 930.0, 0.009, 930.0, 0.0}};

sqContactDef sq_default_contact_def(void) {
  sqContactDef c;
  memset(&c, 0, sizeof c);
  c.enabled = 1;
  c.other = sq_default_contact_pair(0, 0, 0.30); /* glass-plastic and the rest: not printed */
  c.band_mm = 10.0 * c.other.d_ref_mm;
  c.penetration_limit_mm = 3.0 * c.other.d_ref_mm;
  c.end_caps = 1;
  c.geometry = SQ_CONTACT_CENTERLINE;
  c.joint_radius_mm = 3.0 * c.other.d_ref_mm;
  return c;
}

sqWorldDef sq_default_world_def(void) {
  sqWorldDef w;
  memset(&w, 0, sizeof w);
  w.material_count = 4;
  w.materials = paper_materials;
  w.pair_count = 4;
  w.pairs = paper_pairs;
  w.contact = sq_default_contact_def();
  return w;
}


static void free_path(sqPath *p) {
  free(p->tab_t); /* one block holds the path table */
  if (p->interp_x) gsl_interp_free(p->interp_x);
  if (p->interp_y) gsl_interp_free(p->interp_y);
}

/* The path's definition and its own copy of the table, interpolated. */
static sqStatus build_path(sqPath *pm, const sqPathDef *d) {
  pm->def = *d;
  if (d->kind != SQ_PATH_TABLE) return SQ_OK;
  int c = d->table.count;
  pm->tab_t = malloc(sizeof(double) * 3 * (size_t)c);
  const gsl_interp_type *T = c > 2 ? gsl_interp_steffen : gsl_interp_linear;
  pm->interp_x = gsl_interp_alloc(T, (size_t)c);
  pm->interp_y = gsl_interp_alloc(T, (size_t)c);
  if (!pm->tab_t || !pm->interp_x || !pm->interp_y) return SQ_ERR_NOMEM;
  pm->tab_x = pm->tab_t + c;
  pm->tab_y = pm->tab_x + c;
  memcpy(pm->tab_t, d->table.t_s, sizeof(double) * (size_t)c);
  memcpy(pm->tab_x, d->table.dx_mm, sizeof(double) * (size_t)c);
  memcpy(pm->tab_y, d->table.dy_mm, sizeof(double) * (size_t)c);
  if (gsl_interp_init(pm->interp_x, pm->tab_t, pm->tab_x, (size_t)c) != GSL_SUCCESS ||
      gsl_interp_init(pm->interp_y, pm->tab_t, pm->tab_y, (size_t)c) != GSL_SUCCESS)
    return SQ_ERR_INPUT;
  pm->def.table.t_s = pm->tab_t;
  pm->def.table.dx_mm = pm->tab_x;
  pm->def.table.dy_mm = pm->tab_y;
  return SQ_OK;
}

static void free_body(sqBodyModel *bm) {
  free(bm->ds); /* one block holds all arrays */
  free(bm->props);
  free_path(&bm->path);
}

void sq_model_free(sqModel *m) {
  if (!m) return;
  if (m->bodies)
    for (int b = 0; b < m->body_count; b++) free_body(&m->bodies[b]);
  if (m->carriers)
    for (int c = 0; c < m->carrier_count; c++) {
      free_path(&m->carriers[c].path);
      free(m->carriers[c].riders);
    }
  free(m->carriers);
  free(m->bodies);
  free(m->pair);
  free(m->loads);
  free(m);
}

double sq__contact_radius(const sqBodyDef *d, int node) {
  if (d->one_sided) return 0.0;
  int n = d->segment_count, j = node;
  double h0 = 0.5 * d->segments[j > 0 ? j - 1 : 0].thickness_mm;
  double h1 = 0.5 * d->segments[j < n ? j : n - 1].thickness_mm;
  return 0.5 * (h0 + h1);
}

static sqStatus build_body(const sqBodyDef *d, sqBodyModel *bm, int surface) {
  int n = d->segment_count;
  double *blk = calloc((size_t)n * 9 + 2, sizeof(double));
  bm->props = calloc((size_t)n, sizeof(sqSegmentProps));
  if (!blk || !bm->props) {
    free(blk);
    return SQ_ERR_NOMEM;
  }
  bm->ds = blk;
  bm->mass = blk + n;
  bm->icm = blk + 2 * n;
  bm->k = blk + 3 * n;
  bm->c = blk + 4 * n;
  bm->mu_off = blk + 5 * n;
  bm->mu_diag = blk + 6 * n;
  bm->arc0 = blk + 7 * n; /* n + 1 values */
  bm->hr = blk + 8 * n + 1; /* n + 1 values */
  bm->hr_max = 0.0;
  for (int j = 0; j <= n && surface; j++) {
    bm->hr[j] = sq__contact_radius(d, j);
    if (bm->hr[j] > bm->hr_max) bm->hr_max = bm->hr[j];
  }
  snprintf(bm->name, sizeof bm->name, "%s", d->name ? d->name : "body");
  bm->n = n;
  bm->kinematic = d->kinematic;
  bm->group = d->group;
  bm->material = d->material;
  bm->carrier = d->carrier;
  sqStatus st = build_path(&bm->path, &d->path);
  if (st != SQ_OK) return st;
  bm->rest0 = d->rest_direction_deg * SQ_DEG;
  bm->init_dir = d->initial_direction_deg * SQ_DEG;
  bm->init_cos = cos(bm->init_dir);
  bm->init_sin = sin(bm->init_dir);
  double rho = d->density_kg_m3 * SQ_KGM3_TO_TMM3, E = d->youngs_modulus_MPa;
  bm->length = 0.0;
  for (int j = 0; j < n; j++) {
    const sqSegmentDef *s = &d->segments[j];
    double A, IA;
    sq__section(s, &A, &IA);
    double ds = s->length_mm;
    bm->ds[j] = ds;
    bm->mass[j] = rho * A * ds;
    bm->icm[j] = bm->mass[j] * ds * ds / 12.0 + rho * ds * IA;
    bm->k[j] = E * IA / ds;
    bm->length += ds;
    bm->arc0[j + 1] = bm->length;
    sqSegmentProps *p = &bm->props[j];
    p->length_mm = ds;
    p->thickness_mm = s->thickness_mm;
    p->width_mm = s->width_mm;
    p->wall_height_mm = s->kind == SQ_SECTION_U ? s->wall_height_mm : 0.0;
    p->area_mm2 = A;
    p->I_area_mm4 = IA;
    p->mass_kg = bm->mass[j] / SQ_KG_TO_T;
    p->inertia_kg_mm2 = bm->icm[j] / SQ_KG_TO_T;
  }
  if (d->kinematic) {
    for (int j = 0; j < n; j++) bm->k[j] = 0.0;
  } else if (d->base_rule == SQ_BASE_SPRING_ZERO_SLOPE) {
    bm->k[0] = sq_zero_slope_factor(n) * bm->k[0];
  } else {
    bm->k[0] = d->base_stiffness_Nmm_per_rad;
  }
  /* a rigid body: its joints after the base locked (no spring, no damper),
   * its inertia about the base that of the straight chain */
  bm->rigid = d->rigid && !d->kinematic;
  bm->J0 = 0.0;
  for (int j = 0; j < n; j++) {
    double r = bm->arc0[j] + 0.5 * bm->ds[j];
    bm->J0 += bm->icm[j] + bm->mass[j] * r * r;
  }
  if (bm->rigid)
    for (int j = 1; j < n; j++) bm->k[j] = 0.0;
  double beyond = 0.0;
  for (int j = n - 1; j >= 0; j--) {
    bm->mu_off[j] = 0.5 * bm->mass[j] + beyond;
    bm->mu_diag[j] = 0.25 * bm->mass[j] + beyond;
    beyond += bm->mass[j];
  }
  for (int j = 0; j < n; j++) {
    double J = bm->rigid ? bm->J0 : bm->icm[j] + 0.25 * bm->mass[j] * bm->ds[j] * bm->ds[j];
    bm->c[j] = d->kinematic ? 0.0 : 2.0 * d->damping_ratio * sqrt(bm->k[j] * J);
    bm->props[j].k_joint_Nmm_per_rad = bm->k[j];
    bm->props[j].damping_Nmms_per_rad = bm->c[j];
  }
  return SQ_OK;
}

/* FNV-1a over the integers that size and index a state (sqModel.shape). */
static uint64_t shape_mix(uint64_t h, int v) {
  for (int i = 0; i < 4; i++) {
    h ^= (uint64_t)(((unsigned)v >> (8 * i)) & 0xffu);
    h *= 1099511628211ULL;
  }
  return h;
}

static uint64_t model_shape(const sqModel *m) {
  uint64_t h = 14695981039346656037ULL;
  int top[6] = {m->body_count, m->carrier_count, m->dof, m->angle_dof, m->total_segments,
                m->total_nodes};
  for (int i = 0; i < 6; i++) h = shape_mix(h, top[i]);
  for (int b = 0; b < m->body_count; b++) {
    const sqBodyModel *bm = &m->bodies[b];
    int v[6] = {bm->n, bm->kinematic, bm->dof0, bm->seg0, bm->node0, bm->carrier};
    for (int i = 0; i < 6; i++) h = shape_mix(h, v[i]);
  }
  for (int c = 0; c < m->carrier_count; c++) {
    const sqCarrierModel *cm = &m->carriers[c];
    int v[3] = {cm->free[0], cm->free[1], cm->dof0};
    for (int i = 0; i < 3; i++) h = shape_mix(h, v[i]);
  }
  return h;
}

sqStatus sq_model_build(const sqWorldDef *def, sqModel **out, char *err, size_t err_sz) {
  *out = NULL;
  sq__gsl_quiet();
  sqStatus st = sq__validate_world(def, err, err_sz);
  if (st != SQ_OK) return st;
  for (int l = 0; l < def->load_count; l++) {
    const sqLoadDef *ld = &def->loads[l];
    if (ld->body < 0 || ld->body >= def->body_count || def->bodies[ld->body].kinematic) {
      sq__err(err, err_sz, "load %d: body %d is not a flexible body of this world", l, ld->body);
      return SQ_ERR_INPUT;
    }
    const sqBodyDef *bd = &def->bodies[ld->body];
    if (ld->segment < 1 || ld->segment > bd->segment_count) {
      sq__err(err, err_sz, "load %d: segment %d: must be from 1 to %d", l, ld->segment,
              bd->segment_count);
      return SQ_ERR_INPUT;
    }
    double ds = bd->segments[ld->segment - 1].length_mm;
    if (!isfinite(ld->r_mm) || ld->r_mm < 0.0 || ld->r_mm > ds || !isfinite(ld->fx_N) ||
        !isfinite(ld->fy_N) || !isfinite(ld->ramp_s) || ld->ramp_s < 0.0) {
      sq__err(err, err_sz,
              "load %d: r = %g mm must be in [0, %g], forces (%g, %g) N finite, ramp %g s >= 0",
              l, ld->r_mm, ds, ld->fx_N, ld->fy_N, ld->ramp_s);
      return SQ_ERR_INPUT;
    }
  }
  sqModel *m = calloc(1, sizeof *m);
  if (!m) return SQ_ERR_NOMEM;
  int nmat = def->material_count;
  m->bodies = calloc((size_t)def->body_count, sizeof(sqBodyModel));
  m->carriers = calloc((size_t)(def->carrier_count > 0 ? def->carrier_count : 1),
                       sizeof(sqCarrierModel));
  m->pair = calloc((size_t)nmat * (size_t)nmat, sizeof(sqPairParams));
  m->loads = calloc((size_t)(def->load_count > 0 ? def->load_count : 1), sizeof(sqLoadDef));
  if (!m->bodies || !m->carriers || !m->pair || !m->loads) {
    sq_model_free(m);
    return SQ_ERR_NOMEM;
  }
  /* contact parameters of every material pair: the unlisted default, then
   * the table (a later entry for the same pair wins) */
  const sqContactPairDef *o = &def->contact.other;
  for (int i = 0; i < nmat * nmat; i++)
    m->pair[i] = (sqPairParams){o->mu, o->Kn_N_per_mm, o->d_ref_mm, o->Ks_N_per_mm,
                                o->damping_Ns_per_mm};
  for (int i = 0; i < def->pair_count; i++) {
    const sqContactPairDef *p = &def->pairs[i];
    sqPairParams v = {p->mu, p->Kn_N_per_mm, p->d_ref_mm, p->Ks_N_per_mm, p->damping_Ns_per_mm};
    m->pair[p->material_a * nmat + p->material_b] = v;
    m->pair[p->material_b * nmat + p->material_a] = v;
  }
  m->material_count = nmat;
  m->contact_enabled = def->contact.enabled;
  m->end_caps = def->contact.end_caps;
  m->surface = def->contact.geometry == SQ_CONTACT_SURFACE;
  m->joint_radius = def->contact.joint_radius_mm;
  m->band = def->contact.band_mm;
  m->penetration_limit = def->contact.penetration_limit_mm;
  int dof = 0;
  for (int b = 0; b < def->body_count; b++) {
    m->body_count = b + 1; /* what sq_model_free must release */
    st = build_body(&def->bodies[b], &m->bodies[b], m->surface);
    if (st != SQ_OK) {
      sq_model_free(m);
      sq__err(err, err_sz, "out of memory building body %d", b);
      return st;
    }
    m->bodies[b].dof0 = dof;
    m->bodies[b].seg0 = m->total_segments;
    m->total_segments += m->bodies[b].n;
    m->bodies[b].node0 = m->total_nodes;
    m->total_nodes += m->bodies[b].n + 1;
    if (!m->bodies[b].kinematic) {
      dof += m->bodies[b].n;
      if (m->bodies[b].n > m->max_n) m->max_n = m->bodies[b].n;
    }
  }
  m->angle_dof = dof;
  /* the carriers' free coordinates follow the angles */
  for (int c = 0; c < def->carrier_count; c++) {
    const sqCarrierDef *cd = &def->carriers[c];
    sqCarrierModel *cm = &m->carriers[c];
    m->carrier_count = c + 1;
    snprintf(cm->name, sizeof cm->name, "%s", cd->name ? cd->name : "carrier");
    cm->mass = cd->mass_kg * SQ_KG_TO_T;
    cm->free[0] = cd->free_x;
    cm->free[1] = cd->free_y;
    cm->release = cd->release_s;
    cm->force[0] = cd->fx_N;
    cm->force[1] = cd->fy_N;
    cm->ramp = cd->force_ramp_s;
    cm->dof0 = dof;
    dof += cd->free_x + cd->free_y;
    for (int b = 0; b < def->body_count; b++) cm->nriders += def->bodies[b].carrier == c;
    cm->riders = calloc((size_t)(cm->nriders > 0 ? cm->nriders : 1), sizeof(int));
    if (!cm->riders || build_path(&cm->path, &cd->path) != SQ_OK) {
      sq_model_free(m);
      sq__err(err, err_sz, "out of memory building carrier %d", c);
      return SQ_ERR_NOMEM;
    }
    for (int b = 0, k = 0; b < def->body_count; b++)
      if (def->bodies[b].carrier == c) cm->riders[k++] = b;
  }
  m->dof = dof;
  for (int b = 0; b < m->body_count; b++) {
    double lo, hi;
    m->bodies[b].omega_max = 0.0;
    if (!m->bodies[b].kinematic && sq__body_frequencies(&m->bodies[b], &lo, &hi) == SQ_OK)
      m->bodies[b].omega_max = hi;
  }
  m->load_count = def->load_count;
  if (def->load_count > 0) memcpy(m->loads, def->loads, sizeof(sqLoadDef) * (size_t)def->load_count);
  m->gravity[0] = def->gravity_mm_s2[0];
  m->gravity[1] = def->gravity_mm_s2[1];
  m->shape = model_shape(m);
  *out = m;
  return SQ_OK;
}

void sq__path_eval(const sqPath *pm, double t, double pos[2], double vel[2], double acc[2]) {
  const sqPathDef *p = &pm->def;
  pos[0] = p->x0_mm;
  pos[1] = p->y0_mm;
  vel[0] = vel[1] = acc[0] = acc[1] = 0.0;
  if (p->kind == SQ_PATH_CONSTANT_VELOCITY) {
    pos[0] += p->vx_mm_s * t;
    pos[1] += p->vy_mm_s * t;
    vel[0] = p->vx_mm_s;
    vel[1] = p->vy_mm_s;
  } else if (p->kind == SQ_PATH_TABLE) {
    int n = p->table.count;
    const double *tt = pm->tab_t;
    if (t <= tt[0]) {
      pos[0] += pm->tab_x[0];
      pos[1] += pm->tab_y[0];
    } else if (t >= tt[n - 1]) {
      pos[0] += pm->tab_x[n - 1];
      pos[1] += pm->tab_y[n - 1];
    } else {
      /* a NULL accelerator makes GSL bisect: no mutable cache in the model */
      pos[0] += gsl_interp_eval(pm->interp_x, tt, pm->tab_x, t, NULL);
      pos[1] += gsl_interp_eval(pm->interp_y, tt, pm->tab_y, t, NULL);
      vel[0] = gsl_interp_eval_deriv(pm->interp_x, tt, pm->tab_x, t, NULL);
      vel[1] = gsl_interp_eval_deriv(pm->interp_y, tt, pm->tab_y, t, NULL);
      if (n > 2) {
        acc[0] = gsl_interp_eval_deriv2(pm->interp_x, tt, pm->tab_x, t, NULL);
        acc[1] = gsl_interp_eval_deriv2(pm->interp_y, tt, pm->tab_y, t, NULL);
      }
    }
  }
}

sqCarrierDef sq_default_carrier_def(void) {
  sqCarrierDef c;
  memset(&c, 0, sizeof c);
  c.name = "carrier";
  c.mass_kg = 1.0;
  c.path.kind = SQ_PATH_FIXED;
  return c;
}

int sq_model_carrier_count(const sqModel *m) { return m->carrier_count; }

const char *sq_model_carrier_name(const sqModel *m, int c) {
  return c >= 0 && c < m->carrier_count ? m->carriers[c].name : "";
}

int sq_model_body_carrier(const sqModel *m, int body) {
  return body >= 0 && body < m->body_count ? m->bodies[body].carrier : -1;
}

int sq_model_body_count(const sqModel *m) { return m->body_count; }
int sq_model_dof(const sqModel *m) { return m->dof; }
int sq_model_state_size(const sqModel *m) { return 2 * m->dof; }

int sq_model_segment_count(const sqModel *m, int body) {
  if (body < 0 || body >= m->body_count) return 0;
  return m->bodies[body].n;
}

const char *sq_model_body_name(const sqModel *m, int body) {
  if (body < 0 || body >= m->body_count) return "";
  return m->bodies[body].name;
}

int sq_model_find_body(const sqModel *m, const char *name) {
  for (int b = 0; b < m->body_count; b++)
    if (strcmp(m->bodies[b].name, name) == 0) return b;
  return -1;
}

int sq_model_body_kinematic(const sqModel *m, int body) {
  return body >= 0 && body < m->body_count && m->bodies[body].kinematic;
}

double sq_model_body_length_mm(const sqModel *m, int body) {
  if (body < 0 || body >= m->body_count) return NAN; /* as every reading of a body it lacks */
  return m->bodies[body].length;
}

sqStatus sq_model_segment(const sqModel *m, int body, int seg, sqSegmentProps *out) {
  if (body < 0 || body >= m->body_count || seg < 1 || seg > m->bodies[body].n)
    return SQ_ERR_INPUT;
  *out = m->bodies[body].props[seg - 1];
  return SQ_OK;
}

static sqStatus model_frequency(const sqModel *m, int want_max, double *out) {
  double best = want_max ? 0.0 : INFINITY;
  for (int b = 0; b < m->body_count; b++) {
    if (m->bodies[b].kinematic) continue;
    double lo, hi;
    sqStatus st = sq__body_frequencies(&m->bodies[b], &lo, &hi);
    if (st != SQ_OK) return st;
    if (want_max && hi > best) best = hi;
    if (!want_max && lo < best) best = lo;
  }
  *out = best;
  return SQ_OK;
}

sqStatus sq_model_max_frequency(const sqModel *m, double *w) { return model_frequency(m, 1, w); }
sqStatus sq_model_min_frequency(const sqModel *m, double *w) { return model_frequency(m, 0, w); }
