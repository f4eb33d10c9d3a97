/*
 * integrate.c: the time integrators.
 *
 * After GSL's odeiv2 split: a system (sq__rhs), a stepper, a step-size
 * control and a driver.  The fixed-step classical RK4 of the paper is
 * written here rather than taken from gsl_odeiv2_step_rk4, because GSL's
 * rk4 always estimates its error by step doubling (three RK4 steps' worth
 * of right-hand sides per step); a fixed-step run needs none of that.  The
 * adaptive reference steppers (rkf45, rk8pd) are GSL's, driven by
 * gsl_odeiv2_evolve with a standard y-control.
 *
 * The stiff, error-controlled implicit method (SUNDIALS ARKODE, with
 * frozen contact modes and root-found events) is in implicit.c.
 *
 * Every path leaves the state untouched on failure: a step is computed into
 * a buffer, checked for finiteness, and only then accepted.
 */
#include "implicit.h"
#include "observe.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct sqIntegrator {
  sqIntegratorDef def;
  const sqModel *m;      /* the model of the step being taken (set by every call) */
  sqState *cur;          /* state being advanced (for the rhs counter) */
  sqScratch w;
  int dim;
  double *k1, *k2, *k3, *k4, *yt, *ynew;
  gsl_odeiv2_system sys;
  gsl_odeiv2_step *gstep;
  gsl_odeiv2_control *gctl;
  gsl_odeiv2_evolve *gev;
  int rhs_status;        /* last rhs status inside GSL */
  double *yhalf, *ytwo;  /* the step-doubling check's buffers */
  int no_input;          /* no moving base, no kinematic motion: energy must not grow */
  double t_quiet;        /* after this time (the load ramps) */
  double stable_dt;      /* the largest stable RK4 step at the last check (s) */
  double min_stable_dt;  /* its smallest value over the checks (s) */
  sqImplicit *imp;       /* integrator.method = implicit */
  /* RK4 with contact events (sqIntegratorDef.contact_events): the roots at
   * the step's start (then at the last point short of the first crossing),
   * at the step's end (then at the first point past it) and at a trial
   * point; the state a moment later for the slipping tracks' rates and its
   * scratch; a cut step leaves the rest to the next call, which ends on the
   * grid point mem.grid_t if it starts where the cut stopped (mem.cut_t) */
  double *g_buf, *y_eps, *y_try; /* g_buf: 3 g_cap values */
  int g_cap;
  sqScratch w_eps;
  /* the state the last step was of, and its generation then: the next
   * step of that state goes on with the solvers' own memory */
  const sqState *last_s;
  uint64_t last_gen;
};

/* The automatic method (docs/model.md, "The automatic method"): an implicit
 * step shorter than switch_ratio RK4 steps hands over to RK4 for a stint
 * of SQ_AUTO_LEN0 steps, doubled (to SQ_AUTO_LENMAX) when the implicit
 * method comes back short before it has taken SQ_AUTO_PROBE long steps; it resumes
 * with a first step of 2 switch_ratio dt_s. */
#define SQ_AUTO_LEN0 64
#define SQ_AUTO_LENMAX 4096
#define SQ_AUTO_PROBE 4

sqIntegratorDef sq_default_integrator_def(void) {
  sqIntegratorDef d;
  memset(&d, 0, sizeof d); /* every field a later version adds starts at 0 */
  d.kind = SQ_INTEGRATOR_RK4;
  d.dt_s = 1e-6;
  d.abs_tol = 1e-10;
  d.rel_tol = 1e-10;
  d.min_dt_s = 1e-15;
  d.check_every = 500;
  d.check_stability = 1;
  d.switch_ratio = 16.0;
  return d;
}

static const char *const kind_names[] = {"rk4", "rkf45", "rk8pd", "implicit", "auto"};
#define SQ_KINDS 5

int sq_integrator_kind_from_name(const char *name) {
  for (int i = 0; i < SQ_KINDS; i++)
    if (strcmp(name, kind_names[i]) == 0) return i;
  return -1;
}

const char *sq_integrator_kind_name(sqIntegratorKind k) {
  return (k >= 0 && (int)k < SQ_KINDS) ? kind_names[k] : "unknown";
}

