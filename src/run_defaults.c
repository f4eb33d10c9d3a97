/* run_defaults.c: the kinds' defaults (the paper's values) and the life of
 * a run: new, copy, free. */
#include "runcfg.h"

#include <stdlib.h>
#include <string.h>

void sq__run_defaults(sqRunParams *d, int kind) {
  memset(d, 0, sizeof *d);
  d->kind = kind;
  d->t_end_s = 0.2;
  d->output_interval_s = 2e-4;
  d->frame_interval_s = 2e-3;
  d->stop_on_lost_contact = 1;
  d->lost_contact_hold_s = 2e-3;
  d->max_steps = SQ_RUN_DEFAULT_MAX_STEPS;
  d->anchor_force_N = 3.0;   /* docs/model.md#anchoring */
  d->anchor_travel_mm = 0.5;
  d->anchor_slide_mm = 0.25;
  d->replicas = 1;
  d->replica_spacing_mm = 30.0;
  d->method = SQ_INTEGRATOR_RK4;
  d->dt_s = 5e-7;
  d->abs_tol = d->rel_tol = sq__run_default_tol(d->method);
  d->check_every = 500;
  d->contact_events = 0;
  d->switch_ratio = sq_default_integrator_def().switch_ratio; /* one default, the library's */
  d->Kn_N_per_mm = 930.0;
  d->d_ref_mm = 0.009;
  d->Ks_N_per_mm = 930.0;
  d->damping_Ns_per_mm = 0.0;
  d->band_mm = 0.09;               /* 10 d_ref */
  d->penetration_limit_mm = 0.027; /* 3 d_ref */
  d->mu_scale_plastic = 0.13;
  d->mu_scale_glass = 0.29;
  d->mu_glass_plastic = 0.3;
  d->mu_scale_wood = 0.13;
  d->floor = kind == SQ_KIND_ENGAGEMENT || kind == SQ_KIND_BELLY;
  d->end_caps = 1;
  d->contact_geometry = SQ_CONTACT_CENTERLINE;
  d->joint_radius_mm = 0.027;      /* 3 d_ref */
  d->scale_segments = 8;
  d->k_base_Nmm_per_rad = 4.0;
  d->theta0_deg = 5.0;
  d->theta_free_deg = 14.0;
  d->belly_angle_deg = 0.0;
  d->scale_E_MPa = 400.0;
  d->scale_density_kg_m3 = 4900.0;
  d->scale_damping_ratio = 0.01;
  d->pillar_segments = 8;
  d->pillar_E_MPa = 2280.0;
  d->pillar_density_kg_m3 = 1390.0;
  d->pillar_damping_ratio = 0.1;
  d->scale_shape = sq_paper_scale_shape();
  d->pillar_shape = sq_paper_pillar_shape();
  d->belly_mass_kg = 0.73; /* the lighter of the paper's two corn snakes */
  d->belly_length_mm = 1000.0;
  d->belly_scales = 16;
  d->belly_pitch_mm = 10.0;
  d->belly_x0_mm = -0.5;
  d->belly_height_mm = 4.6; /* a scale at 5 deg reaches 0.22 mm below a 4 mm pillar's top */
  d->belly_lift_mm = 1.0;
  d->belly_lower_s = 0.02;
  d->belly_normal = SQ_BELLY_NORMAL_HELD;
  d->surface_pillars = 16;
  d->surface_pitch_mm = 10.0;
  d->surface_x0_mm = 0.0;
  d->surface_height_mm = 4.0;
  d->surface_segment_mm = 0.5; /* the paper's 4 mm pillar in 8 segments */
  d->surface_height_spread_mm = 0.0;
  d->surface_position_spread_mm = 0.0;
  d->surface_seed = 1;
  d->surface_incline_deg = 0.0;
  d->drive_kind = SQ_DRIVE_VELOCITY;
  d->drive_direction = SQ_DRIVE_BACKWARD;
  d->drive_speed_mm_s = 26.2;
  d->drive_pull_N = 0.0;
  d->drive_ramp_s = 0.01;
  d->drive_sliding_speed_mm_s = 1.0;
  d->drive_hold_tolerance_mm = 0.5;
  d->drive_slide_limit_mm = 30.0;
  d->F0_N = 0.16;
  d->overlap_mm = 0.2;
  d->path_kind = SQ_RUNPATH_CONSTANT_VELOCITY;
  d->vx_mm_s = 26.2; /* paper section 4: 3.4 mm in 0.13 s */
  d->path_time_unit_s = 0.0;   /* the file's header says, else s */
  d->path_length_unit_mm = 0.0; /* the file's header says, else mm */
  d->arm_contact_height_mm = 3.0;
  d->arm_speed_mm_s = 20.0;
  d->arm_gap_mm = 0.02;
  d->arm_length_mm = 5.0;
  d->lc_k_Nmm_per_rad = 1250.0;
  d->lc_length_mm = 40.0;
  d->lc_width_mm = 5.0;
  d->lc_thickness_mm = 1.0;
  d->lc_density_kg_m3 = 2500.0;
  d->lc_scale_base_x_mm = -7.0;
  d->lc_scale_base_y_mm = 36.0;
  d->lc_initial_opening_deg = 10.0;
  d->lc_approach_speed_mm_s = 20.0;
  d->lc_approach = SQ_LC_APPROACH_LINE;
  d->lc_approach_angle_deg = 0.0;
  d->lc_settle_s = 0.0;
  if (kind == SQ_KIND_GLASS_ARM) {
    d->t_end_s = 0.3;
    d->output_interval_s = 5e-4;
    d->frame_interval_s = 1e-2;
  } else if (kind == SQ_KIND_LOAD_CELL) {
    d->t_end_s = 1.0; /* the run ends when the base arrives */
    d->output_interval_s = 5e-4;
    d->frame_interval_s = 1e-2;
    d->stop_on_lost_contact = 0;
    d->k_base_Nmm_per_rad = 8.0;
    d->theta_free_deg = 0.0; /* passive: rest flush with the belly */
    d->vx_mm_s = 0.0;
  } else if (kind == SQ_KIND_BELLY) {
    d->t_end_s = 0.3;
    d->frame_interval_s = 1e-2;
  }
}

