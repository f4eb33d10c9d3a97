/* cmd_analysis.c: `squama estimate-k` (paper 3.7, Table 2) and
 * `squama scales-needed` (section 4). */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const CliOption k_opts[] = {
    {"out", "DIR", "writes DIR/k_estimates.csv, DIR/k_interval.csv, DIR/run.ini and DIR/load_cell_table.csv (the table read)", 0},
    {"mu", "MU", "scale-glass kinetic friction, default 0.29 (paper)", 0},
};

static const CliCommand k_cmd = {
    "estimate-k", "FILE.csv --out DIR [--mu MU]",
    "The scale's base stiffness from load-cell measurements (paper eq. 8, Table 2):\n"
    "k = (F d2 +/- mu F d1) / theta_o for sliding up (+) and down (-), and the\n"
    "interval consistent with every row (max of the downs to min of the ups).\n"
    "FILE.csv: scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm (examples/table2.csv).\n",
    k_opts, (int)(sizeof k_opts / sizeof k_opts[0]), 1};

/* 1 if the table at `copy` reads as the n rows read from `file`. */
static int same_table(const char *copy, const sqLoadCellRow *rows, int n, const char *file,
                      char *err, size_t err_sz) {
  sqLoadCellRow *again = NULL;
  int m = 0, same = sq_read_load_cell_table(copy, &again, &m, err, err_sz) == SQ_OK && m == n;
  for (int i = 0; same && i < n; i++)
    same = !strcmp(again[i].scale, rows[i].scale) && again[i].theta_b_deg == rows[i].theta_b_deg &&
           again[i].theta_o_deg == rows[i].theta_o_deg && again[i].F_N == rows[i].F_N &&
           again[i].d2_mm == rows[i].d2_mm && again[i].d1_mm == rows[i].d1_mm;
  sq_free(again);
  if (!same)
    snprintf(err, err_sz, "%s: read twice, it gave other rows (it changed while it was read, or "
             "is a pipe): give a file that stays as it is", file);
  return same;
}