static int gsl_rhs(double t, const double y[], double dydt[], void *params) {
  sqIntegrator *in = params;
  in->cur->stats.rhs_evals++;
  int r = sq__rhs(in->m, t, y, dydt, &in->w, in->cur);
  in->rhs_status = r;
  if (r == 0) return GSL_SUCCESS;
  return r > 0 ? GSL_FAILURE : GSL_EBADFUNC;
}

void sq_integrator_free(sqIntegrator *in) {
  if (!in) return;
  sq__implicit_free(in->imp);
  if (in->gev) gsl_odeiv2_evolve_free(in->gev);
  if (in->gctl) gsl_odeiv2_control_free(in->gctl);
  if (in->gstep) gsl_odeiv2_step_free(in->gstep);
  sq__scratch_free(&in->w);
  sq__scratch_free(&in->w_eps);
  free(in->g_buf);
  free(in->y_eps);
  free(in->k1);
  free(in);
}

sqStatus sq_integrator_new(const sqModel *m, const sqIntegratorDef *def, sqIntegrator **out,
                           char *err, size_t err_sz) {
  *out = NULL;
  if (def->kind < SQ_INTEGRATOR_RK4 || def->kind > SQ_INTEGRATOR_AUTO) {
    sq__err(err, err_sz, "integrator: unknown kind %d (rk4, rkf45, rk8pd, implicit, auto)",
            (int)def->kind);
    return SQ_ERR_INPUT;
  }
  if (!isfinite(def->dt_s) || def->dt_s <= 0.0 || def->dt_s > 1.0) {
    sq__err(err, err_sz, "integrator: dt = %g s: must be in (0, 1]", def->dt_s);
    return SQ_ERR_INPUT;
  }
  if (def->kind != SQ_INTEGRATOR_RK4 &&
      (!(def->abs_tol > 0.0) || !(def->rel_tol >= 0.0) || !(def->min_dt_s > 0.0) ||
       !isfinite(def->abs_tol) || !isfinite(def->rel_tol))) {
    sq__err(err, err_sz, "integrator: tolerances abs %g, rel %g and min_dt %g s must be > 0",
            def->abs_tol, def->rel_tol, def->min_dt_s);
    return SQ_ERR_INPUT;
  }
  if ((def->kind == SQ_INTEGRATOR_RKF45 || def->kind == SQ_INTEGRATOR_RK8PD ||
       def->kind == SQ_INTEGRATOR_IMPLICIT) &&
      def->min_dt_s > def->dt_s) { /* auto's RK4 takes such a step over instead */
    sq__err(err, err_sz,
            "integrator: min_dt = %g s is above the first step dt = %g s: that step would be a "
            "collapse at once (SQ_ERR_STEP_COLLAPSE at t = 0); a min_dt at most dt",
            def->min_dt_s, def->dt_s);
    return SQ_ERR_INPUT;
  }
  if ((def->contact_events != 0 && def->contact_events != 1) ||
      (def->check_stability != 0 && def->check_stability != 1)) {
    sq__err(err, err_sz, "integrator: contact_events = %d and check_stability = %d: each 0 or 1",
            def->contact_events, def->check_stability);
    return SQ_ERR_INPUT;
  }
  if (def->kind == SQ_INTEGRATOR_AUTO && !(def->switch_ratio >= 1.0 && isfinite(def->switch_ratio))) {
    sq__err(err, err_sz, "integrator: switch_ratio = %g: must be a finite number >= 1",
            def->switch_ratio);
    return SQ_ERR_INPUT;
  }
  sqIntegrator *in = calloc(1, sizeof *in);
  if (!in) return SQ_ERR_NOMEM;
  in->def = *def;
  in->m = m;
  in->dim = 2 * m->dof;
  size_t d = (size_t)(in->dim > 0 ? in->dim : 1);
  in->k1 = calloc(8 * d, sizeof(double));
  if (!in->k1 || sq__scratch_init(&in->w, m) != SQ_OK) {
    sq_integrator_free(in);
    return SQ_ERR_NOMEM;
  }
  in->k2 = in->k1 + d;
  in->k3 = in->k2 + d;
  in->k4 = in->k3 + d;
  in->yt = in->k4 + d;
  in->ynew = in->yt + d;
  in->yhalf = in->ynew + d;
  in->ytwo = in->yhalf + d;
  in->stable_dt = in->min_stable_dt = INFINITY;
  if (def->check_every < 0) {
    sq__err(err, err_sz, "integrator: check_every = %d must be >= 0", def->check_every);
    sq_integrator_free(in);
    return SQ_ERR_INPUT;
  }
  if (def->contact_events && (def->kind == SQ_INTEGRATOR_RKF45 || def->kind == SQ_INTEGRATOR_RK8PD)) {
    sq__err(err, err_sz, "integrator: contact_events is for rk4 and auto (the implicit method "
                         "always locates the contact's switches), not %s", sq_integrator_kind_name(def->kind));
    sq_integrator_free(in);
    return SQ_ERR_INPUT;
  }
  if (def->contact_events && (def->kind == SQ_INTEGRATOR_RK4 || def->kind == SQ_INTEGRATOR_AUTO) &&
      in->dim > 0) {
    in->y_eps = malloc(2 * d * sizeof(double));
    if (!in->y_eps || sq__scratch_init(&in->w_eps, m) != SQ_OK) {
      sq_integrator_free(in);
      return SQ_ERR_NOMEM;
    }
    in->y_try = in->y_eps + d;
  }
  in->no_input = 1;
  for (int b = 0; b < m->body_count; b++)
    if (m->bodies[b].carrier < 0 && m->bodies[b].path.def.kind != SQ_PATH_FIXED) in->no_input = 0;
  for (int c = 0; c < m->carrier_count; c++) {
    const sqCarrierModel *cm = &m->carriers[c];
    /* a moving path, or an applied force (whose work the energy leaves out) */
    if (cm->path.def.kind != SQ_PATH_FIXED ||
        cm->force[0] != 0.0 || cm->force[1] != 0.0)
      in->no_input = 0;
  }
  in->t_quiet = 0.0;
  for (int l = 0; l < m->load_count; l++)
    if (m->loads[l].ramp_s > in->t_quiet) in->t_quiet = m->loads[l].ramp_s;
  if ((def->kind == SQ_INTEGRATOR_IMPLICIT || def->kind == SQ_INTEGRATOR_AUTO) && in->dim > 0) {
    if (in->dim > SQ_IMPLICIT_MAX_STATES) { /* its n x n Jacobian: 8 n^2 bytes */
      sq__err(err, err_sz,
              "integrator.method = %s keeps a dense Jacobian of the %d state variables (%.1f GB, "
              "and %d right-hand sides for each); it takes at most %d (e.g. fewer run.replicas or "
              "segments): use integrator.method = rk4 for a model this large",
              def->kind == SQ_INTEGRATOR_AUTO ? "auto" : "implicit", in->dim,
              8e-9 * (double)in->dim * (double)in->dim, in->dim, SQ_IMPLICIT_MAX_STATES);
      sq_integrator_free(in);
      return SQ_ERR_INPUT;
    }
    sqStatus st = sq__implicit_new(m, def, &in->imp);
    if (st != SQ_OK) {
      if (st == SQ_ERR_NOMEM)
        sq__err(err, err_sz, "integrator: out of memory for the implicit method's %d x %d Jacobian",
                in->dim, in->dim);
      if (st == SQ_ERR_INPUT)
        sq__err(err, err_sz, "integrator: the implicit method refused its settings (tolerances "
                             "abs %g, rel %g, min_dt %g s; or this SUNDIALS lacks ARKODE's "
                             "bootstrap predictor, docs/model.md)", def->abs_tol, def->rel_tol,
                def->min_dt_s);
      sq_integrator_free(in);
      return st;
    }
  } else if (def->kind != SQ_INTEGRATOR_RK4 && def->kind != SQ_INTEGRATOR_AUTO && in->dim > 0) {
    const gsl_odeiv2_step_type *T =
        def->kind == SQ_INTEGRATOR_RKF45 ? gsl_odeiv2_step_rkf45 : gsl_odeiv2_step_rk8pd;
    in->sys.function = gsl_rhs;
    in->sys.jacobian = NULL;
    in->sys.dimension = d;
    in->sys.params = in;
    in->gstep = gsl_odeiv2_step_alloc(T, d);
    in->gctl = gsl_odeiv2_control_y_new(def->abs_tol, def->rel_tol);
    in->gev = gsl_odeiv2_evolve_alloc(d);
    if (!in->gstep || !in->gctl || !in->gev) {
      sq_integrator_free(in);
      return SQ_ERR_NOMEM;
    }
  }
  *out = in;
  return SQ_OK;
}

