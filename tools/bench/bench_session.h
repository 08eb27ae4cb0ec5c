/* ngrid-bench: what one sweep or pareto run shares across its rows: the
 * context, the CSV target, the progress line, the messages already given and
 * the rows that could not be produced. */
#ifndef NGRID_BENCH_SESSION_H
#define NGRID_BENCH_SESSION_H

#include "bench_csv.h"
#include "bench_options.h"
#include "bench_progress.h"

#include <ngrid/ngrid.h>

#define BENCH_MAX_NOTES 64

typedef struct bench_session {
    const bench_options *opt;
    ngrid_context *ctx;
    bench_csv csv;
    bench_progress progress;
    int rows_written;
    int runs_failed;
    int runs_missing;   /* skipped or failed */
    char missing[1024]; /* their labels, for the closing summary */
    int missing_truncated;
    unsigned long notes[BENCH_MAX_NOTES]; /* hashes of the messages given once */
    int note_count;
} bench_session;

/* Creates the context on opt->device and opens the CSV target. On failure
 * says why on stderr (an unknown device lists the devices there are), cleans
 * up and returns the exit code (1); returns 0 on success. */
int bench_session_open(bench_session *s, const bench_options *opt);

/* Names the rows not produced, closes the CSV, destroys the context.
 * Returns the exit code: 0, or 1 after a failed run or a failed write. */
int bench_session_close(bench_session *s);

/* Prints "ngrid-bench: <text>" the first time this key is seen; later calls
 * with the same key print nothing. Returns 1 if it printed. */
int bench_session_note_once(bench_session *s, const char *key, const char *text);

/* Records a row that could not be produced, for the closing summary. */
void bench_session_missing(bench_session *s, const char *label);

/* The context's last message, or the status text when it left none. */
const char *bench_session_errmsg(const bench_session *s, int status);

#endif /* NGRID_BENCH_SESSION_H */