int cmd_estimate_k(int argc, char **argv) {
  CliArgs a;
  int rc = cli_parse(&k_cmd, argc, argv, &a);
  if (rc != EXIT_OK || a.help) {
    cli_args_free(&a);
    return rc;
  }
  const char *out = cli_opt(&k_cmd, &a, "out"), *file = a.npos ? a.pos[0] : NULL, *v;
  double mu = 0.29;
  int bad = (v = cli_opt(&k_cmd, &a, "mu")) && !cli_number(&k_cmd, "mu", v, &mu);
  cli_args_free(&a);
  if (bad) return EXIT_INPUT;
  if (!(mu >= 0.0 && mu <= 10.0)) { /* the library's range, named by the option (not the table) */
    cli_err("squama estimate-k: --mu %g: must be in [0, 10]\n", mu);
    return EXIT_INPUT;
  }
  if (!file || !out) {
    cli_err("squama estimate-k: a table and --out are required (squama estimate-k --help)\n");
    return EXIT_INPUT;
  }
  sqLoadCellRow *rows;
  int n;
  char err[1024];
  sqStatus st = sq_read_load_cell_table(file, &rows, &n, err, sizeof err);
  if (st != SQ_OK) {
    cli_err("squama estimate-k: %s\n", err);
    return st == SQ_ERR_NOMEM ? EXIT_RUNTIME : EXIT_INPUT;
  }
  sqStiffnessEstimate *k = calloc((size_t)n, sizeof *k);
  double lo, hi;
  int ok;
  st = k ? sq_estimate_k(rows, n, mu, k, &lo, &hi, &ok, err, sizeof err) : SQ_ERR_NOMEM;
  if (st != SQ_OK) {
    cli_err("squama estimate-k: %s: %s\n", file, err);
    sq_free(rows);
    free(k);
    return cli_exit_for(st);
  }
  OutFile fe, fi, fr;
  static const char *const names[] = {"k_estimates.csv", "k_interval.csv", "run.ini",
                                      "load_cell_table.csv", NULL};
  OutDir od;
  if ((rc = out_dir_begin(&od, out, "estimate-k", names)) != EXIT_OK) goto end;
  rc = EXIT_RUNTIME;
  if (out_dir_file(&od, &fe, "k_estimates.csv") != 0) goto abort;
  if (out_dir_file(&od, &fi, "k_interval.csv") != 0) {
    out_abort(&fe);
    goto abort;
  }
  if (out_dir_file(&od, &fr, "run.ini") != 0) {
    out_abort(&fe);
    out_abort(&fi);
    goto abort;
  }
  /* the table itself, so that the folder reruns without the original
   * (squama estimate-k DIR/load_cell_table.csv --out DIR2 --mu MU); the
   * copy is what the estimates were made from, read back and hashed (a file
   * that changed, or a pipe read once already, is bad input) */
  char copied[8400];
  snprintf(copied, sizeof copied, "%s/load_cell_table.csv", od.tmp);
  int copy_failed = out_copy(file, &od, "load_cell_table.csv", err, sizeof err) != 0;
  if (copy_failed || !same_table(copied, rows, n, file, err, sizeof err)) {
    if (err[0]) cli_err("squama estimate-k: %s\n", err); /* (a write failure was said) */
    cli_err("squama estimate-k: %s is as it was\n", out);
    if (!copy_failed) rc = EXIT_INPUT; /* copied, but not the same rows */
    out_abort(&fe);
    out_abort(&fi);
    out_abort(&fr);
    goto abort;
  }
  fprintf(fe.f, "scale,k_up_Nmm_per_rad,k_down_Nmm_per_rad\n");
  printf("base stiffness from eq. 8 (mu = %g, theta_o in radians)\n", mu);
  printf("%8s %12s %12s %10s %10s   %s\n", "scale", "theta_o_deg", "F_N", "k_up", "k_down",
         "(N*mm/rad)");
  for (int i = 0; i < n; i++) {
    fprintf(fe.f, "%s,%.10g,%.10g\n", rows[i].scale, k[i].k_up_Nmm_per_rad, k[i].k_down_Nmm_per_rad);
    printf("%8s %12.4g %12.4g %10.2f %10.2f\n", rows[i].scale, rows[i].theta_o_deg, rows[i].F_N,
           k[i].k_up_Nmm_per_rad, k[i].k_down_Nmm_per_rad);
  }
  fprintf(fi.f, "k_min_Nmm_per_rad,k_max_Nmm_per_rad,consistent\n%.10g,%.10g,%s\n", lo, hi,
          ok ? "true" : "false");
  if (ok)
    printf("consistent with every row: %.2f to %.2f N*mm/rad\n", lo, hi);
  else
    printf("no single k fits every row: max k_down %.2f > min k_up %.2f N*mm/rad\n", lo, hi);
  fprintf(fr.f, "# squama estimate-k\n");
  out_provenance(fr.f, argc, argv);
  /* the table by its bytes too, so the folder says which table made it */
  char sha[65], herr[256];
  fprintf(fr.f, "\n[estimate_k]\ntable = %s\n", file);
  if (sq_file_sha256(copied, sha, herr, sizeof herr) == SQ_OK) fprintf(fr.f, "table_sha256 = %s\n", sha);
  fprintf(fr.f, "table_copy = load_cell_table.csv\n");
  out_numbers(fr.f, "mu", &mu, 1);
  fprintf(fr.f, "rows = %d\n", n);
  if (out_commit(&fe) != 0) {
    out_abort(&fi);
    out_abort(&fr);
  } else if (out_commit(&fi) != 0) {
    out_abort(&fr);
  } else if (out_commit(&fr) == 0 && out_dir_commit(&od) == 0) {
    rc = EXIT_OK;
  }
abort:
  out_dir_abort(&od);
end:
  sq_free(rows);
  free(k);
  return rc;
}

static const CliOption s_opts[] = {
    {"force-N", "LIST", "resisting force per scale, default 0.16,0.35,0.5 (paper)", 0},
    {"from", "FILE.csv", "the forces from a CSV's peak_F_N (or F_N) column: a run's summary.csv, "
                         "a sweep's sweep.csv", 0},
    {"mass-kg", "LIST", "body mass, default 0.73,0.85 (the paper's two snakes)", 0},
    {"incline-deg", "A", "default 90 (a vertical surface)", 0},
    {"mu-body", "MU", "Coulomb friction of the rest of the belly, default 0", 0},
    {"out", "DIR", "also write DIR/scales_needed.csv and DIR/run.ini", 0},
};

