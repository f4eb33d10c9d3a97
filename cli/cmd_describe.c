/* cmd_describe.c: `squama describe`: a body's derived segment table. */
#include "cli.h"

#include <string.h>

static const char help[] =
    "usage: squama describe --body scale|pillar [--segments N] [--k-base-Nmm-per-rad K]\n"
    "\n"
    "Prints the body's derived segment table as CSV on stdout (paper 3.4):\n"
    "  segment,length_mm,thickness_mm,width_mm,wall_height_mm,area_mm2,mass_kg,\n"
    "  inertia_kg_mm2,I_area_mm4,k_joint_Nmm_per_rad,damping_Nmms_per_rad\n"
    "k_joint of segment i is the spring at its proximal joint; segment 1's is\n"
    "the base spring (pillar: the zero-slope rule 2n/(n-1) k; scale: --k-base).\n"
    "\n"
    "  --body B                scale or pillar\n"
    "  --segments N            scale: even, default 8; pillar: >= 2, default 8\n"
    "  --k-base-Nmm-per-rad K  scale base spring (N*mm/rad), default 4\n";

int cmd_describe(int argc, char **argv) {
  Args a = {argc, argv, 2, "describe"};
  const char *body = NULL, *v;
  int segments = 8, bad = 0;
  double kbase = 4.0;
  while (a.i < argc) {
    if (arg_flag(&a, "--help") || arg_flag(&a, "-h")) {
      fputs(help, stdout);
      return EXIT_OK;
    } else if (arg_take(&a, "--body", &v, &bad)) {
      body = v;
    } else if (arg_take(&a, "--segments", &v, &bad)) {
      if (!bad && !parse_int(v, &segments)) {
        fprintf(stderr, "squama describe: --segments: '%s' is not a whole number\n", v);
        return EXIT_INPUT;
      }
    } else if (arg_take(&a, "--k-base-Nmm-per-rad", &v, &bad)) {
      if (!bad && !parse_double(v, &kbase)) {
        fprintf(stderr, "squama describe: --k-base-Nmm-per-rad: '%s' is not a number\n", v);
        return EXIT_INPUT;
      }
    } else {
      fprintf(stderr, "squama describe: unknown option '%s'\n%s", argv[a.i], help);
      return EXIT_INPUT;
    }
    if (bad) return EXIT_INPUT;
  }
  if (!body) {
    fprintf(stderr, "squama describe: --body is required (scale or pillar)\n");
    return EXIT_INPUT;
  }
  sqBodyDef def;
  char err[512] = "";
  sqStatus st;
  if (strcmp(body, "scale") == 0) {
    st = sq_scale_def(&def, segments, 0.0, kbase, err, sizeof err);
  } else if (strcmp(body, "pillar") == 0) {
    st = sq_pillar_def(&def, segments, 0.0, err, sizeof err);
  } else {
    fprintf(stderr, "squama describe: --body: '%s' is not scale or pillar\n", body);
    return EXIT_INPUT;
  }
  sqModel *m = NULL;
  if (st == SQ_OK) {
    sqWorldDef w = sq_default_world_def();
    w.body_count = 1;
    w.bodies = &def;
    st = sq_model_build(&w, &m, err, sizeof err);
  }
  if (st != SQ_OK) {
    fprintf(stderr, "squama describe: %s\n", err);
    return cli_exit_for(st);
  }
  printf("segment,length_mm,thickness_mm,width_mm,wall_height_mm,area_mm2,mass_kg,"
         "inertia_kg_mm2,I_area_mm4,k_joint_Nmm_per_rad,damping_Nmms_per_rad\n");
  for (int j = 1; j <= sq_model_segment_count(m, 0); j++) {
    sqSegmentProps p;
    sq_model_segment(m, 0, j, &p);
    printf("%d,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", j, p.length_mm,
           p.thickness_mm, p.width_mm, p.wall_height_mm, p.area_mm2, p.mass_kg, p.inertia_kg_mm2,
           p.I_area_mm4, p.k_joint_Nmm_per_rad, p.damping_Nmms_per_rad);
  }
  sq_model_free(m);
  return EXIT_OK;
}
