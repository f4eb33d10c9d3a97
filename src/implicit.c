/*
 * implicit.c: integrator.method = implicit (docs/model.md#the-implicit-method).
 *
 * SUNDIALS ARKODE's ARKStep, fully implicit, with the L-stable ESDIRK
 * ARK436L2SA_DIRK_6_3_4 (6 stages, order 4, embedded order 3), a Newton
 * iteration on a dense LU, and error control on the angles (abs_tol rad),
 * the carriers' coordinates (abs_tol mm) and the rates (1e3 abs_tol per
 * s), all relative to rel_tol.  The step is set by accuracy, not by the
 * stiffest mode: the method is stable for any step.
 *
 * Every internal step of ARKODE (ARK_ONE_STEP) is one sq_step, so the
 * contact history is updated after each accepted step as with RK4.  Between
 * events the right-hand side runs with frozen contact modes (friction.c,
 * contact_events.c): smooth, so no step straddles a switch of the force
 * law; ARKODE's root finding stops at every switch (touch, release, stick
 * -> slip and back), and the integration restarts there with the modes the
 * update found.  It restarts also when the update changes the track set
 * (a node enters or leaves the tracking band) or a mode without a root
 * (counted as unlocated), and at the model's time breakpoints (a carrier's
 * release, the end of a force ramp).  A one-step method loses nothing by a
 * restart: the next step starts at the size of the last one.
 *
 * The Jacobian is exactly structured: y = (q, w), dq/dt = w, so its upper
 * half [0 I] is set exactly, and the lower half (the accelerations'
 * derivatives) by forward differences of the right-hand side, one per
 * coordinate (2 dof right-hand sides per Jacobian); ARKODE reuses it over
 * many steps.  The same structure halves the Newton system (reduced_ls):
 * with J = [0 I; A B] the matrix I - gamma J is solved through the dof x dof
 * matrix I - gamma B - gamma^2 A (GSL's LU), 8 times less factorising and
 * a third of the solving of the full 2 dof system.
 */
#include "implicit.h"

#include <arkode/arkode_arkstep.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

/* the rates' absolute tolerance per unit of abs_tol (1/s) */
#define SQ_RATE_TOL_SCALE 1e3

struct sqImplicit {
  sqIntegratorDef def;
  const sqModel *m;
  sqState *s;             /* the state being advanced (set by every step) */
  int dim;
  SUNContext ctx;
  void *mem;
  N_Vector y, atol;
  SUNMatrix A;
  SUNLinearSolver LS;
  sqScratch w, wr, wr2;   /* the right-hand side's (frozen), the roots' two */
  double *ytmp;           /* 2 dim: the roots' and the Jacobian's work */
  int *rootsfound, nroots_cap, nroots;
  int started, restart;   /* ARKODE initialised; restart before the next step */
  int switched;           /* the restart is on a state switched to (sq__implicit_switch) */
  double h_last;          /* the last step taken (s) */
  int last_full;          /* the error control chose it (sq__implicit_full_step) */
  int cut_before;         /* the step before was cut short, or started the integration */
  double *breaks;         /* time breakpoints, increasing (s) */
  int nbreaks;
  int rhs_status;
  uint64_t newton0;       /* Newton iterations before the last restart */
  gsl_matrix *R;          /* the reduced Newton matrix, LU-factorised */
  gsl_permutation *perm;
  gsl_vector *rv;         /* its right-hand side, then solution */
  double gamma;           /* of the last factorisation */
};

static int rhs_fn(sunrealtype t, N_Vector y, N_Vector ydot, void *ud) {
  sqImplicit *im = ud;
  im->s->stats.rhs_evals++;
  int r = sq__rhs(im->m, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), &im->w, im->s);
  im->rhs_status = r;
  return r == 0 ? 0 : (r > 0 ? 1 : -1);
}

static int root_fn(sunrealtype t, N_Vector y, sunrealtype *g, void *ud) {
  sqImplicit *im = ud;
  sq__contact_roots(im->m, t, N_VGetArrayPointer(y), &im->wr, &im->wr2, im->ytmp, im->s, g);
  return 0;
}

