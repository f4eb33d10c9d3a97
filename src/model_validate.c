/*
 * model_validate.c: a world definition checked before anything is built
 * (sq_model_build calls sq__validate_world first), so every bad value is
 * refused with a message naming the body, carrier, pair or key and the
 * value, and nothing downstream sees it.
 */
#include "model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int positive_finite(double x) { return isfinite(x) && x > 0.0; }

static sqStatus validate_pair(const sqContactPairDef *p, const char *what, double band, char *err,
                              size_t err_sz) {
  if (!positive_finite(p->Kn_N_per_mm) || !positive_finite(p->d_ref_mm) ||
      !(isfinite(p->Ks_N_per_mm) && p->Ks_N_per_mm >= 0.0) ||
      !(isfinite(p->damping_Ns_per_mm) && p->damping_Ns_per_mm >= 0.0)) {
    sq__err(err, err_sz,
            "contact %s: Kn = %g N/mm and d_ref = %g mm must be > 0, Ks = %g N/mm and damping = "
            "%g N*s/mm >= 0",
            what, p->Kn_N_per_mm, p->d_ref_mm, p->Ks_N_per_mm, p->damping_Ns_per_mm);
    return SQ_ERR_INPUT;
  }
  if (!(isfinite(p->mu) && p->mu >= 0.0 && p->mu <= 10.0)) {
    sq__err(err, err_sz, "contact %s: friction coefficient mu = %g: must be in [0, 10]", what, p->mu);
    return SQ_ERR_INPUT;
  }
  if (!(band >= p->d_ref_mm)) {
    sq__err(err, err_sz, "contact %s: the band %g mm must be at least d_ref = %g mm", what, band,
            p->d_ref_mm);
    return SQ_ERR_INPUT;
  }
  return SQ_OK;
}

static sqStatus validate_contact(const sqWorldDef *w, char *err, size_t err_sz) {
  const sqContactDef *c = &w->contact;
  if (w->material_count < 1 || w->material_count > 64 || !w->materials) {
    sq__err(err, err_sz, "world: material_count = %d: must be from 1 to 64, with a table",
            w->material_count);
    return SQ_ERR_INPUT;
  }
  if (w->pair_count < 0 || (w->pair_count > 0 && !w->pairs)) {
    sq__err(err, err_sz, "world: pair_count = %d: needs a table of pairs", w->pair_count);
    return SQ_ERR_INPUT;
  }
  if (!c->enabled) return SQ_OK;
  if (!isfinite(c->band_mm) || !positive_finite(c->penetration_limit_mm)) {
    sq__err(err, err_sz,
            "contact: band = %g mm must be >= d_ref and the penetration limit = %g mm > 0",
            c->band_mm, c->penetration_limit_mm);
    return SQ_ERR_INPUT;
  }
  if (!(isfinite(c->joint_radius_mm) && c->joint_radius_mm >= 0.0) ||
      (c->geometry != SQ_CONTACT_CENTERLINE && c->geometry != SQ_CONTACT_SURFACE)) {
    sq__err(err, err_sz,
            "contact: joint radius = %g mm must be >= 0 and the geometry (%d) centerline (0) or "
            "surface (1)",
            c->joint_radius_mm, (int)c->geometry);
    return SQ_ERR_INPUT;
  }
  sqStatus st = validate_pair(&c->other, "(unlisted pairs)", c->band_mm, err, err_sz);
  for (int i = 0; i < w->pair_count && st == SQ_OK; i++) {
    const sqContactPairDef *p = &w->pairs[i];
    char what[64];
    snprintf(what, sizeof what, "pair %d", i);
    if (p->material_a < 0 || p->material_a >= w->material_count || p->material_b < 0 ||
        p->material_b >= w->material_count) {
      sq__err(err, err_sz, "contact pair %d: materials %d and %d: must be from 0 to %d", i,
              p->material_a, p->material_b, w->material_count - 1);
      return SQ_ERR_INPUT;
    }
    for (int j = 0; j < i; j++) { /* which of two would win is nowhere said: refused */
      const sqContactPairDef *q = &w->pairs[j];
      if ((q->material_a == p->material_a && q->material_b == p->material_b) ||
          (q->material_a == p->material_b && q->material_b == p->material_a)) {
        sq__err(err, err_sz, "contact pairs %d and %d: both for materials %d and %d", j, i,
                p->material_a, p->material_b);
        return SQ_ERR_INPUT;
      }
    }
    st = validate_pair(p, what, c->band_mm, err, err_sz);
  }
  return st;
}