static const CliCommand s_cmd = {
    "scales-needed", "[--force-N F,...] [--mass-kg M,...] [--incline-deg A] [--mu-body MU]\n"
                     "                            [--from FILE.csv] [--out DIR]",
    "Section 4: a scale resisting a horizontal force F holds F/(m g) of the\n"
    "body's weight; on an incline of A degrees (90 = vertical, climbing) the\n"
    "scales must carry m g (sin A - mu_body cos A), so ceil(that / F) engaged\n"
    "scales hold the snake.\n",
    s_opts, (int)(sizeof s_opts / sizeof s_opts[0]), 0};

#define MAX_FORCES 100000

typedef struct {
  const char *path;
  double *out;
  int col, n, max;
} ForceCtx;

static int force_row(void *user, const sqTableLine *L, char *err, size_t err_sz) {
  ForceCtx *c = user;
  if (c->col < 0) {
    for (int i = 0; i < L->count; i++)
      if (strcmp(L->field[i], "peak_F_N") == 0) c->col = i;
    for (int i = 0; i < L->count && c->col < 0; i++)
      if (strcmp(L->field[i], "F_N") == 0) c->col = i;
    if (c->col < 0) {
      snprintf(err, err_sz, "%s:%d: no peak_F_N or F_N column", c->path, L->line);
      return -1;
    }
    return 0;
  }
  double v;
  if (c->col < L->count && sq_parse_number(L->field[c->col], &v) && v > 0.0) {
    if (c->n == c->max) { /* not dropped silently */
      snprintf(err, err_sz, "%s:%d: more than %d forces", c->path, L->line, c->max);
      return -1;
    }
    c->out[c->n++] = v;
  }
  return 0;
}

/* Positive finite values of column peak_F_N (else F_N) of a CSV. */
static int forces_from(const char *file, double *out, int max) {
  ForceCtx c = {file, out, -1, 0, max};
  char err[1024];
  sqTableDef d = sq_default_table_def();
  d.delimiter = ',';
  d.max_rows = 100000000L;
  d.max_line_bytes = 1 << 16;
  if (sq_table_scan(file, &d, force_row, &c, err, sizeof err) != SQ_OK) {
    cli_err("squama scales-needed: %s\n", err);
    return -1;
  }
  if (c.n == 0) cli_err("squama scales-needed: %s: no positive forces in the column\n", file);
  return c.n > 0 ? c.n : -1;
}