/* The exactly structured Jacobian: [0 I] above, differences below. */
static int jac_fn(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *ud, N_Vector t1,
                  N_Vector t2, N_Vector t3) {
  (void)t2;
  (void)t3;
  sqImplicit *im = ud;
  int n = im->dim, nd = n / 2;
  double *yv = N_VGetArrayPointer(y), *f0 = N_VGetArrayPointer(fy), *f1 = N_VGetArrayPointer(t1);
  double *yp = im->ytmp + n;
  memcpy(yp, yv, sizeof(double) * (size_t)n);
  SUNMatZero(J);
  for (int i = 0; i < nd; i++) SM_ELEMENT_D(J, i, nd + i) = 1.0;
  for (int j = 0; j < n; j++) {
    double inc = 1.4901161193847656e-08 * (fabs(yv[j]) > 1.0 ? fabs(yv[j]) : 1.0);
    yp[j] = yv[j] + inc;
    inc = yp[j] - yv[j]; /* the increment as represented */
    im->s->stats.rhs_evals++;
    int r = sq__rhs(im->m, t, yp, f1, &im->w, im->s);
    yp[j] = yv[j];
    if (r != 0) {
      im->rhs_status = r;
      return r > 0 ? 1 : -1;
    }
    double *col = SM_COLUMN_D(J, j);
    for (int i = nd; i < n; i++) col[i] = (f1[i] - f0[i]) / inc;
  }
  im->s->work.jac_evals++;
  return 0;
}

/* The Newton system (I - gamma J) x = b with J = [0 I; A B], as ARKODE
 * forms it (M = I - gamma J: M11 = I, M12 = -gamma I exactly): x1 = b1 +
 * gamma x2 and (M22 + gamma M21) x2 = b2 - M21 b1, M22 + gamma M21 =
 * I - gamma B - gamma^2 A. */
