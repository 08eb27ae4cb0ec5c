/* ngrid-bench: progress and messages on stderr.
 *
 * When stderr is a terminal, one live line is redrawn in place: rows done of
 * the total, the current row and step, time elapsed and an estimate of the
 * time left (rows are weighted by their expected work, so a sweep's large
 * counts are not estimated from its small ones). Otherwise one line per
 * finished row. -q silences both; messages (warnings, errors) always print. */
#ifndef NGRID_BENCH_PROGRESS_H
#define NGRID_BENCH_PROGRESS_H

typedef struct bench_progress {
    int enabled; /* not -q */
    int live;    /* stderr is a terminal: redraw one line */
    int rows_total, rows_done;
    double work_total, work_done, row_work;
    double t_start, t_drawn;
    char row[96]; /* the current row's label */
    int step, steps;
    int drawn_len; /* characters of the live line now on screen */
} bench_progress;

/* Monotonic wall time in seconds. */
double bench_now_s(void);

void bench_progress_begin(bench_progress *p, int quiet, int rows_total, double work_total);

/* A row starts; work is its weight in work_total. */
void bench_progress_row(bench_progress *p, const char *label, double work);

/* Within the current row: step of steps done. Redraws at most ~10 times a second. */
void bench_progress_tick(bench_progress *p, int step, int steps);

/* The current row finished; result is a short summary ("12.3 ms/step",
 * "skipped"). ran is 0 for a row that stopped before its steps: its work
 * leaves the estimate instead of counting as done in no time. */
void bench_progress_done(bench_progress *p, const char *result, int ran);

/* Clears the live line so that other output (a CSV row on a terminal) is not
 * mixed into it; the next tick or row redraws it. */
void bench_progress_clear(bench_progress *p);

/* A message line "ngrid-bench: ..." on stderr, printed even with -q. */
void bench_progress_note(bench_progress *p, const char *fmt, ...);

/* Clears the live line; unless quiet, prints how many rows were written where,
 * and how long it all took. */
void bench_progress_end(bench_progress *p, int rows_written, const char *where);

#endif /* NGRID_BENCH_PROGRESS_H */
