/* ngrid-bench stress: numerical stability and bad input, one row per
 * scenario, integrator and dimension, each judged pass or fail against the
 * criteria of the stability issue (see the --help text, which states them).
 * The scenario table is the one place that names them; their runs are in
 * bench_stress_physics.c and bench_stress_input.c. */
#include "bench_stress.h"

#include "tool_names.h"

#include <stdio.h>
#include <string.h>

static const char stress_columns[] =
    "scenario,integrator,dims,particles,steps,time_step,result,nonfinite,escaped,max_penetration,"
    "energy_drift,detail,method,radius_cells,sort,passes";

/* long_run's margin above the converged run's peak penetration for the
 * explicit integrators (R): see data/bench/NOTES.md, "Fair long-run
 * criteria", for why this much. */
#define LONG_RUN_MARGIN 0.25
#define LONG_RUN_MARGIN_TEXT "0.25"

/* The criteria are the stability issue's; the set-up's integrator and time
 * step are the run's (0.5, the library's default, but for dt_sweep's). */
static const struct stress_scenario scenarios[] = {
    {.name = "long_run",
     .scene = NGRID_SCENE_PAPER,
     .steps = STRESS_STEPS_LONG,
     .runs = 1,
     .per_integrator = 1,
     .criteria = {.energy_rise = 0.01},
     .position_max_penetration = 0.1,
     .converged_margin = LONG_RUN_MARGIN,
     .run = stress_long_run,
     .help =
         "paper scene, --long-steps steps: penetration below the converged\n"
         "                    run's peak + " LONG_RUN_MARGIN_TEXT
         " R (the same scene and physics at dt/8 over the\n"
         "                    first 4,000 steps' time, sampled at the same instants; position:\n"
         "                    < 0.1 R) and total energy <= E_0 + 1% of |E_0| at every sample"},
    {.name = "dt_sweep",
     .scene = NGRID_SCENE_PAPER,
     .steps = STRESS_STEPS_SWEEP,
     .runs = 11, /* ~8 dts, then 3 bisections */
     .per_integrator = 1,
     .criteria = {.max_penetration = 1.0, .stop_on_fail = 1},
     .run = stress_dt_sweep,
     .help = "paper scene, dt = 0.125 * sqrt(2)^k up to 4, ascending, until\n"
             "                    the first unstable one, then 3 geometric bisections between the\n"
             "                    last stable and the first unstable dt (to ~4%); stable:\n"
             "                    --sweep-steps steps, penetration < 1 R; time_step = the largest\n"
             "                    stable dt; pass when that is >= 0.5, the default (position: and\n"
             "                    >= 2x euler's); detail lists the series"},
    {.name = "coincident",
     .scene = NGRID_SCENE_PAPER,
     .steps = 1000,
     .runs = 1,
     .limit = 1024u,
     .per_integrator = 1,
     .setup = {.no_gravity = 1, .coincident = 1},
     .run = stress_coincident,
     .help = "1,024 particles at the box centre, gravity off (so that it judges\n"
             "                    the separation, not a pile's weight), 1,000 steps: separated\n"
             "                    (penetration < 1 R) at some sample within them"},
    {.name = "compression",
     .scene = NGRID_SCENE_PAPER,
     .steps = 2000,
     .runs = 1,
     .per_integrator = 1,
     .setup = {.fill_final_box = 1},
     .run = stress_compression,
     .help = "paper scene with R set so its lattice just fills the final box;\n"
             "                    the box closes linearly to half its width over 2,000 steps"},
    {.name = "injection",
     .scene = NGRID_SCENE_RANDOM,
     .steps = 1000,
     .runs = 1,
     .per_integrator = 1,
     .setup = {.injection = 5.0},
     .position_max_penetration = 0.25,
     .run = stress_injection,
     .help = "random scene at 5 x 2R/dt, even ids toward their nearest wall,\n"
             "                    odd ids toward the centre, 1,000 steps (position: penetration\n"
             "                    < 0.25 R)"},
    {.name = "dam_incremental",
     .scene = NGRID_SCENE_DAM,
     .method = NGRID_METHOD_NEIGHBORHOOD_GRID,
     .steps = 1000,
     .runs = 2, /* the full sort's, the incremental's */
     .per_integrator = 1,
     .criteria = {.recall_tolerance = 0.005},
     .position_max_penetration = 0.25,
     .setup = {.gravity_as_3d = 1},
     .run = stress_dam,
     .help = "the dam on ng with the incremental sort beside the full sort,\n"
             "                    1,000 steps, gravity the 3D default's in radii (2D: -0.0003 /\n"
             "                    8, so the column falls as in 3D): recall within 0.005 of the\n"
             "                    full sort's at every sample; when it falls behind, detail says\n"
             "                    how many passes (doubling, up to 16) keep up (position:\n"
             "                    penetration < 0.25 R)"},
    {.name = "nan_state",
     .scene = NGRID_SCENE_PAPER,
     .steps = 10 /* before the bad writes, and after */,
     .runs = 2,
     .run = stress_nan_state,
     .help = "NaN/+Inf in pos, -Inf/NaN in vel: each write_state rejected with\n"
             "                    INVALID_ARG, read_state bitwise unchanged, and 10 steps later\n"
             "                    equal to a sim that got no bad write"},
    {.name = "param_bounds",
     .scene = NGRID_SCENE_PAPER,
     .steps = 1,
     .runs = 1,
     .run = stress_param_bounds,
     .help =
         "every parameter just outside ngrid_param_bounds (integers lo-1,\n"
         "                    hi+1; floats the next double outside, NaN, +-Inf), the wrong kind,\n"
         "                    unknown parameters, a box no wider than 2R: each INVALID_ARG with\n"
         "                    the value unchanged"},
};