static sqStatus validate_path(const sqPathDef *p, const char *what, char *err, size_t err_sz) {
  if (!isfinite(p->x0_mm) || !isfinite(p->y0_mm) || !isfinite(p->vx_mm_s) ||
      !isfinite(p->vy_mm_s)) {
    sq__err(err, err_sz, "%s: path x0 %g mm, y0 %g mm, vx %g mm/s, vy %g mm/s: must be finite",
            what, p->x0_mm, p->y0_mm, p->vx_mm_s, p->vy_mm_s);
    return SQ_ERR_INPUT;
  }
  if (p->kind != SQ_PATH_FIXED && p->kind != SQ_PATH_CONSTANT_VELOCITY &&
      p->kind != SQ_PATH_TABLE) {
    sq__err(err, err_sz, "%s: unknown path kind %d", what, (int)p->kind);
    return SQ_ERR_INPUT;
  }
  if (p->kind == SQ_PATH_TABLE) {
    const sqPathTable *tb = &p->table;
    if (tb->count < 2 || !tb->t_s || !tb->dx_mm || !tb->dy_mm) {
      sq__err(err, err_sz, "%s: a path table needs at least 2 points", what);
      return SQ_ERR_INPUT;
    }
    for (int i = 0; i < tb->count; i++) {
      if (!isfinite(tb->t_s[i]) || !isfinite(tb->dx_mm[i]) || !isfinite(tb->dy_mm[i])) {
        sq__err(err, err_sz, "%s: path point %d is not finite", what, i + 1);
        return SQ_ERR_INPUT;
      }
      if (i > 0 && !(tb->t_s[i] > tb->t_s[i - 1])) {
        sq__err(err, err_sz,
                "%s: path times must increase strictly: point %d has t = %g s after %g s", what,
                i + 1, tb->t_s[i], tb->t_s[i - 1]);
        return SQ_ERR_INPUT;
      }
    }
  }
  return SQ_OK;
}

static sqStatus validate_carrier(const sqCarrierDef *c, int i, char *err, size_t err_sz) {
  const char *nm = c->name ? c->name : "carrier";
  if (!positive_finite(c->mass_kg) || (c->free_x != 0 && c->free_x != 1) ||
      (c->free_y != 0 && c->free_y != 1) || !(isfinite(c->release_s) && c->release_s >= 0.0) ||
      !isfinite(c->fx_N) || !isfinite(c->fy_N) ||
      !(isfinite(c->force_ramp_s) && c->force_ramp_s >= 0.0)) {
    sq__err(err, err_sz,
            "carrier %d (%s): mass %g kg must be > 0, free_x/free_y 0 or 1, release %g s and "
            "force ramp %g s >= 0, forces finite",
            i, nm, c->mass_kg, c->release_s, c->force_ramp_s);
    return SQ_ERR_INPUT;
  }
  char what[96];
  snprintf(what, sizeof what, "carrier %d (%s)", i, nm);
  return validate_path(&c->path, what, err, err_sz);
}