int cmd_scales_needed(int argc, char **argv) {
  CliArgs a;
  int rc = cli_parse(&s_cmd, argc, argv, &a);
  if (rc != EXIT_OK || a.help) {
    cli_args_free(&a);
    return rc;
  }
  static double forces[MAX_FORCES];
  double masses[64] = {0.73, 0.85}, incline = 90.0, mu_body = 0.0;
  int nf = 3, nm = 2;
  forces[0] = 0.16;
  forces[1] = 0.35;
  forces[2] = 0.5;
  const char *out = cli_opt(&s_cmd, &a, "out"), *v;
  rc = EXIT_INPUT;
  if (cli_opt(&s_cmd, &a, "force-N") && cli_opt(&s_cmd, &a, "from")) {
    cli_err("squama scales-needed: --force-N and --from both give the forces: give one\n");
    rc = EXIT_INPUT;
    goto end;
  }
  if ((v = cli_opt(&s_cmd, &a, "force-N")) && (nf = sq_parse_number_list(v, forces, 1000)) <= 0) {
    cli_err("squama scales-needed: --force-N: '%s' is not a list of numbers\n", v);
    goto end;
  }
  if ((v = cli_opt(&s_cmd, &a, "from")) && (nf = forces_from(v, forces, MAX_FORCES)) <= 0) goto end;
  if ((v = cli_opt(&s_cmd, &a, "mass-kg")) && (nm = sq_parse_number_list(v, masses, 64)) <= 0) {
    cli_err("squama scales-needed: --mass-kg: '%s' is not a list of numbers\n", v);
    goto end;
  }
  if ((v = cli_opt(&s_cmd, &a, "incline-deg")) && !cli_number(&s_cmd, "incline-deg", v, &incline))
    goto end;
  if ((v = cli_opt(&s_cmd, &a, "mu-body")) && !cli_number(&s_cmd, "mu-body", v, &mu_body)) goto end;
  sqScalesNeeded r;
  for (int i = 0; i < nf; i++)
    for (int j = 0; j < nm; j++)
      if (sq_scales_needed(forces[i], masses[j], incline, mu_body, &r) != SQ_OK) {
        cli_err(
                "squama scales-needed: force %g N, mass %g kg, incline %g deg, mu_body %g: forces "
                "and masses must be > 0, the incline in [0, 90] deg, mu_body >= 0, and the count "
                "at most 2147483647 scales\n",
                forces[i], masses[j], incline, mu_body);
        goto end;
      }
  OutFile o;
  static const char *const names[] = {"scales_needed.csv", "run.ini", NULL};
  OutDir od;
  if (out && (rc = out_dir_begin(&od, out, "scales-needed", names)) != EXIT_OK) goto end;
  rc = EXIT_RUNTIME;
  if (out && out_dir_file(&od, &o, "scales_needed.csv") != 0) {
    out_dir_abort(&od);
    goto end;
  }
  if (out) fprintf(o.f, "force_N,mass_kg,incline_deg,mu_body,weight_N,load_N,share_of_weight,scales_needed\n");
  printf("%10s %9s %11s %9s %16s %14s\n", "force_N", "mass_kg", "weight_N", "load_N",
         "share_of_weight", "scales_needed");
  for (int i = 0; i < nf; i++)
    for (int j = 0; j < nm; j++) {
      sq_scales_needed(forces[i], masses[j], incline, mu_body, &r);
      if (nf <= 50)
        printf("%10.4g %9.4g %11.4g %9.4g %15.1f%% %14d\n", forces[i], masses[j], r.weight_N,
               r.load_N, 100 * r.share_of_weight, r.scales_needed);
      if (out)
        fprintf(o.f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d\n", forces[i], masses[j],
                incline, mu_body, r.weight_N, r.load_N, r.share_of_weight, r.scales_needed);
    }
  if (nf > 50) printf("(%d forces: see scales_needed.csv)\n", nf);
  /* the paper's 16 scales are for its scene: a vertical surface, the
   * scales alone holding the weight */
  double share = r.weight_N > 0.0 ? r.load_N / r.weight_N : 0.0; /* the same for every mass */
  if (incline == 90.0 && mu_body == 0.0)
    printf("incline 90 deg; the paper: forces of 0.16-0.5 N are about 6 %% of the body weight, so "
           "about 16 engaged scales hold the snake\n");
  else if (share <= 0.0)
    printf("incline %g deg, mu_body %g: the rest of the belly holds the snake (sin A - mu_body cos A "
           "<= 0), no scale is needed; the paper's 16 scales are for a vertical surface\n",
           incline, mu_body);
  else
    printf("incline %g deg, mu_body %g: the scales must carry m g (sin A - mu_body cos A) = %.3g m g "
           "(load_N); the paper's 16 scales are for a vertical surface (90 deg) with mu_body 0\n",
           incline, mu_body, share);
  rc = EXIT_OK;
  OutFile ini;
  if (out && out_commit(&o) == 0 && out_dir_file(&od, &ini, "run.ini") == 0) {
    fprintf(ini.f, "# squama scales-needed: the inputs of this folder\n");
    out_provenance(ini.f, argc, argv);
    fprintf(ini.f, "\n[scales_needed]\n");
    if ((v = cli_opt(&s_cmd, &a, "from"))) fprintf(ini.f, "from = %s\n", v);
    out_numbers(ini.f, "force_N", forces, nf);
    out_numbers(ini.f, "mass_kg", masses, nm);
    out_numbers(ini.f, "incline_deg", &incline, 1);
    out_numbers(ini.f, "mu_body", &mu_body, 1);
    if (out_commit(&ini) != 0) rc = EXIT_RUNTIME;
  } else if (out) {
    rc = EXIT_RUNTIME;
  }
  if (out && (rc != EXIT_OK || out_dir_commit(&od) != 0)) {
    out_dir_abort(&od);
    rc = EXIT_RUNTIME;
  }
end:
  cli_args_free(&a);
  return rc;
}