static sqStatus rhs_status(int r) {
  if (r == 0) return SQ_OK;
  return r > 0 ? SQ_ERR_NONFINITE : SQ_ERR_SOLVE;
}

/* One classical RK4 step of h from (t, y) into out; the state is not touched. */
static sqStatus rk4_core(const sqModel *m, sqState *s, sqIntegrator *in, double t, const double *y,
                         double h, double *out) {
  int n = in->dim, r;
#define SQ_EVAL(tt, yy, kk)                         \
  do {                                              \
    s->stats.rhs_evals++;                           \
    r = sq__rhs(m, (tt), (yy), (kk), &in->w, s);    \
    if (r != 0) return rhs_status(r);               \
  } while (0)
  SQ_EVAL(t, y, in->k1);
  for (int i = 0; i < n; i++) in->yt[i] = y[i] + 0.5 * h * in->k1[i];
  SQ_EVAL(t + 0.5 * h, in->yt, in->k2);
  for (int i = 0; i < n; i++) in->yt[i] = y[i] + 0.5 * h * in->k2[i];
  SQ_EVAL(t + 0.5 * h, in->yt, in->k3);
  for (int i = 0; i < n; i++) in->yt[i] = y[i] + h * in->k3[i];
  SQ_EVAL(t + h, in->yt, in->k4);
#undef SQ_EVAL
  for (int i = 0; i < n; i++) {
    double v = y[i] + (h / 6.0) * (in->k1[i] + 2.0 * in->k2[i] + 2.0 * in->k3[i] + in->k4[i]);
    if (!isfinite(v)) return SQ_ERR_NONFINITE;
    out[i] = v;
  }
  return SQ_OK;
}

