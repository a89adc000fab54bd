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
/* out = a^-1: 0, or -1 when a is singular (the one 4x4 inverse of librender). */
int render_mat_invert(const double a[4][4], double out[4][4]);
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


/* ---- pieces in buckets: how the pipeline (pipeline.c) drives the hider (hider.c) ----
 *
 * The pipeline files each piece of geometry with its raster bound (x0 x1 y0 y1 in pixels,
 * z0 z1 camera depth, blur and displacement included) in every bucket the bound touches.
 * Buckets are rendered in order by the worker threads; the first bucket that reaches a
 * piece (and finds it not hidden behind its opaque depth) asks the pipeline to process it:
 * split it (render_node_split: the parts are found by the other buckets through it) or
 * dice it (render_node_dice: the grid's camera-space P).  The first bucket in which the
 * diced grid is not hidden asks the pipeline to shade it (render_node_shaded).  Each
 * result is computed once and shared, so the image does not depend on which thread or
 * bucket got there first; a node is freed after the last bucket that can see it. */
typedef struct render_node render_node;

typedef struct render_pipe {
  void *user;
  void *(*thread_create)(void *user);          /* per worker; may return NULL */
  void (*thread_destroy)(void *user, void *t);
  /* Splits or dices piece (calls render_node_split or render_node_dice on n, or neither:
     nothing of it can be seen). */
  void (*process)(void *user, void *t, render_node *n, void *piece);
  /* Shades the diced piece: calls render_node_shaded (or not: the grid is dropped). */
  void (*shade)(void *user, void *t, render_node *n, void *piece);
  /* The piece is no longer needed (shaded, culled, or the frame is destroyed). */
  void (*release)(void *user, void *piece);
  /* NULL, or the Imager over a bucket's filtered, exposed pixels (w x h, nch floats each,
     top-left at raster pixel x0, y0), before they are stored and quantized. */
  void (*imager)(void *user, int x0, int y0, int w, int h, int nch, float *px);
} render_pipe;

/* Installs the pipeline of a frame (before any render_frame_add_piece). */
void render_frame_set_pipe(render_frame *f, const render_pipe *p);
/* Files a piece with raster bound b (see above); off-screen pieces are released at once.
   Called before render_frame_finish, from one thread. */
int render_frame_add_piece(render_frame *f, void *piece, const float b[6]);
/* Inside process: the parts of n, with their raster bounds (clipped to n's footprint). */
int render_node_split(render_node *n, int nparts, void *const *parts, const float (*b)[6]);
/* Inside process: n is diced into an nu x nv vertex grid, camera-space P (and P1 at
   shutter close, or NULL): the hider projects it and bounds it tightly. */
int render_node_dice(render_node *n, int nu, int nv, const float *P, const float *P1);
/* Inside shade: the shaded grid (its P/P1 are ignored: the diced ones are kept); also
   handed to the options' grid sink. */
int render_node_shaded(render_node *n, const render_grid *g);
/* Peak of the bytes held by nodes and grids, and the current figure. */
size_t render_frame_grid_bytes(const render_frame *f, size_t *peak);

#endif