static sqStatus validate_body(const sqBodyDef *d, int b, int nmat, int ncar, char *err,
                              size_t err_sz) {
  const char *nm = d->name ? d->name : "body";
  if (d->segment_count < 1 || d->segment_count > SQ_MAX_SEGMENTS || !d->segments) {
    sq__err(err, err_sz, "body %d (%s): segment_count = %d: must be from 1 to %d, with segments",
            b, nm, d->segment_count, SQ_MAX_SEGMENTS);
    return SQ_ERR_INPUT;
  }
  for (int j = 0; j < d->segment_count; j++) {
    const sqSegmentDef *s = &d->segments[j];
    if (!positive_finite(s->length_mm) || !positive_finite(s->thickness_mm) ||
        !positive_finite(s->width_mm)) {
      sq__err(err, err_sz,
              "body %d (%s) segment %d: length %g, thickness %g, width %g mm: all must be > 0",
              b, nm, j + 1, s->length_mm, s->thickness_mm, s->width_mm);
      return SQ_ERR_INPUT;
    }
    if (s->kind == SQ_SECTION_U &&
        (!positive_finite(s->wall_height_mm) || s->width_mm <= 2.0 * s->thickness_mm ||
         s->wall_height_mm < s->thickness_mm)) {
      sq__err(err, err_sz,
              "body %d (%s) segment %d: U-section needs wall height >= thickness and width > "
              "2 x thickness (h %g, t %g, b %g mm)",
              b, nm, j + 1, s->wall_height_mm, s->thickness_mm, s->width_mm);
      return SQ_ERR_INPUT;
    }
    if (s->kind != SQ_SECTION_U && s->kind != SQ_SECTION_RECT) {
      sq__err(err, err_sz, "body %d (%s) segment %d: unknown section kind %d", b, nm, j + 1,
              (int)s->kind);
      return SQ_ERR_INPUT;
    }
  }
  if (!positive_finite(d->youngs_modulus_MPa) || !positive_finite(d->density_kg_m3)) {
    sq__err(err, err_sz, "body %d (%s): E = %g MPa and density = %g kg/m^3 must be > 0", b, nm,
            d->youngs_modulus_MPa, d->density_kg_m3);
    return SQ_ERR_INPUT;
  }
  if (!isfinite(d->damping_ratio) || d->damping_ratio < 0.0 || d->damping_ratio > 10.0) {
    sq__err(err, err_sz, "body %d (%s): damping ratio = %g: must be in [0, 10]", b, nm,
            d->damping_ratio);
    return SQ_ERR_INPUT;
  }
  if (d->rigid != 0 && d->rigid != 1) {
    sq__err(err, err_sz, "body %d (%s): rigid = %d: must be 0 or 1", b, nm, d->rigid);
    return SQ_ERR_INPUT;
  }
  if (!d->kinematic) {
    if (d->base_rule == SQ_BASE_SPRING_GIVEN && !positive_finite(d->base_stiffness_Nmm_per_rad)) {
      sq__err(err, err_sz, "body %d (%s): base stiffness = %g N*mm/rad: must be > 0", b, nm,
              d->base_stiffness_Nmm_per_rad);
      return SQ_ERR_INPUT;
    }
    if (d->base_rule == SQ_BASE_SPRING_ZERO_SLOPE && d->segment_count < 2) {
      sq__err(err, err_sz,
              "body %d (%s): the zero-slope base rule needs at least 2 segments (3 nodes), has %d",
              b, nm, d->segment_count);
      return SQ_ERR_INPUT;
    }
    if (d->base_rule != SQ_BASE_SPRING_GIVEN && d->base_rule != SQ_BASE_SPRING_ZERO_SLOPE) {
      sq__err(err, err_sz, "body %d (%s): unknown base rule %d", b, nm, (int)d->base_rule);
      return SQ_ERR_INPUT;
    }
  }
  if (!isfinite(d->rest_direction_deg) || !isfinite(d->initial_direction_deg)) {
    sq__err(err, err_sz, "body %d (%s): rest direction %g deg and initial direction %g deg: must be finite",
            b, nm, d->rest_direction_deg, d->initial_direction_deg);
    return SQ_ERR_INPUT;
  }
  char what[96];
  snprintf(what, sizeof what, "body %d (%s)", b, nm);
  sqStatus st = validate_path(&d->path, what, err, err_sz);
  if (st != SQ_OK) return st;
  if (d->carrier < -1 || d->carrier >= ncar) {
    sq__err(err, err_sz, "body %d (%s): carrier %d: the world has %s", b, nm, d->carrier,
            ncar ? "carriers 0 to the count - 1, or -1 for none" : "no carriers (use -1)");
    return SQ_ERR_INPUT;
  }
  if (d->carrier >= 0 && d->path.kind != SQ_PATH_FIXED) {
    sq__err(err, err_sz,
            "body %d (%s): rides carrier %d, so its path is an offset: its kind must be "
            "SQ_PATH_FIXED",
            b, nm, d->carrier);
    return SQ_ERR_INPUT;
  }
  if (d->material < 0 || d->material >= nmat) {
    sq__err(err, err_sz, "body %d (%s): material %d: the world has materials 0 to %d", b, nm,
            d->material, nmat - 1);
    return SQ_ERR_INPUT;
  }
  return SQ_OK;
}

sqStatus sq__validate_world(const sqWorldDef *def, char *err, size_t err_sz) {
  if (!def || def->body_count < 1 || def->body_count > SQ_MAX_BODIES || !def->bodies) {
    sq__err(err, err_sz, "world: body_count = %d: must be from 1 to %d", def ? def->body_count : 0,
            SQ_MAX_BODIES);
    return SQ_ERR_INPUT;
  }
  if (def->load_count < 0 || (def->load_count > 0 && !def->loads)) {
    sq__err(err, err_sz, "world: load_count = %d: needs a table of loads", def->load_count);
    return SQ_ERR_INPUT;
  }
  if (!isfinite(def->gravity_mm_s2[0]) || !isfinite(def->gravity_mm_s2[1])) {
    sq__err(err, err_sz, "world: gravity must be finite");
    return SQ_ERR_INPUT;
  }
  if (def->carrier_count < 0 || def->carrier_count > SQ_MAX_CARRIERS ||
      (def->carrier_count > 0 && !def->carriers)) {
    sq__err(err, err_sz, "world: carrier_count = %d: must be from 0 to %d, with a table",
            def->carrier_count, SQ_MAX_CARRIERS);
    return SQ_ERR_INPUT;
  }
  sqStatus st = validate_contact(def, err, err_sz);
  for (int c = 0; c < def->carrier_count && st == SQ_OK; c++)
    st = validate_carrier(&def->carriers[c], c, err, err_sz);
  for (int b = 0; b < def->body_count && st == SQ_OK; b++)
    st = validate_body(&def->bodies[b], b, def->material_count, def->carrier_count, err, err_sz);
  return st;
}