/* Classical RK4 is stable for w dt up to 2.785 on an undamped mode; the
 * bound on w (sq__omega_bound) covers the springs and every active
 * contact, so a step beyond 2.785 / w is refused before it goes wrong. */
#define SQ_RK4_STABILITY 2.785

static sqStatus check_stable(const sqModel *m, sqState *s, sqIntegrator *in, double h) {
  double w = sq__omega_bound(m, s, &in->w);
  in->stable_dt = w > 0.0 ? SQ_RK4_STABILITY / w : INFINITY;
  if (in->stable_dt < in->min_stable_dt) in->min_stable_dt = in->stable_dt;
  return h > in->stable_dt ? SQ_ERR_UNSTABLE : SQ_OK;
}

/* Accept the RK4 step of h in in->ynew, ending at t_new, after its
 * stability check and before its energy check (every check_every steps). */
static sqStatus rk4_accept(const sqModel *m, sqState *s, sqIntegrator *in, double h, double t_new) {
  sqStatus st;
  int check = in->def.check_every > 0 &&
              (s->stats.steps % (uint64_t)in->def.check_every == 0 || s->mem.check_next);
  s->mem.check_next = 0;
  if (check && in->def.check_stability && (st = check_stable(m, s, in, h)) != SQ_OK) return st;
  memcpy(s->y, in->ynew, sizeof(double) * (size_t)in->dim);
  s->t = t_new;
  s->stats.steps++;
  if (check && in->no_input && s->t > in->t_quiet) {
    /* without input, energy may only fall (damping, friction); an
     * unstable step makes it grow */
    sqEnergy e = sq_state_energy(m, s);
    double E = e.kinetic_mJ + e.spring_mJ + e.gravity_mJ + e.load_mJ + e.contact_mJ;
    if (!s->mem.e_seen || E < s->mem.e_min) s->mem.e_min = E;
    if (!s->mem.e_seen || fabs(E) > s->mem.e_max) s->mem.e_max = fabs(E);
    s->mem.e_seen = 1;
    if (E > s->mem.e_min + 1e-3 * s->mem.e_max + 1e-15) return SQ_ERR_ENERGY;
  }
  return SQ_OK;
}