#define SCENARIO_COUNT (int)(sizeof(scenarios) / sizeof(scenarios[0]))

/* The scenario names as "a, b, c or d" (the usage error's). */
static const char *scenario_list(void) {
    static char list[256];
    size_t used = 0;
    int k;
    for (k = 0; k < SCENARIO_COUNT && used < sizeof(list); k++)
        used += (size_t)snprintf(list + used, sizeof(list) - used, "%s%s",
                                 k == 0                    ? ""
                                 : k == SCENARIO_COUNT - 1 ? " or "
                                                           : ", ",
                                 scenarios[k].name);
    return list;
}

/* The scenarios asked for, one bit each; -1 after a usage error. */
static int parse_scenarios(const char *text) {
    int mask = 0, k;
    const char *p = text;
    if (!text) return (1 << SCENARIO_COUNT) - 1;
    for (;;) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        for (k = 0; k < SCENARIO_COUNT; k++)
            if (strlen(scenarios[k].name) == len && strncmp(scenarios[k].name, p, len) == 0) break;
        if (k == SCENARIO_COUNT) {
            bench_usage_error("unknown scenario '%.*s' in --scenarios: expected %s", (int)len, p,
                              scenario_list());
            return -1;
        }
        mask |= 1 << k;
        if (!comma) return mask;
        p = comma + 1;
    }
}

