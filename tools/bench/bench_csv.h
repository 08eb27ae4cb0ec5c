/* ngrid-bench: a small CSV writer (C locale numbers, quoted free text). */
#ifndef NGRID_BENCH_CSV_H
#define NGRID_BENCH_CSV_H

#include <stdint.h>
#include <stdio.h>

typedef struct bench_csv {
    FILE *file;
    int owned;  /* 1 when opened here (closed by bench_csv_close) */
    int fields; /* fields written on the current row */
    const char *path;
} bench_csv;

/* Opens path for writing ("-" is stdout). Returns 0, or -1 with errno set. */
int bench_csv_open(bench_csv *w, const char *path);

/* Flushes and closes; returns 0, or -1 if anything failed to be written. */
int bench_csv_close(bench_csv *w);

/* A header line, written as given (the columns are a contract: append-only). */
void bench_csv_header(bench_csv *w, const char *columns);

/* One field each; the separator is added as needed. */
void bench_csv_token(bench_csv *w, const char *token); /* a word without , or " */
void bench_csv_text(bench_csv *w, const char *text);   /* free text, always quoted */
void bench_csv_int(bench_csv *w, int64_t value);
void bench_csv_real(bench_csv *w, double value, int digits); /* %.<digits>g, digits >= 6 */
void bench_csv_empty(bench_csv *w);                          /* a value that is unavailable */

/* Ends the row and flushes it, so a killed run keeps the finished rows. */
void bench_csv_end_row(bench_csv *w);

#endif /* NGRID_BENCH_CSV_H */
