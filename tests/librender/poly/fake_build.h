/* fake_build.h — a stand-in for the pipeline's side of geom.h, for geom-poly's tests.
 *
 * fake_begin() opens a libri context on a backend ("geomtest") whose geometry entries run
 * the builders of geom_poly.c / geom_curves.c / geom_proc.c with a recording render_build:
 * the front end validates and counts the calls as it does for the renderer, and the
 * pieces submitted are kept for the test to evaluate.  Deferred pieces (expand) are
 * expanded by fake_expand_all().
 */
#ifndef FAKE_BUILD_H
#define FAKE_BUILD_H

#include "geom.h"

struct render_build {
  render_camera cam;
  int npieces, cap;
  render_patch *pieces;
  int nerrors, nwarnings;
  const ri_call *c;       /* the request being built (messages name it, as pipeline.c's) */
  char msgs[8192];        /* every message, one per line */
};

extern render_build fake;

/* RiBegin on the recording backend, Format xres yres, perspective fov (or orthographic
   with fov <= 0), WorldBegin. */
void fake_begin(int xres, int yres, float fov);
/* WorldEnd, RiEnd, drops every piece. */
void fake_end(void);
/* Drops the recorded pieces and messages. */
void fake_reset(void);
/* Runs expand on every deferred piece (and on what they submit) until none is left;
   returns how many expanded. */
int fake_expand_all(void);
/* P of piece i at (u, v) (key 0). */
void fake_eval(int i, float u, float v, float P[3]);
/* Asserts that piece i's bound holds its eval at (steps+1)^2 parameters (eval's space:
   camera space for camera pieces, object space in tests without transforms). */
void fake_bound_holds(int i, int steps);
/* 1 when msgs holds text. */
int fake_said(const char *text);

#endif