int bench_stress_main(const bench_options *opt) {
    /* Per integrator: each of the tools' (euler, symplectic, verlet, position), or --integrator's.
     */
    const int integrators = (int)tool_integrators.count;
    struct stress st;
    struct stress_run run;
    int mask, dims_list[2], dims_count = 0, sc, d, i, code;
    int rows = 0;

    if (opt->method_given && opt->method_count != 1)
        return bench_usage_error("stress runs one method: --method ng, ug or brute");
    mask = parse_scenarios(opt->scenarios);
    if (mask < 0) return 2;
    memset(&st, 0, sizeof(st));
    st.opt = opt;
    st.method = opt->method_given ? opt->methods[0] : NGRID_METHOD_UNIFORM_GRID;
    if (opt->dims_given) {
        dims_list[dims_count++] = opt->dims;
    } else {
        dims_list[dims_count++] = 2;
        dims_list[dims_count++] = 3;
    }
    for (sc = 0; sc < SCENARIO_COUNT; sc++)
        if (mask & (1 << sc))
            rows += dims_count *
                    (scenarios[sc].per_integrator && !opt->integrator_given ? integrators : 1);
    if (bench_session_open(&st.s, opt) != 0) return 1;
    bench_progress_begin(&st.s.progress, opt->quiet, rows, (double)rows * opt->particles);
    bench_csv_header(&st.s.csv, stress_columns);
    for (sc = 0; sc < SCENARIO_COUNT; sc++) {
        const struct stress_scenario *scenario = &scenarios[sc];
        if (!(mask & (1 << sc))) continue;
        for (d = 0; d < dims_count; d++) {
            for (i = 0; i < integrators; i++) {
                const int integ = !scenario->per_integrator ? 0
                                  : opt->integrator_given   ? opt->integrator
                                                            : tool_integrators.entries[i].value;
                if ((!scenario->per_integrator || opt->integrator_given) && i > 0) break;
                stress_begin(&st, scenario, integ, dims_list[d], &run);
                scenario->run(&st, &run);
            }
        }
    }
    if (st.rows_failed > 0)
        bench_progress_note(&st.s.progress, "%d row%s failed", st.rows_failed,
                            st.rows_failed == 1 ? "" : "s");
    code = bench_session_close(&st.s);
    return st.rows_failed > 0 ? 1 : code;
}

/* Its section of --help. */
void bench_stress_help(void) {
    int k;
    printf("stress options:\n"
           "  --particles N       particle count (default %u; coincident uses at most 1024)\n"
           "  --method M          ng|ug|brute for the physics scenarios (default ug: exact, so\n"
           "                      that a failure is the integrator's, not a missed contact's);\n"
           "                      dam_incremental always runs ng\n"
           "  --radius R, --sort S, --passes K   the neighborhood grid's, as for sweep\n"
           "                      (dam_incremental's incremental sort uses --passes)\n"
           "  --long-steps N      long_run steps (default %d, as the stability issue asks)\n"
           "  --sweep-steps N     steps per dt_sweep trial (default %d)\n"
           "  --sample-every N    steps between samples of the metrics (default %d: every\n"
           "                      criterion at every step; a larger N runs faster but can\n"
           "                      miss a peak between samples)\n"
           "  --scenarios A,B     run only these scenarios (default all)\n"
           "  Columns: scenario,integrator,dims,particles,steps,time_step,result,nonfinite,\n"
           "  escaped,max_penetration,energy_drift,detail, then method,radius_cells,sort,passes.\n"
           "  nonfinite, escaped (particles outside the box) and max_penetration (R) are the\n"
           "  largest sampled, energy_drift = (E_end - E_0) / |E_0| (total energy, unit masses).\n"
           "  Metrics are sampled at step 0, every --sample-every steps and at the end; every\n"
           "  row requires 0 non-finite and 0 escaped at every sample; penetration is judged,\n"
           "  and max_penetration taken, from step 1 on (step 0's overlap is the scene's).\n"
           "  Physics: EULER takes the library's impulse-form defaults (spring 0.5, damping\n"
           "  0.02, shear 0.1 at dt 0.5); SYMPLECTIC, VERLET and POSITION the same physics in\n"
           "  physical units, those values / 0.5 (spring 1, damping 0.04, shear 0.2; the\n"
           "  header's mapping). dt_sweep keeps that physics at every dt: the physical\n"
           "  integrators keep their values and EULER gets them times dt, so all of them\n"
           "  integrate the same system.\n"
           "  Scenarios (rows per dims, and per integrator except the last two):\n",
           BENCH_DEFAULT_STRESS_PARTICLES, BENCH_DEFAULT_LONG_STEPS, BENCH_DEFAULT_SWEEP_STEPS,
           BENCH_DEFAULT_STRESS_SAMPLE_EVERY);
    for (k = 0; k < SCENARIO_COUNT; k++)
        printf("    %-15s %s\n", scenarios[k].name, scenarios[k].help);
    fputs("\n", stdout);
}

void bench_stress_defaults(bench_options *opt) {
    opt->particles = BENCH_DEFAULT_STRESS_PARTICLES;
    opt->sample_every = BENCH_DEFAULT_STRESS_SAMPLE_EVERY;
}