sqStatus sq_run_new(const char *kind, const char *base_dir, sqRun **out, char *err, size_t err_sz) {
  *out = NULL;
  int k = kind ? sq__kind_index(kind) : -1;
  if (k < 0) {
    sq__err(err, err_sz, "run.kind: '%s' is not one of engagement, glass_arm, load_cell, belly",
            kind ? kind : "");
    return SQ_ERR_INPUT;
  }
  sqRun *r = calloc(1, sizeof *r);
  if (!r) return SQ_ERR_NOMEM;
  sq__run_defaults(&r->p, k);
  snprintf(r->base_dir, sizeof r->base_dir, "%s", base_dir && *base_dir ? base_dir : ".");
  *out = r;
  return SQ_OK;
}

double sq__run_default_tol(int method) {
  return method == SQ_INTEGRATOR_IMPLICIT || method == SQ_INTEGRATOR_AUTO ? SQ_RUN_TOL_IMPLICIT
                                                                          : SQ_RUN_TOL_ADAPTIVE;
}

double sq_default_tolerance(sqIntegratorKind kind) { return sq__run_default_tol((int)kind); }

sqRun *sq_run_copy(const sqRun *r) {
  sqRun *c = malloc(sizeof *c);
  if (c) *c = *r;
  return c;
}

void sq_run_free(sqRun *r) { free(r); }

const char *sq_run_kind(const sqRun *r) { return sq__kind_name(r->p.kind); }
const char *sq_run_kind_name(int i) { return i >= 0 && i < SQ_KIND_COUNT ? sq__kind_name(i) : NULL; }

int sq_run_table_file(const sqRun *r, char *path, size_t n) {
  if (r->p.kind != SQ_KIND_ENGAGEMENT || r->p.path_kind != SQ_RUNPATH_TABLE || !r->p.path_file[0])
    return 0;
  char full[sizeof r->base_dir + sizeof r->p.path_file + 1];
  sq__run_path(r, r->p.path_file, full, sizeof full);
  if (n > 0) snprintf(path, n, "%s", full);
  return strlen(full) < n ? 1 : -1; /* -1: it does not fit; path holds its first n - 1 bytes */
}

void sq__run_path(const sqRun *r, const char *file, char *out, size_t n) {
  if (file[0] == '/' || !r->base_dir[0])
    snprintf(out, n, "%s", file);
  else
    snprintf(out, n, "%s/%s", r->base_dir, file);
}

