/* render_int.h — librender's private interfaces: options, hider, filter, display. */
#ifndef GOBO_RENDER_INT_H
#define GOBO_RENDER_INT_H

#include "render.h"
#include "ndspy.h"

#include <pthread.h>
#include <stdint.h>

#define RENDER_INFINITY 1e38f
#define RENDER_EPSILON 1e-10f
#define RENDER_PI 3.14159265358979323846

/* ---- messages (options.c) ---- */
void render_msg(const render_options *opt, int severity, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
char *render_strdup(const char *s);

/* ---- matrices (camera.c) ---- */
void render_mat_identity(double m[4][4]);
void render_mat_mul(double out[4][4], const double a[4][4], const double b[4][4]);
void render_mat_from_float(double out[4][4], const float m[4][4]);
/* p' = p m, homogeneous: returns w */
double render_mat_xform(const double m[4][4], const double p[3], double out[3]);

/* ---- random numbers (hider.c) ---- */
/* A 64-bit hash of (a, b, c): the seed of one pixel's stream. */
uint64_t render_hash3(uint64_t a, uint64_t b, uint64_t c);
/* Next value in [0, 1) of the stream at *state (splitmix64). */
float render_rand(uint64_t *state);

/* ---- quantize (filter.c) ---- */
/* One value through a quantizer with dither value r in [-1, 1]. */
float render_quantize_value(const render_quantize *q, float v, float r);
/* Exposure: (v gain)^(1/gamma). */
float render_exposure(float v, float gain, float gamma);

/* ---- displays (display.c) ---- */
typedef struct render_dm render_dm; /* the display manager of a frame */

/* Channels of the frame's pixel rows (render_frame_pixels order). */
enum { RENDER_CH_R, RENDER_CH_G, RENDER_CH_B, RENDER_CH_A, RENDER_CH_Z, RENDER_CH_AOV };

/* Opens every display of the options for the crop window of cam; returns NULL and reports
   when the primary display cannot be opened. nch = channels per pixel row. */
render_dm *render_dm_open(const render_options *opt, const render_camera *cam, int nch,
                          int *err);
/* Delivers a bucket of filtered pixels (nch floats per pixel, rows of w pixels), at
   crop-relative pixel x0, y0. Thread-safe. */
int render_dm_bucket(render_dm *dm, int x0, int y0, int w, int h, const float *px);
/* Flushes and closes every display. */
int render_dm_close(render_dm *dm);

#endif
