/* bench_preview.c — slpreview's re-shade time: one frame through librender
 * (libri's "render" backend, grid sink, nothing sampled) for the default
 * sphere at 256x256 and 512x512, at shading rate 1 (a full re-shade, what
 * follows a slider's release) and 16 (the coarse frame shown while it is
 * held), for plastic and an 8-octave turbulence shader.
 *
 * Prints ms per re-shade (best and mean of N runs, wall clock: dicing and
 * shading in librender, the copy into the mesh), the CPU ms of the best run
 * over every thread (what a loaded machine does not inflate), and the shaded
 * points.
 * --small: one 64x64 run of each.  --threads N: the renderer's threads
 * (0, the default: one per core). */
#include "pv_int.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static int run(const char *label, const char *path, int size, float rate, int runs, int threads)
{
    pv_app app;
    char err[2048];
    pv_app_init(&app);
    app.threads = threads;
    app.shader = pv_shader_load(path, err, sizeof err);
    if (!app.shader) {
        printf("%-24s %4d  %5g  skipped: %s\n", label, size, rate, err);
        pv_app_finish(&app);
        return 0;
    }
    pv_camera_init(&app.cam, size, size);
    double best = 1e30, sum = 0, cpu_best = 0;
    for (int i = 0; i < runs; i++) {
        clock_t c0 = clock();
        if (pv_app_shade(&app, rate) < 0) {
            printf("%-24s %4d  %5g  error: %s\n", label, size, rate, app.error);
            pv_app_finish(&app);
            return 1;
        }
        double cpu = (double)(clock() - c0) * 1000.0 / CLOCKS_PER_SEC;
        sum += app.shade_ms;
        if (app.shade_ms < best) {
            best = app.shade_ms;
            cpu_best = cpu;
        }
    }
    printf("%-24s %4d  %5g  %8ld  %9.2f  %9.2f  %9.2f\n", label, size, rate, app.mesh.points,
           best, sum / runs, cpu_best);
    pv_app_finish(&app);
    return 0;
}

int main(int argc, char **argv)
{
    int small = 0, threads = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--small") == 0)
            small = 1;
        else if (strcmp(argv[i], "--threads") == 0 && i + 1 < argc)
            threads = atoi(argv[++i]);
    }
    int sizes[2] = {256, 512}, nsizes = small ? 1 : 2, runs = small ? 1 : 5;
    if (small)
        sizes[0] = 64;
    const char *root = getenv("GOBO_SOURCE_ROOT");
    char plastic[2048], turb[2048];
    snprintf(plastic, sizeof plastic, "%s/shaders/plastic.sl", root ? root : ".");
    snprintf(turb, sizeof turb, "%s/tests/preview/turb8.sl", root ? root : ".");
    printf("slpreview re-shade through librender, threads %d (0: one per core)\n", threads);
    printf("shader                   size   rate    points    best ms    mean ms     cpu ms\n");
    int rc = 0;
    for (int s = 0; s < nsizes; s++)
        for (int r = 0; r < 2; r++) {
            float rate = r ? 16 : 1;
            rc |= run("plastic", plastic, sizes[s], rate, runs, threads);
            rc |= run("turbulence 8 octaves", turb, sizes[s], rate, runs, threads);
        }
    return rc;
}
