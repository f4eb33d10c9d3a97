/* cmd_describe.c: `squama describe`: a body's derived segment table. */
#include "cli.h"

#include <string.h>

static const CliOption describe_opts[] = {
    {"body", "B", "scale or pillar", 0},
    {"segments", "N", "scale: even, default 8; pillar: >= 2, default 8", 0},
    {"k-base-Nmm-per-rad", "K", "the scale's base spring (N*mm/rad), default 4; not for the pillar", 0},
};

static const CliCommand describe_cmd = {
    "describe", "--body scale|pillar [--segments N] [--k-base-Nmm-per-rad K]",
    "Prints the body's derived segment table as CSV on stdout (paper 3.4):\n"
    "  segment,length_mm,thickness_mm,width_mm,wall_height_mm,area_mm2,mass_kg,\n"
    "  inertia_kg_mm2,I_area_mm4,k_joint_Nmm_per_rad,damping_Nmms_per_rad\n"
    "k_joint of segment i is the spring at its proximal joint; segment 1's is\n"
    "the base spring (pillar: the zero-slope rule 2n/(n-1) k; scale: --k-base).\n",
    describe_opts, (int)(sizeof describe_opts / sizeof describe_opts[0]), 0};

int cmd_describe(int argc, char **argv) {
  CliArgs a;
  int rc = cli_parse(&describe_cmd, argc, argv, &a);
  if (rc != EXIT_OK || a.help) {
    cli_args_free(&a);
    return rc;
  }
  const char *body = cli_opt(&describe_cmd, &a, "body"), *v;
  const char *kb = cli_opt(&describe_cmd, &a, "k-base-Nmm-per-rad");
  int segments = 8;
  double kbase = 4.0;
  rc = EXIT_INPUT;
  if ((v = cli_opt(&describe_cmd, &a, "segments")) &&
      !cli_int(&describe_cmd, "segments", v, 2, SQ_MAX_SEGMENTS, &segments))
    goto end;
  if (kb && !cli_number(&describe_cmd, "k-base-Nmm-per-rad", kb, &kbase)) goto end;
  double klo, khi; /* the run key's range, as a run file would check it */
  if (kb && sq_run_key_range("scale.k_base_Nmm_per_rad", &klo, &khi) && !(kbase >= klo && kbase <= khi)) {
    cli_err("squama describe: --k-base-Nmm-per-rad: %g N*mm/rad is out of range: allowed %g to %g "
            "(scale.k_base_Nmm_per_rad)\n",
            kbase, klo, khi);
    goto end;
  }
  if (!body) {
    cli_err("squama describe: --body is required (scale or pillar)\n");
    goto end;
  }
  sqBodyDef def;
  sqSegmentDef seg[SQ_MAX_SEGMENTS];
  char err[512] = "";
  sqStatus st;
  if (strcmp(body, "scale") == 0) {
    st = sq_scale_def(&def, seg, segments, 0.0, kbase, err, sizeof err);
  } else if (strcmp(body, "pillar") == 0) {
    if (kb) {
      cli_err("squama describe: --k-base-Nmm-per-rad: the pillar's base spring follows the "
                      "zero-slope rule (paper 3.6); the option is the scale's\n");
      goto end;
    }
    st = sq_pillar_def(&def, seg, segments, 0.0, err, sizeof err);
  } else {
    cli_err("squama describe: --body: '%s' is not scale or pillar\n", body);
    goto end;
  }
  sqModel *m = NULL;
  if (st == SQ_OK) {
    sqWorldDef w = sq_default_world_def();
    w.body_count = 1;
    w.bodies = &def;
    st = sq_model_build(&w, &m, err, sizeof err);
  }
  if (st != SQ_OK) {
    cli_err("squama describe: %s\n", err);
    rc = cli_exit_for(st);
    goto end;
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
  rc = EXIT_OK;
end:
  cli_args_free(&a);
  return rc;
}
