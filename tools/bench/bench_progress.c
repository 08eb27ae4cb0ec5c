/* ngrid-bench: the progress line. */
#define _POSIX_C_SOURCE 200809L
#include "bench_progress.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define REDRAW_INTERVAL_S 0.1

double bench_now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* "4.2s", "3m07s", "1h02m" */
static void format_duration(double s, char *buf, size_t cap) {
    if (s < 0) s = 0;
    if (s < 60)
        snprintf(buf, cap, "%.1fs", s);
    else if (s < 3600)
        snprintf(buf, cap, "%dm%02ds", (int)(s / 60), (int)s % 60);
    else
        snprintf(buf, cap, "%dh%02dm", (int)(s / 3600), ((int)s / 60) % 60);
}

/* "12.3s elapsed, ~40.0s left" from the work done so far, the current row
 * counted by the fraction of its steps done. */
static void format_times(const bench_progress *p, char *buf, size_t cap) {
    double elapsed = bench_now_s() - p->t_start;
    double done = p->work_done;
    char e[32], l[32];
    if (p->steps > 0 && p->rows_done < p->rows_total)
        done += p->row_work * (double)p->step / (double)p->steps;
    format_duration(elapsed, e, sizeof(e));
    if (done > 0 && p->work_total > done) {
        format_duration(elapsed * (p->work_total - done) / done, l, sizeof(l));
        snprintf(buf, cap, "%s elapsed, ~%s left", e, l);
    } else {
        snprintf(buf, cap, "%s elapsed", e);
    }
}

void bench_progress_clear(bench_progress *p) {
    if (p->drawn_len > 0) {
        fprintf(stderr, "\r%*s\r", p->drawn_len, "");
        fflush(stderr);
        p->drawn_len = 0;
    }
}

static void draw(bench_progress *p) {
    char times[80], line[256];
    int len;
    format_times(p, times, sizeof(times));
    if (p->steps > 0)
        len = snprintf(line, sizeof(line), "[%d/%d] %s  step %d/%d  %s", p->rows_done + 1,
                       p->rows_total, p->row, p->step, p->steps, times);
    else
        len = snprintf(line, sizeof(line), "[%d/%d] %s  %s", p->rows_done + 1, p->rows_total,
                       p->row, times);
    if (len < 0) return;
    if (len >= (int)sizeof(line)) len = (int)sizeof(line) - 1;
    /* Pad over the previous, possibly longer, line instead of relying on
     * terminal escapes. */
    fprintf(stderr, "\r%s%*s", line, p->drawn_len > len ? p->drawn_len - len : 0, "");
    fflush(stderr);
    p->drawn_len = len;
    p->t_drawn = bench_now_s();
}

void bench_progress_begin(bench_progress *p, int quiet, int rows_total, double work_total) {
    memset(p, 0, sizeof(*p));
    p->enabled = !quiet;
    p->live = !quiet && isatty(fileno(stderr));
    p->rows_total = rows_total;
    p->work_total = work_total;
    p->t_start = bench_now_s();
}

void bench_progress_row(bench_progress *p, const char *label, double work) {
    snprintf(p->row, sizeof(p->row), "%s", label);
    p->row_work = work;
    p->step = 0;
    p->steps = 0;
    if (p->live) draw(p);
}

void bench_progress_tick(bench_progress *p, int step, int steps) {
    p->step = step;
    p->steps = steps;
    if (p->live && bench_now_s() - p->t_drawn >= REDRAW_INTERVAL_S) draw(p);
}

void bench_progress_done(bench_progress *p, const char *result, int ran) {
    char times[80];
    p->rows_done++;
    if (ran)
        p->work_done += p->row_work;
    else
        p->work_total -= p->row_work;
    p->steps = 0;
    if (p->live) {
        bench_progress_clear(p);
    } else if (p->enabled) {
        format_times(p, times, sizeof(times));
        fprintf(stderr, "[%d/%d] %s: %s  (%s)\n", p->rows_done, p->rows_total, p->row, result,
                times);
        fflush(stderr);
    }
}

void bench_progress_note(bench_progress *p, const char *fmt, ...) {
    va_list ap;
    bench_progress_clear(p);
    fputs("ngrid-bench: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    fflush(stderr);
}

void bench_progress_end(bench_progress *p, int rows_written, const char *where) {
    char e[32];
    bench_progress_clear(p);
    if (p->enabled) {
        format_duration(bench_now_s() - p->t_start, e, sizeof(e));
        fprintf(stderr, "ngrid-bench: %d row%s written to %s in %s\n", rows_written,
                rows_written == 1 ? "" : "s", where, e);
    }
}
