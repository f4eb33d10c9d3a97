/* cmd_analysis.c: `squama estimate-k` (paper 3.7, Table 2) and
 * `squama scales-needed` (section 4). */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char help_k[] =
    "usage: squama estimate-k FILE.csv --out DIR [--mu MU]\n"
    "\n"
    "The scale's base stiffness from load-cell measurements (paper eq. 8, Table 2):\n"
    "k = (F d2 +/- mu F d1) / theta_o for sliding up (+) and down (-), and the\n"
    "interval consistent with every row (max of the downs to min of the ups).\n"
    "FILE.csv: scale,theta_b_deg,theta_o_deg,F_N,d2_mm,d1_mm (examples/table2.csv).\n"
    "\n"
    "  --out DIR  writes DIR/k_estimates.csv, DIR/k_interval.csv, DIR/run.ini\n"
    "  --mu MU    scale-glass kinetic friction, default 0.29 (paper)\n";

int cmd_estimate_k(int argc, char **argv) {
  Args a = {argc, argv, 2, "estimate-k"};
  const char *v, *out = NULL, *file = NULL;
  double mu = 0.29;
  int bad = 0;
  while (a.i < argc) {
    if (arg_flag(&a, "--help") || arg_flag(&a, "-h")) {
      fputs(help_k, stdout);
      return EXIT_OK;
    } else if (arg_take(&a, "--out", &v, &bad)) {
      out = v;
    } else if (arg_take(&a, "--mu", &v, &bad)) {
      if (!bad && !parse_double(v, &mu)) {
        fprintf(stderr, "squama estimate-k: --mu: '%s' is not a number\n", v);
        return EXIT_INPUT;
      }
    } else if (argv[a.i][0] != '-' && !file) {
      file = argv[a.i++];
    } else {
      fprintf(stderr, "squama estimate-k: unknown option '%s'\n%s", argv[a.i], help_k);
      return EXIT_INPUT;
    }
    if (bad) return EXIT_INPUT;
  }
  if (!file || !out) {
    fprintf(stderr, "squama estimate-k: a table and --out are required\n%s", help_k);
    return EXIT_INPUT;
  }
  sqLoadCellRow *rows;
  int n;
  char err[1024];
  sqStatus st = sq_read_load_cell_table(file, &rows, &n, err, sizeof err);
  if (st != SQ_OK) {
    fprintf(stderr, "squama estimate-k: %s\n", err);
    return EXIT_INPUT;
  }
  sqStiffnessEstimate *k = calloc((size_t)n, sizeof *k);
  double lo, hi;
  int ok;
  st = k ? sq_estimate_k(rows, n, mu, k, &lo, &hi, &ok, err, sizeof err) : SQ_ERR_NOMEM;
  if (st != SQ_OK) {
    fprintf(stderr, "squama estimate-k: %s: %s\n", file, err);
    free(rows);
    free(k);
    return cli_exit_for(st);
  }
  OutFile fe, fi, fr;
  int rc = EXIT_RUNTIME;
  if (out_mkdir_p(out) != 0 || out_open(&fe, out, "k_estimates.csv") != 0) goto end;
  if (out_open(&fi, out, "k_interval.csv") != 0) {
    out_abort(&fe);
    goto end;
  }
  if (out_open(&fr, out, "run.ini") != 0) {
    out_abort(&fe);
    out_abort(&fi);
    goto end;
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
  fprintf(fr.f, "\n[estimate_k]\ntable = %s\nmu = %.10g\nrows = %d\n", file, mu, n);
  rc = (out_commit(&fe) || out_commit(&fi) || out_commit(&fr)) ? EXIT_RUNTIME : EXIT_OK;
end:
  free(rows);
  free(k);
  return rc;
}

static const char help_s[] =
    "usage: squama scales-needed [--force-N F,...] [--mass-kg M,...] [--incline-deg A]\n"
    "                            [--mu-body MU] [--from FILE.csv] [--out DIR]\n"
    "\n"
    "Section 4: a scale resisting a horizontal force F holds F/(m g) of the\n"
    "body's weight; on an incline of A degrees (90 = vertical, climbing) the\n"
    "scales must carry m g (sin A - mu_body cos A), so ceil(that / F) engaged\n"
    "scales hold the snake.\n"
    "\n"
    "  --force-N LIST   resisting force per scale, default 0.16,0.35,0.5 (paper)\n"
    "  --from FILE.csv  take the forces from a CSV's peak_F_N (or F_N) column,\n"
    "                   e.g. a run's summary.csv or a sweep's sweep.csv\n"
    "  --mass-kg LIST   body mass, default 0.73,0.85 (the paper's two snakes)\n"
    "  --incline-deg A  default 90 (a vertical surface)\n"
    "  --mu-body MU     Coulomb friction of the rest of the belly, default 0\n"
    "  --out DIR        also write DIR/scales_needed.csv\n";

/* Positive finite values of column peak_F_N (else F_N) of a CSV. */
static int forces_from(const char *file, double *out, int max) {
  FILE *f = fopen(file, "r");
  if (!f) {
    fprintf(stderr, "squama scales-needed: cannot open %s\n", file);
    return -1;
  }
  char line[8192];
  int col = -1, n = 0, lineno = 0;
  while (fgets(line, sizeof line, f)) {
    lineno++;
    if (line[0] == '#') continue;
    char *fld[128];
    int nf = 0;
    for (char *p = line; nf < 128;) {
      fld[nf++] = p;
      char *c = strpbrk(p, ",\n\r");
      if (!c) break;
      int end = *c != ',';
      *c = '\0';
      if (end) break;
      p = c + 1;
    }
    if (col < 0) {
      for (int i = 0; i < nf; i++)
        if (strcmp(fld[i], "peak_F_N") == 0) col = i;
      for (int i = 0; i < nf && col < 0; i++)
        if (strcmp(fld[i], "F_N") == 0) col = i;
      if (col < 0) {
        fprintf(stderr, "squama scales-needed: %s:%d: no peak_F_N or F_N column\n", file, lineno);
        fclose(f);
        return -1;
      }
      continue;
    }
    double v;
    if (col < nf && parse_double(fld[col], &v) && v > 0.0 && n < max) out[n++] = v;
  }
  fclose(f);
  if (n == 0) fprintf(stderr, "squama scales-needed: %s: no positive forces in the column\n", file);
  return n > 0 ? n : -1;
}

int cmd_scales_needed(int argc, char **argv) {
  Args a = {argc, argv, 2, "scales-needed"};
  const char *v, *out = NULL;
  static double forces[100000];
  double masses[64] = {0.73, 0.85}, incline = 90.0, mu_body = 0.0;
  int nf = 3, nm = 2, bad = 0;
  forces[0] = 0.16;
  forces[1] = 0.35;
  forces[2] = 0.5;
  while (a.i < argc) {
    if (arg_flag(&a, "--help") || arg_flag(&a, "-h")) {
      fputs(help_s, stdout);
      return EXIT_OK;
    } else if (arg_take(&a, "--force-N", &v, &bad)) {
      if (!bad && (nf = parse_double_list(v, forces, 1000)) <= 0) {
        fprintf(stderr, "squama scales-needed: --force-N: '%s' is not a list of numbers\n", v);
        return EXIT_INPUT;
      }
    } else if (arg_take(&a, "--from", &v, &bad)) {
      if (!bad && (nf = forces_from(v, forces, 100000)) <= 0) return EXIT_INPUT;
    } else if (arg_take(&a, "--mass-kg", &v, &bad)) {
      if (!bad && (nm = parse_double_list(v, masses, 64)) <= 0) {
        fprintf(stderr, "squama scales-needed: --mass-kg: '%s' is not a list of numbers\n", v);
        return EXIT_INPUT;
      }
    } else if (arg_take(&a, "--incline-deg", &v, &bad)) {
      if (!bad && !parse_double(v, &incline)) {
        fprintf(stderr, "squama scales-needed: --incline-deg: '%s' is not a number\n", v);
        return EXIT_INPUT;
      }
    } else if (arg_take(&a, "--mu-body", &v, &bad)) {
      if (!bad && !parse_double(v, &mu_body)) {
        fprintf(stderr, "squama scales-needed: --mu-body: '%s' is not a number\n", v);
        return EXIT_INPUT;
      }
    } else if (arg_take(&a, "--out", &v, &bad)) {
      out = v;
    } else {
      fprintf(stderr, "squama scales-needed: unknown option '%s'\n%s", argv[a.i], help_s);
      return EXIT_INPUT;
    }
    if (bad) return EXIT_INPUT;
  }
  sqScalesNeeded r;
  for (int i = 0; i < nf; i++)
    for (int j = 0; j < nm; j++)
      if (sq_scales_needed(forces[i], masses[j], incline, mu_body, &r) != SQ_OK) {
        fprintf(stderr,
                "squama scales-needed: force %g N, mass %g kg, incline %g deg, mu_body %g: forces "
                "and masses must be > 0, the incline in [0, 90] deg, mu_body >= 0\n",
                forces[i], masses[j], incline, mu_body);
        return EXIT_INPUT;
      }
  OutFile o;
  if (out && (out_mkdir_p(out) != 0 || out_open(&o, out, "scales_needed.csv") != 0))
    return EXIT_RUNTIME;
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
  printf("incline %g deg; the paper: forces of 0.16-0.5 N are about 6 %% of the body weight, so "
         "about 16 engaged scales hold the snake\n",
         incline);
  if (out && out_commit(&o) != 0) return EXIT_RUNTIME;
  return EXIT_OK;
}