/* One RK4 step of h, ending at t_new. */
static sqStatus rk4_step(const sqModel *m, sqState *s, sqIntegrator *in, double h, double t_new) {
  sqStatus st = rk4_core(m, s, in, s->t, s->y, h, in->ynew);
  return st != SQ_OK ? st : rk4_accept(m, s, in, h, t_new);
}

/* A root function changes sign between a and b (n values). */
static int crossed(const double *a, const double *b, int n) {
  for (int i = 0; i < n; i++)
    if ((a[i] < 0.0) != (b[i] < 0.0)) return 1;
  return 0;
}

/* The fraction *th of the RK4 step of h from the state at which the first
 * root of the contact law changes sign (sq__contact_roots, the tracks'
 * modes frozen; the roots at the start in in->g_buf), just past it, with
 * the state there in in->ynew and the roots short of it and past it in
 * *before and *after: a secant on every crossing root, the earliest
 * taken, kept 1 % inside the bracket, bisection when one end keeps moving;
 * to 1e-4 of the step.  *th = 1 if no root changes sign within the step. */
static sqStatus first_switch(const sqModel *m, sqState *s, sqIntegrator *in, double h, int nr,
                             double *th, const double **before, const double **after) {
  double *glo = in->g_buf, *ghi = in->g_buf + in->g_cap, *gt = in->g_buf + 2 * in->g_cap;
  sqStatus st = rk4_core(m, s, in, s->t, s->y, h, in->ynew);
  if (st != SQ_OK) return st;
  sq__contact_roots(m, s->t + h, in->ynew, &in->w, &in->w_eps, in->y_eps, s, ghi);
  *th = 1.0;
  *before = glo;
  *after = ghi;
  if (!crossed(glo, ghi, nr)) return SQ_OK;
  double lo = 0.0, hi = 1.0;
  int same = 0, last = 0;
  for (int it = 0; it < 60 && hi - lo > 1e-4; it++) {
    double x = hi;
    if (same >= 2) {
      x = 0.5 * (lo + hi);
    } else {
      for (int i = 0; i < nr; i++) {
        if ((glo[i] < 0.0) == (ghi[i] < 0.0)) continue;
        double den = ghi[i] - glo[i];
        double xi = den != 0.0 ? hi - ghi[i] * (hi - lo) / den : 0.5 * (lo + hi);
        if (xi < x) x = xi;
      }
      double pad = 1e-2 * (hi - lo);
      x = x < lo + pad ? lo + pad : x > hi - pad ? hi - pad : x;
    }
    if ((st = rk4_core(m, s, in, s->t, s->y, x * h, in->y_try)) != SQ_OK) return st;
    sq__contact_roots(m, s->t + x * h, in->y_try, &in->w, &in->w_eps, in->y_eps, s, gt);
    int side = crossed(glo, gt, nr) ? 1 : -1;
    same = side == last ? same + 1 : 1;
    last = side;
    double *q = gt;
    if (side > 0) {
      hi = x;
      memcpy(in->ynew, in->y_try, sizeof(double) * (size_t)in->dim);
      gt = ghi, ghi = q;
    } else {
      lo = x;
      gt = glo, glo = q;
    }
  }
  *th = hi;
  *before = glo;
  *after = ghi;
  return SQ_OK;
}

/* One RK4 step with contact events: the step of h, or its part up to just
 * past the first switch of the contact law, into s, ending at step_end if
 * it was not cut (*cut = 0); a track that stops slipping there is put on
 * the stick side of its cap first (sq__contact_restick), since its anchor
 * lags the slip that went on up to the switch. */
