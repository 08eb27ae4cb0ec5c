/* ngrid-bench: the session shared by the rows of one run. */
#include "bench_session.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Says which devices exist, for a --device that matched none. */
static void list_devices(void) {
    int i, n = ngrid_device_count();
    fputs("ngrid-bench: the devices are:\n", stderr);
    for (i = 0; i < n; i++) {
        char name[256];
        if (ngrid_device_name(i, name, sizeof(name)) != NGRID_OK)
            snprintf(name, sizeof(name), "(name unavailable)");
        fprintf(stderr, "  %d  %s\n", i, name);
    }
}

int bench_session_open(bench_session *s, const bench_options *opt) {
    int status;
    memset(s, 0, sizeof(*s));
    s->opt = opt;
    status = ngrid_context_create(opt->device, &s->ctx);
    if (status != NGRID_OK) {
        /* Without a handle there is no detailed message, only the status. */
        const char *msg = s->ctx ? ngrid_context_errmsg(s->ctx) : "";
        const char *env = getenv("NGRID_DEVICE");
        if (status == NGRID_ERR_NO_DEVICE && ngrid_device_count() > 0) {
            /* The list below says what the library's message would. */
            if (opt->device && opt->device[0])
                fprintf(stderr, "ngrid-bench: no OpenCL device matches --device '%s'\n",
                        opt->device);
            else if (env && env[0])
                fprintf(stderr, "ngrid-bench: no OpenCL device matches NGRID_DEVICE='%s'\n", env);
            else
                fprintf(stderr, "ngrid-bench: no usable default device%s%s\n", msg[0] ? ": " : "",
                        msg);
            list_devices();
        } else if (status == NGRID_ERR_NO_DEVICE) {
            fprintf(stderr, "ngrid-bench: there are no OpenCL devices%s%s\n", msg[0] ? ": " : "",
                    msg);
        } else {
            fprintf(stderr, "ngrid-bench: cannot create a context: %s%s%s\n",
                    ngrid_status_string(status), msg[0] ? ": " : "", msg);
        }
        ngrid_context_destroy(s->ctx);
        s->ctx = NULL;
        return 1;
    }
    /* Opened only once the device is known, so a bad --device leaves an
     * existing file alone. */
    if (bench_csv_open(&s->csv, opt->csv_path) != 0) {
        fprintf(stderr, "ngrid-bench: cannot write '%s': %s\n", opt->csv_path, strerror(errno));
        ngrid_context_destroy(s->ctx);
        s->ctx = NULL;
        return 1;
    }
    return 0;
}

int bench_session_close(bench_session *s) {
    /* Nothing produced is a failure too, even when every row was only
     * unsupported: a script must not take an empty table for a result. */
    int code = s->runs_failed > 0 || s->rows_written == 0 ? 1 : 0;
    const char *where = strcmp(s->opt->csv_path, "-") == 0 ? "stdout" : s->opt->csv_path;
    bench_progress_clear(&s->progress);
    if (s->runs_missing > 0)
        fprintf(stderr, "ngrid-bench: not produced (%d of %d): %s%s\n", s->runs_missing,
                s->progress.rows_total, s->missing, s->missing_truncated ? ", ..." : "");
    if (bench_csv_close(&s->csv) != 0) {
        fprintf(stderr, "ngrid-bench: writing '%s' failed\n", where);
        code = 1;
    }
    if (s->rows_written == 0 && s->runs_failed == 0)
        fputs("ngrid-bench: no row could be produced\n", stderr);
    bench_progress_end(&s->progress, s->rows_written, where);
    ngrid_context_destroy(s->ctx);
    s->ctx = NULL;
    return code;
}

/* FNV-1a: the keys are only compared, never stored. */
static unsigned long hash_text(const char *text) {
    unsigned long h = 2166136261ul;
    for (; *text; text++)
        h = ((h ^ (unsigned char)*text) * 16777619ul) & 0xfffffffful;
    return h;
}

int bench_session_note_once(bench_session *s, const char *key, const char *text) {
    unsigned long h = hash_text(key);
    int i;
    for (i = 0; i < s->note_count; i++)
        if (s->notes[i] == h) return 0;
    if (s->note_count < BENCH_MAX_NOTES) s->notes[s->note_count++] = h;
    bench_progress_note(&s->progress, "%s", text);
    return 1;
}

void bench_session_missing(bench_session *s, const char *label) {
    size_t used = strlen(s->missing);
    s->runs_missing++;
    if (used + strlen(label) + 3 > sizeof(s->missing)) {
        s->missing_truncated = 1;
        return;
    }
    if (used > 0) strcat(s->missing, ", ");
    strcat(s->missing, label);
}

const char *bench_session_errmsg(const bench_session *s, int status) {
    const char *msg = ngrid_context_errmsg(s->ctx);
    return msg && msg[0] ? msg : ngrid_status_string(status);
}
