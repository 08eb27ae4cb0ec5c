/* ngrid-bench devices: the devices as the library lists them (the public
 * API), with the type, compute units and global memory, which the API does
 * not expose: bench_cl.c reads them from OpenCL. */
#include "bench.h"

#include "bench_cl.h"

#include <stdio.h>
#include <string.h>

static const char devices_columns[] = "index,platform,device,type,compute_units,global_memory_mib";

int bench_devices_main(const bench_options *opt) {
    int n = ngrid_device_count(), i, failed = 0;
    bench_csv w;

    if (bench_csv_open(&w, opt->csv_path) != 0) {
        perror("ngrid-bench: cannot write the CSV");
        return 1;
    }
    bench_csv_header(&w, devices_columns);
    if (n <= 0) fputs("ngrid-bench: there are no OpenCL devices\n", stderr);
    for (i = 0; i < n; i++) {
        char name[512], type[64];
        const char *sep;
        unsigned compute_units;
        uint64_t global_memory;
        int details;
        if (ngrid_device_name(i, name, sizeof(name)) != NGRID_OK) {
            fprintf(stderr, "ngrid-bench: device %d has no name\n", i);
            failed = 1;
            continue;
        }
        details = bench_cl_device_details(i, type, sizeof(type), &compute_units, &global_memory);
        bench_csv_int(&w, i);
        /* "platform / device", split at the first separator. */
        sep = strstr(name, " / ");
        if (sep) {
            name[sep - name] = '\0';
            bench_csv_text(&w, name);
            bench_csv_text(&w, sep + 3);
        } else {
            bench_csv_text(&w, "");
            bench_csv_text(&w, name);
        }
        if (details == 0) {
            bench_csv_token(&w, type);
            bench_csv_int(&w, compute_units);
            bench_csv_int(&w, (int64_t)(global_memory / (1024u * 1024u)));
        } else {
            bench_csv_empty(&w);
            bench_csv_empty(&w);
            bench_csv_empty(&w);
        }
        bench_csv_end_row(&w);
    }
    if (bench_csv_close(&w) != 0) {
        fputs("ngrid-bench: writing the CSV failed\n", stderr);
        failed = 1;
    }
    return failed;
}