static sqStatus rk4_events_step(const sqModel *m, sqState *s, sqIntegrator *in, double h,
                                double step_end, int *cut) {
  int nr = 2 * s->ncon;
  *cut = 0;
  s->mem.located = 0;
  if (nr == 0) return rk4_step(m, s, in, h, step_end); /* no track: no switch */
  if (nr > in->g_cap) {
    double *g = realloc(in->g_buf, 3 * sizeof(double) * (size_t)nr);
    if (!g) return SQ_ERR_NOMEM;
    in->g_buf = g;
    in->g_cap = nr;
  }
  in->w.frozen = 1;
  sq__contact_roots(m, s->t, s->y, &in->w, &in->w_eps, in->y_eps, s, in->g_buf);
  double th;
  const double *before, *after;
  sqStatus st = first_switch(m, s, in, h, nr, &th, &before, &after);
  in->w.frozen = 0;
  if (st != SQ_OK) return st;
  if (!crossed(before, after, nr)) return rk4_accept(m, s, in, h, step_end);
  /* a switch within the step's last 1e-4 ends it there, past the switch */
  *cut = th < 1.0;
  s->mem.located = 1;
  st = *cut ? rk4_accept(m, s, in, th * h, s->t + th * h) : rk4_accept(m, s, in, h, step_end);
  if (st != SQ_OK) return st;
  sq__nodes(m, s->t, s->y, &in->w);
  for (int i = 0; i < s->ncon; i++) {
    if ((before[2 * i + 1] < 0.0) != (after[2 * i + 1] < 0.0) && s->con[i].active &&
        s->con[i].slipping)
      sq__contact_restick(m, &in->w, s, i);
    if (crossed(before + 2 * i, after + 2 * i, 2)) s->work.events++;
  }
  return SQ_OK;
}

static sqStatus adaptive_step(sqState *s, sqIntegrator *in, double t_max) {
  memcpy(in->ynew, s->y, sizeof(double) * (size_t)in->dim);
  double t = s->t;
  size_t fails0 = in->gev->failed_steps;
  int g = gsl_odeiv2_evolve_apply(in->gev, in->gctl, in->gstep, &in->sys, &t, t_max, &s->mem.h,
                                  in->ynew);
  s->stats.rejected += in->gev->failed_steps - fails0;
  if (g != GSL_SUCCESS) return in->rhs_status < 0 ? SQ_ERR_SOLVE : SQ_ERR_NONFINITE;
  for (int i = 0; i < in->dim; i++)
    if (!isfinite(in->ynew[i])) return SQ_ERR_NONFINITE;
  if (s->mem.h < in->def.min_dt_s) return SQ_ERR_STEP_COLLAPSE;
  memcpy(s->y, in->ynew, sizeof(double) * (size_t)in->dim);
  s->t = t;
  s->stats.steps++;
  return SQ_OK;
}

static sqStatus step_once(const sqModel *m, sqState *s, sqIntegrator *in, double t_max) {
  double room = t_max - s->t;
  if (in->dim == 0) { /* nothing moves but the kinematic paths */
    s->t += room < in->def.dt_s ? room : in->def.dt_s;
    s->stats.steps++;
    return SQ_OK;
  }
  if (in->def.kind == SQ_INTEGRATOR_RK4 || in->def.kind == SQ_INTEGRATOR_AUTO) {
    double h = in->def.dt_s;
    if (in->def.kind == SQ_INTEGRATOR_AUTO) {
      /* RK4 stints keep to the dt_s grid of plain RK4 (its rows and its
       * samples of a force peak fall at the same times) */
      double k = floor(s->t / h + 1e-6) + 1.0, to = k * h;
      if (to - s->t < 1e-3 * h) to += h; /* rounding left t just short of a grid point */
      h = to - s->t;
    }
    /* take the remainder in one step rather than leave a sliver */
    int last = room < h * (1.0 + 1e-9);
    if (last) h = room;
    if (in->y_eps) {
      double end = last ? t_max : s->t + h;
      if (sq__integrator_mid_step(in, s)) { /* after a cut, the rest of the step, to its grid point */
        h = s->mem.grid_t - s->t;
        last = room < h * (1.0 + 1e-9);
        end = last ? t_max : s->mem.grid_t;
        if (last) h = room;
      }
      int cut;
      sqStatus st = rk4_events_step(m, s, in, h, end, &cut);
      if (st == SQ_OK) {
        s->mem.grid_t = cut ? end : NAN;
        s->mem.cut_t = cut ? s->t : NAN;
      }
      return st;
    }
    sqStatus st = rk4_step(m, s, in, h, s->t + h);
    if (st == SQ_OK && last) s->t = t_max;
    return st;
  }
  return adaptive_step(s, in, t_max);
}

