/* ngrid-bench: the CSV writer. Numbers go through printf, which prints in the
 * C locale because main pins LC_NUMERIC to "C". */
#include "bench_csv.h"

#include <string.h>

int bench_csv_open(bench_csv *w, const char *path) {
    w->fields = 0;
    w->path = path;
    if (strcmp(path, "-") == 0) {
        w->file = stdout;
        w->owned = 0;
        return 0;
    }
    w->file = fopen(path, "w");
    w->owned = 1;
    return w->file ? 0 : -1;
}

int bench_csv_close(bench_csv *w) {
    int failed;
    if (!w->file) return 0;
    failed = fflush(w->file) != 0 || ferror(w->file);
    if (w->owned && fclose(w->file) != 0) failed = 1;
    w->file = NULL;
    return failed ? -1 : 0;
}

void bench_csv_header(bench_csv *w, const char *columns) {
    fputs(columns, w->file);
    w->fields = 1;
    bench_csv_end_row(w);
}

static void separate(bench_csv *w) {
    if (w->fields++ > 0) fputc(',', w->file);
}

void bench_csv_token(bench_csv *w, const char *token) {
    separate(w);
    fputs(token, w->file);
}

void bench_csv_text(bench_csv *w, const char *text) {
    const char *p;
    separate(w);
    fputc('"', w->file);
    for (p = text; *p; p++) {
        if (*p == '"') fputc('"', w->file);
        fputc(*p == '\n' || *p == '\r' ? ' ' : *p, w->file);
    }
    fputc('"', w->file);
}

void bench_csv_int(bench_csv *w, int64_t value) {
    separate(w);
    fprintf(w->file, "%lld", (long long)value);
}

void bench_csv_real(bench_csv *w, double value, int digits) {
    separate(w);
    fprintf(w->file, "%.*g", digits < 6 ? 6 : digits, value);
}

void bench_csv_empty(bench_csv *w) { separate(w); }

void bench_csv_end_row(bench_csv *w) {
    fputc('\n', w->file);
    fflush(w->file);
    w->fields = 0;
}