static SUNLinearSolver_Type ls_type(SUNLinearSolver S) {
  (void)S;
  return SUNLINEARSOLVER_DIRECT;
}
static SUNLinearSolver_ID ls_id(SUNLinearSolver S) {
  (void)S;
  return SUNLINEARSOLVER_CUSTOM;
}
static int ls_init(SUNLinearSolver S) {
  (void)S;
  return SUNLS_SUCCESS;
}
static int ls_setup(SUNLinearSolver S, SUNMatrix M) {
  sqImplicit *im = S->content;
  int nd = im->dim / 2, sig;
  double g = -SM_ELEMENT_D(M, 0, nd);
  for (int j = 0; j < nd; j++) {
    const double *c21 = SM_COLUMN_D(M, j) + nd, *c22 = SM_COLUMN_D(M, nd + j) + nd;
    for (int i = 0; i < nd; i++) gsl_matrix_set(im->R, (size_t)i, (size_t)j, c22[i] + g * c21[i]);
  }
  im->gamma = g;
  if (gsl_linalg_LU_decomp(im->R, im->perm, &sig) != GSL_SUCCESS) return SUNLS_LUFACT_FAIL;
  for (int i = 0; i < nd; i++)
    if (gsl_matrix_get(im->R, (size_t)i, (size_t)i) == 0.0) return SUNLS_LUFACT_FAIL;
  return SUNLS_SUCCESS;
}
static int ls_solve(SUNLinearSolver S, SUNMatrix M, N_Vector x, N_Vector b, sunrealtype tol) {
  (void)tol;
  sqImplicit *im = S->content;
  int nd = im->dim / 2;
  const double *bv = N_VGetArrayPointer(b);
  double *xv = N_VGetArrayPointer(x);
  for (int i = 0; i < nd; i++) gsl_vector_set(im->rv, (size_t)i, bv[nd + i]);
  for (int j = 0; j < nd; j++) { /* - M21 b1 */
    const double *c21 = SM_COLUMN_D(M, j) + nd;
    double bj = bv[j];
    if (bj != 0.0)
      for (int i = 0; i < nd; i++) im->rv->data[i] -= c21[i] * bj;
  }
  if (gsl_linalg_LU_svx(im->R, im->perm, im->rv) != GSL_SUCCESS) return SUNLS_PACKAGE_FAIL_UNREC;
  for (int i = 0; i < nd; i++) {
    xv[nd + i] = im->rv->data[i];
    xv[i] = bv[i] + im->gamma * xv[nd + i];
  }
  return SUNLS_SUCCESS;
}
static sunindextype ls_lastflag(SUNLinearSolver S) {
  (void)S;
  return 0;
}
static int ls_free(SUNLinearSolver S) {
  S->content = NULL; /* the integrator's */
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

static SUNLinearSolver reduced_ls(sqImplicit *im) {
  SUNLinearSolver S = SUNLinSolNewEmpty(im->ctx);
  if (!S) return NULL;
  S->content = im;
  S->ops->gettype = ls_type;
  S->ops->getid = ls_id;
  S->ops->initialize = ls_init;
  S->ops->setup = ls_setup;
  S->ops->solve = ls_solve;
  S->ops->lastflag = ls_lastflag;
  S->ops->free = ls_free;
  return S;
}

static void silent(int code, const char *mod, const char *fn, char *msg, void *ud) {
  (void)code;
  (void)mod;
  (void)fn;
  (void)msg;
  (void)ud;
}

static int dcmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

void sq__implicit_free(sqImplicit *im) {
  if (!im) return;
  if (im->mem) ARKStepFree(&im->mem);
  if (im->LS) SUNLinSolFree(im->LS);
  if (im->A) SUNMatDestroy(im->A);
  if (im->R) gsl_matrix_free(im->R);
  if (im->perm) gsl_permutation_free(im->perm);
  if (im->rv) gsl_vector_free(im->rv);
  if (im->y) N_VDestroy(im->y);
  if (im->atol) N_VDestroy(im->atol);
  if (im->ctx) SUNContext_Free(&im->ctx);
  sq__scratch_free(&im->w);
  sq__scratch_free(&im->wr);
  sq__scratch_free(&im->wr2);
  free(im->ytmp);
  free(im->rootsfound);
  free(im->breaks);
  free(im);
}

sqStatus sq__implicit_new(const sqModel *m, const sqIntegratorDef *def, sqImplicit **out) {
  *out = NULL;
  sqImplicit *im = calloc(1, sizeof *im);
  if (!im) return SQ_ERR_NOMEM;
  im->def = *def;
  im->m = m;
  im->dim = 2 * m->dof;
  int n = im->dim;
  im->ytmp = calloc((size_t)(2 * n + 1), sizeof(double));
  im->breaks = malloc(sizeof(double) * (size_t)(2 * m->carrier_count + m->load_count + 1));
  if (!im->ytmp || !im->breaks || sq__scratch_init(&im->w, m) != SQ_OK ||
      sq__scratch_init(&im->wr, m) != SQ_OK || sq__scratch_init(&im->wr2, m) != SQ_OK)
    goto nomem;
  im->w.frozen = 1;
  /* the right-hand side's kinks in time: a carrier's release and the end
   * of its force ramp, the ends of the load ramps */
  for (int c = 0; c < m->carrier_count; c++) {
    im->breaks[im->nbreaks++] = m->carriers[c].release;
    im->breaks[im->nbreaks++] = m->carriers[c].release + m->carriers[c].ramp;
  }
  for (int l = 0; l < m->load_count; l++) im->breaks[im->nbreaks++] = m->loads[l].ramp_s;
  qsort(im->breaks, (size_t)im->nbreaks, sizeof(double), dcmp);
  if (SUNContext_Create(NULL, &im->ctx) != 0) goto nomem;
  im->y = N_VNew_Serial(n, im->ctx);
  im->atol = N_VNew_Serial(n, im->ctx);
  im->A = SUNDenseMatrix(n, n, im->ctx);
  if (!im->y || !im->atol || !im->A) goto nomem;
  im->R = gsl_matrix_alloc((size_t)m->dof, (size_t)m->dof);
  im->perm = gsl_permutation_alloc((size_t)m->dof);
  im->rv = gsl_vector_alloc((size_t)m->dof);
  if (!im->R || !im->perm || !im->rv || !(im->LS = reduced_ls(im))) goto nomem;
  double *at = N_VGetArrayPointer(im->atol);
  for (int i = 0; i < n; i++) at[i] = i < m->dof ? def->abs_tol : SQ_RATE_TOL_SCALE * def->abs_tol;
  N_VConst(0.0, im->y);
  im->mem = ARKStepCreate(NULL, rhs_fn, 0.0, im->y, im->ctx);
  if (!im->mem) goto nomem;
  if (ARKStepSetErrHandlerFn(im->mem, silent, NULL) != ARK_SUCCESS ||
      ARKStepSVtolerances(im->mem, def->rel_tol, im->atol) != ARK_SUCCESS ||
      ARKStepSetUserData(im->mem, im) != ARK_SUCCESS ||
      ARKStepSetLinearSolver(im->mem, im->LS, im->A) != ARK_SUCCESS ||
      ARKStepSetJacFn(im->mem, jac_fn) != ARK_SUCCESS ||
      ARKStepSetTableNum(im->mem, ARKODE_ARK436L2SA_DIRK_6_3_4, ARKODE_ERK_NONE) != ARK_SUCCESS ||
      ARKStepSetMaxNumSteps(im->mem, -1) != ARK_SUCCESS || /* the driver keeps the budgets */
      ARKStepSetMinStep(im->mem, def->min_dt_s) != ARK_SUCCESS ||
      /* a Newton iteration that needs more than 5 iterations fails fast and
       * the step is cut; the Jacobian is refreshed only when gamma changes
       * by more than a factor 2 (research i11: fewer right-hand sides) */
      ARKStepSetMaxNonlinIters(im->mem, 5) != ARK_SUCCESS ||
      ARKStepSetDeltaGammaMax(im->mem, 1.0) != ARK_SUCCESS ||
      /* each stage's Newton iteration starts from ARKODE's bootstrap
       * predictor (a quadratic Hermite interpolant through y_n, f(y_n) and
       * the latest stage with c_i > 0) rather than from y_n: 13-64 % fewer
       * right-hand sides on the engagement and glass-arm examples, 10-20x
       * fewer steps on the load cells.  SUNDIALS 6.4.1 (Debian 12) accepts
       * it but reports it deprecated (to the silent handler above); if a
       * later SUNDIALS drops it, the implicit method refuses its settings
       * (SQ_ERR_INPUT) rather than run with another predictor unnoticed */
      ARKStepSetPredictorMethod(im->mem, 4) != ARK_SUCCESS) {
    sq__implicit_free(im);
    return SQ_ERR_INPUT;
  }
  im->restart = 1;
  *out = im;
  return SQ_OK;
nomem:
  sq__implicit_free(im);
  return SQ_ERR_NOMEM;
}

/* Newton iterations since the last (re)start. */
static uint64_t newton_iters(const sqImplicit *im) {
  long nni = 0;
  ARKStepGetNumNonlinSolvIters(im->mem, &nni);
  return (uint64_t)nni;
}

/* Start (again) at the state: its time, coordinates and tracks. */
static sqStatus restart(sqImplicit *im, sqState *s) {
  if (im->started) im->newton0 += newton_iters(im);
  memcpy(N_VGetArrayPointer(im->y), s->y, sizeof(double) * (size_t)im->dim);
  int nr = 2 * s->ncon;
  if (nr > im->nroots_cap) {
    int *p = realloc(im->rootsfound, sizeof(int) * (size_t)nr);
    if (!p) return SQ_ERR_NOMEM;
    im->rootsfound = p;
    im->nroots_cap = nr;
  }
  /* at an event or a breakpoint the last step's size; on a state switched
   * to, the step ARKODE would have taken next on it, as if it had gone on */
  double h0 = im->switched ? s->mem.h_next : s->mem.h_imp;
  im->switched = 0;
  if (ARKStepReInit(im->mem, NULL, rhs_fn, s->t, im->y) != ARK_SUCCESS ||
      ARKStepRootInit(im->mem, nr, nr > 0 ? root_fn : NULL) != ARK_SUCCESS ||
      ARKStepSetInitStep(im->mem, h0 > 0.0 ? h0 : im->def.dt_s) != ARK_SUCCESS)
    return SQ_ERR_NOMEM;
  if (nr > 0) ARKStepSetNoInactiveRootWarn(im->mem);
  im->nroots = nr;
  if (im->started) s->work.restarts++;
  im->started = 1;
  im->restart = 0;
  im->cut_before = 1; /* the first step is the start step, not the error control's */
  return SQ_OK;
}

/* The first breakpoint after t, or +Inf. */
static double next_break(const sqImplicit *im, double t) {
  for (int i = 0; i < im->nbreaks; i++)
    if (im->breaks[i] > t * (1.0 + 1e-14) + 1e-300) return im->breaks[i];
  return INFINITY;
}

static sqStatus fail_status(const sqImplicit *im, int flag) {
  switch (flag) {
  case ARK_RHSFUNC_FAIL:
  case ARK_FIRST_RHSFUNC_ERR:
  case ARK_REPTD_RHSFUNC_ERR:
  case ARK_UNREC_RHSFUNC_ERR:
  case ARK_LSETUP_FAIL:
  case ARK_LSOLVE_FAIL:
    return im->rhs_status < 0 ? SQ_ERR_SOLVE : SQ_ERR_NONFINITE;
  case ARK_MEM_FAIL: return SQ_ERR_NOMEM;
  default: return SQ_ERR_STEP_COLLAPSE; /* error-test or convergence failures at the minimum step */
  }
}

sqStatus sq__implicit_step(sqImplicit *im, const sqModel *m, sqState *s, double t_max) {
  if (m != im->m) im->w.key_valid = im->wr.key_valid = im->wr2.key_valid = 0; /* another model */
  im->m = m;
  im->s = s;
  /* a state set from outside, or another state, was restarted on by
   * sq__implicit_switch (sq_step tells them by the state's generation) */
  sqStatus st;
  if (im->restart && (st = restart(im, s)) != SQ_OK) return st;
  double tb = next_break(im, s->t), tstop = tb < t_max ? tb : t_max;
  if (!(tstop - s->t > 1e-14 * fabs(tstop))) { /* a sliver: nothing to integrate */
    s->t = tstop;
    im->restart = 1;
    im->last_full = 0;
    im->cut_before = 1;
    return SQ_OK;
  }
  ARKStepSetStopTime(im->mem, tstop);
  double t = s->t;
  int flag = ARKStepEvolve(im->mem, tstop, im->y, &t, ARK_ONE_STEP);
  if (flag < 0) return fail_status(im, flag);
  const double *y = N_VGetArrayPointer(im->y);
  for (int i = 0; i < im->dim; i++)
    if (!isfinite(y[i])) return SQ_ERR_NONFINITE;
  memcpy(s->y, y, sizeof(double) * (size_t)im->dim);
  s->t = flag == ARK_TSTOP_RETURN ? tstop : t;
  s->stats.steps++;
  ARKStepGetLastStep(im->mem, &im->h_last);
  s->mem.h_imp = im->h_last;
  ARKStepGetCurrentStep(im->mem, &s->mem.h_next);
  /* a step after a cut one starts from the cut size (ARKODE grows it by a
   * bounded factor), the first from the start step: neither is the error
   * control's own choice */
  im->last_full = flag == ARK_SUCCESS && !im->cut_before;
  im->cut_before = flag != ARK_SUCCESS;
  s->work.newton_iters = im->newton0 + newton_iters(im);
  if (flag == ARK_TSTOP_RETURN && s->t == tb) im->restart = 1;
  if (flag == ARK_ROOT_RETURN) {
    /* ARKODE returns at the root (its interpolant) but has stepped beyond:
     * start again here, after the restick of the tracks that stop slipping */
    ARKStepGetRootInfo(im->mem, im->rootsfound);
    sq__nodes(m, s->t, s->y, &im->wr);
    for (int i = 0; i < im->nroots / 2 && i < s->ncon; i++) {
      if (im->rootsfound[2 * i + 1] && s->con[i].active && s->con[i].slipping)
        sq__contact_restick(m, &im->wr, s, i);
      if (im->rootsfound[2 * i] || im->rootsfound[2 * i + 1]) s->work.events++;
    }
    im->restart = 1;
  }
  return SQ_OK;
}

double sq__implicit_full_step(const sqImplicit *im) { return im->last_full ? im->h_last : 0.0; }

void sq__implicit_switch(sqImplicit *im, const sqState *s) {
  im->restart = 1;
  im->switched = 1;
  im->started = 0; /* not a restart of this state's integration: not counted */
  im->newton0 = s->work.newton_iters;
}

void sq__implicit_hint_step(sqImplicit *im, sqState *s, double h) {
  s->mem.h_imp = s->mem.h_next = h;
  im->restart = 1;
}

void sq__implicit_tracks_updated(sqImplicit *im, const sqContact *old, int na, sqState *s) {
  if (!sq__contact_modes_differ(old, na, s->con, s->ncon)) return;
  if (!im->restart) {
    /* no root stopped this step: a node entered or left the band (no
     * force: harmless), or a mode changed that no root saw, such as a node
     * that entered the band and touched within one step (unlocated) */
    s->work.unlocated += (uint64_t)sq__contact_unlocated(old, na, s->con, s->ncon);
  }
  im->restart = 1;
}