/* A hand-over of the automatic method to RK4: a stint twice as long as the
 * last one if the implicit method had not yet taken SQ_AUTO_PROBE long
 * steps since it resumed, else SQ_AUTO_LEN0 steps, with RK4's stability
 * check on its first step. */
static void start_stint(sqState *s) {
  int len = s->mem.auto_probe < SQ_AUTO_PROBE ? 2 * s->mem.auto_len : SQ_AUTO_LEN0;
  s->mem.auto_len = len < SQ_AUTO_LENMAX ? len : SQ_AUTO_LENMAX;
  s->mem.auto_left = s->mem.auto_len;
  s->mem.auto_probe = 0;
  s->mem.check_next = 1;
  s->work.switches++;
}

/* After an implicit step of the automatic method: a step its error control
 * chose (sq__implicit_full_step) shorter than switch_ratio RK4 steps starts
 * an RK4 stint. */
static void auto_switch(sqIntegrator *in, sqState *s) {
  double h = sq__implicit_full_step(in->imp);
  if (!(h > 0.0)) return;
  if (h >= in->def.switch_ratio * in->def.dt_s) {
    s->mem.auto_probe++;
    return;
  }
  start_stint(s);
}

/* The automatic method: an implicit step that failed (its step collapsed,
 * its Newton iteration or a trial state broke down; the state is untouched)
 * is taken by RK4 instead, in a stint as after a short step (whose last
 * step restarts the implicit method); RK4's own checks then say whether
 * the model itself is broken.  Returns 1 if RK4 takes over. */
static int auto_rescue(sqState *s, sqStatus st) {
  if (st != SQ_ERR_STEP_COLLAPSE && st != SQ_ERR_SOLVE && st != SQ_ERR_NONFINITE) return 0;
  start_stint(s);
  return 1;
}

/* The model and state this call works on: the same for every method. */
static sqStatus bind(const sqModel *m, sqState *s, sqIntegrator *in) {
  if (!sq__state_of(m, s) || s->dim != in->dim || 2 * m->dof != in->dim ||
      m->total_segments > in->w.total_segments || m->max_n > in->w.max_n)
    return SQ_ERR_INPUT;
  if (m != in->m) in->w.key_valid = in->w_eps.key_valid = 0; /* another model: not its nodes */
  in->m = m;
  in->cur = s;
  return SQ_OK;
}

const sqScratch *sq__integrator_scratch(const sqIntegrator *in) { return in ? &in->w : NULL; }

/* A state's run as a new integrator starts it (sqRunMemory): no energy
 * seen, the adaptive step dt_s, the implicit method's first step dt_s, no
 * stint (the first hand-over starts one of SQ_AUTO_LEN0 steps), no cut
 * step. */
static void run_memory_init(const sqIntegrator *in, sqState *s) {
  sqRunMemory *r = &s->mem;
  r->fresh = 0;
  r->owner = in;
  r->kind = in->def.kind;
  r->dt_s = in->def.dt_s;
  r->e_min = r->e_max = 0.0;
  r->e_seen = 0;
  r->check_next = 0;
  r->h = in->def.dt_s;
  r->h_imp = r->h_next = 0.0;
  r->auto_left = 0;
  r->auto_len = SQ_AUTO_LEN0 / 2;
  r->auto_probe = SQ_AUTO_PROBE;
  r->grid_t = r->cut_t = NAN;
  r->located = 0;
}

/* A step, then the contact history's update at the accepted state: the
 * history never changes inside a step's stages. */
