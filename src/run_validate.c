/*
 * run_validate.c: the checks on a run's parameters that involve more than
 * one key (each key's own range is checked against the table in
 * run_keys.c first): what a file can say key by key but cannot mean
 * together, refused with the keys and values named.
 */
#include "runcfg.h"

#include <math.h>
#include <stdio.h>

sqStatus sq__run_check(const sqRunParams *d, char *err, size_t err_sz) {
  if (d->scale_segments % 2 != 0) {
    sq__err(err, err_sz, "scale.segments: %d must be even (half walled, half tip)",
            d->scale_segments);
    return SQ_ERR_INPUT;
  }
  if (d->output_interval_s > d->t_end_s || d->dt_s > d->output_interval_s) {
    sq__err(err, err_sz,
            "run.output_interval_s = %g s must lie between integrator.dt_s = %g s and run.t_end_s "
            "= %g s",
            d->output_interval_s, d->dt_s, d->t_end_s);
    return SQ_ERR_INPUT;
  }
  /* the step budget, before anything runs: a fixed step's count is known */
  double steps = d->t_end_s / d->dt_s;
  if (d->method == SQ_INTEGRATOR_RK4 && d->max_steps > 0 && steps > d->max_steps) {
    sq__err(err, err_sz,
            "run.max_steps: run.t_end_s / integrator.dt_s = %g s / %g s = %.3g steps, more than "
            "the budget run.max_steps = %.3g%s: raise run.max_steps (0 = no budget), or use a "
            "larger integrator.dt_s or a shorter run.t_end_s",
            d->t_end_s, d->dt_s, steps, d->max_steps,
            d->max_steps == SQ_RUN_DEFAULT_MAX_STEPS ? " (the default)" : "");
    return SQ_ERR_INPUT;
  }
  if (d->contact_events &&
      (d->method == SQ_INTEGRATOR_RKF45 || d->method == SQ_INTEGRATOR_RK8PD)) {
    sq__err(err, err_sz,
            "integrator.contact_events = true is for rk4 and auto (the implicit method always "
            "locates the contact's switches), not integrator.method = %s",
            sq_integrator_kind_name((sqIntegratorKind)d->method));
    return SQ_ERR_INPUT;
  }
  if (d->band_mm < d->d_ref_mm) {
    sq__err(err, err_sz, "contact.band_mm = %g must be at least contact.d_ref_mm = %g", d->band_mm,
            d->d_ref_mm);
    return SQ_ERR_INPUT;
  }
  if (d->kind == SQ_KIND_ENGAGEMENT && d->F0_N >= d->Kn_N_per_mm * d->d_ref_mm * 0.999) {
    sq__err(err, err_sz,
            "start.F0_N = %g N needs an initial penetration past d = 0 (Kn d_ref = %g N): lower "
            "F0 or raise Kn or d_ref",
            d->F0_N, d->Kn_N_per_mm * d->d_ref_mm);
    return SQ_ERR_INPUT;
  }
  const sqScaleShape *sh = &d->scale_shape;
  if (sh->wall_height_mm < sh->base_thickness_mm || sh->width_mm <= 2.0 * sh->base_thickness_mm) {
    sq__err(err, err_sz,
            "scale.wall_height_mm = %g must be at least scale.base_thickness_mm = %g, and "
            "scale.width_mm = %g more than twice it",
            sh->wall_height_mm, sh->base_thickness_mm, sh->width_mm);
    return SQ_ERR_INPUT;
  }
  if (d->kind == SQ_KIND_BELLY) {
    if (1 + d->belly_scales + d->surface_pillars > SQ_MAX_BODIES) { /* the floor, scales, pillars */
      sq__err(err, err_sz,
              "belly.scales = %d and surface.pillars = %d: with the floor %d bodies, more than "
              "the %d a world holds",
              d->belly_scales, d->surface_pillars, 1 + d->belly_scales + d->surface_pillars,
              SQ_MAX_BODIES);
      return SQ_ERR_INPUT;
    }
    double L = sh->walled_length_mm + sh->tip_length_mm;
    if ((d->belly_scales - 1) * d->belly_pitch_mm + L > d->belly_length_mm) {
      sq__err(err, err_sz,
              "belly.length_mm = %g mm: %d scales at belly.pitch_mm = %g mm and %g mm long need "
              "%g mm",
              d->belly_length_mm, d->belly_scales, d->belly_pitch_mm, L,
              (d->belly_scales - 1) * d->belly_pitch_mm + L);
      return SQ_ERR_INPUT;
    }
    if (d->surface_height_mm - d->surface_height_spread_mm < 0.5) {
      sq__err(err, err_sz,
              "surface.height_spread_mm = %g mm: the lowest pillar, surface.height_mm - spread = "
              "%g mm, must be at least 0.5 mm",
              d->surface_height_spread_mm, d->surface_height_mm - d->surface_height_spread_mm);
      return SQ_ERR_INPUT;
    }
    if (d->surface_pillars > 1 && 2.0 * d->surface_position_spread_mm >= d->surface_pitch_mm - 0.1) {
      sq__err(err, err_sz,
              "surface.position_spread_mm = %g mm: pillars %g mm apart would touch; it must be "
              "below half the pitch minus 0.05 mm",
              d->surface_position_spread_mm, d->surface_pitch_mm);
      return SQ_ERR_INPUT;
    }
    if (d->belly_lower_s + (d->drive_kind == SQ_DRIVE_VELOCITY ? d->drive_ramp_s : 0.0) >= d->t_end_s) {
      sq__err(err, err_sz,
              "run.t_end_s = %g s ends before the drive is under way: belly.lower_s = %g s%s",
              d->t_end_s, d->belly_lower_s,
              d->drive_kind == SQ_DRIVE_VELOCITY ? " plus drive.ramp_s" : "");
      return SQ_ERR_INPUT;
    }
  }
  if (d->kind == SQ_KIND_GLASS_ARM && !(d->arm_contact_height_mm <= d->pillar_shape.length_mm - 0.01)) {
    sq__err(err, err_sz,
            "glass_arm.contact_height_mm = %g mm must be below the pillar's top, pillar.length_mm "
            "= %g mm, by 0.01 mm at least: an arm above the pillar passes over it",
            d->arm_contact_height_mm, d->pillar_shape.length_mm);
    return SQ_ERR_INPUT;
  }
  if (d->kind == SQ_KIND_ENGAGEMENT && d->path_kind == SQ_RUNPATH_TABLE && !d->path_file[0]) {
    sq__err(err, err_sz, "path.file: missing; path.kind = table needs it");
    return SQ_ERR_INPUT;
  }
  return SQ_OK;
}