static sqStatus step_state(const sqModel *m, sqState *s, sqIntegrator *in, double t_max) {
  sqStatus st;
  if (!(t_max - s->t > 0.0)) return SQ_OK;
  if ((st = sq__contact_ensure(m, s, &in->w)) != SQ_OK) return st;
  if (in->imp && s->mem.auto_left == 0) {
    /* the implicit method restarts when the update changes the modes */
    int n0 = s->ncon;
    st = sq__implicit_step(in->imp, m, s, t_max);
    if (st == SQ_OK) {
      if (in->def.kind == SQ_INTEGRATOR_AUTO) auto_switch(in, s);
      if ((st = sq__contact_update(m, s, &in->w)) == SQ_OK)
        sq__implicit_tracks_updated(in->imp, s->con_next, n0, s); /* the old tracks, swapped */
      return st;
    }
    if (!(in->def.kind == SQ_INTEGRATOR_AUTO && auto_rescue(s, st))) return st;
  }
  if (s->mem.auto_left > 0 && --s->mem.auto_left == 0) /* the stint's last RK4 step: restart after it */
    sq__implicit_hint_step(in->imp, s, 2.0 * in->def.switch_ratio * in->def.dt_s);
  int n0 = s->ncon;
  if ((st = step_once(m, s, in, t_max)) != SQ_OK) return st;
  if (in->def.kind == SQ_INTEGRATOR_AUTO) s->work.rk4_steps++;
  st = sq__contact_update(m, s, &in->w);
  if (st == SQ_OK && in->y_eps && !s->mem.located) /* the old tracks are in con_next now */
    s->work.unlocated += (uint64_t)sq__contact_unlocated(s->con_next, n0, s->con, s->ncon);
  return st;
}

/* What the integrator remembers of a run between steps is the state's
 * (sqRunMemory): a state set from outside, or last stepped by another
 * integrator or with other settings, starts its run afresh; a state that
 * is not the one this integrator stepped last (or was set since) has GSL's
 * or ARKODE's own memory started again, from the state's own step. */
sqStatus sq_step(const sqModel *m, sqState *s, sqIntegrator *in, double t_max) {
  if (isnan(t_max)) return SQ_ERR_INPUT;
  /* no limit: one step of the method's own size (an infinite stop time
   * would put the implicit method's state at t = inf) */
  if (t_max > DBL_MAX) t_max = DBL_MAX;
  sqStatus st = bind(m, s, in);
  if (st != SQ_OK) return st;
  sqRunMemory *r = &s->mem;
  int fresh = r->fresh || r->owner != in || r->kind != (int)in->def.kind || r->dt_s != in->def.dt_s;
  if (fresh) run_memory_init(in, s);
  if (fresh || s != in->last_s || r->gen != in->last_gen) {
    if (in->gev) gsl_odeiv2_evolve_reset(in->gev);
    if (in->imp) sq__implicit_switch(in->imp, s);
  }
  st = step_state(m, s, in, t_max);
  in->last_s = s;
  in->last_gen = r->gen;
  return st;
}

int sq__integrator_mid_step(const sqIntegrator *in, const sqState *s) {
  return in && in->y_eps && s->t == s->mem.cut_t && s->mem.grid_t > s->t;
}

sqStatus sq_advance_steps(const sqModel *m, sqState *s, sqIntegrator *in, double t_end,
                          long max_steps, int *done) {
  if (done) *done = 0;
  if (!isfinite(t_end)) return SQ_ERR_INPUT; /* infinity would never end */
  for (long k = 0; s->t < t_end && (max_steps <= 0 || k < max_steps); k++) {
    sqStatus st = sq_step(m, s, in, t_end);
    if (st != SQ_OK) return st;
  }
  if (done) *done = !(s->t < t_end);
  return SQ_OK;
}

sqStatus sq_advance(const sqModel *m, sqState *s, sqIntegrator *in, double t_end) {
  return sq_advance_steps(m, s, in, t_end, 0, NULL);
}

double sq_integrator_stable_dt_s(const sqIntegrator *in) { return in->stable_dt; }
double sq_integrator_min_stable_dt_s(const sqIntegrator *in) { return in->min_stable_dt; }

sqStatus sq_eval_rhs(const sqModel *m, sqState *s, sqIntegrator *in, double *dydt) {
  sqStatus st = bind(m, s, in);
  if (st != SQ_OK) return st;
  s->stats.rhs_evals++;
  if ((st = sq__contact_ensure(m, s, &in->w)) != SQ_OK) return st;
  return rhs_status(sq__rhs(m, s->t, s->y, dydt ? dydt : in->k1, &in->w, s));
}
