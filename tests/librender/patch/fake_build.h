/* fake_build.h — a test-only stand-in for the pipeline side of geom.h: it records the
 * pieces a geometry builder submits, so the builders can be tested without the renderer.
 * Requests reach the builders through libri (a backend named "patchtest"), so the counting
 * and checking of libri's front end are the real ones. */
#ifndef FAKE_BUILD_H
#define FAKE_BUILD_H

#include "geom_patch.h"

typedef struct fake_state {
  int npieces, cap;
  render_patch *pieces;   /* copies, each holding a reference to its geom */
  int nmsg, nerrors;      /* render_build_msg calls; of severity RIE_ERROR or worse */
  char msg[512];          /* the last one */
  int nri;                /* RiErrorHandler calls (libri's front end) */
  char rimsg[512];
  int built, failed;      /* builder calls, and how many returned an error */
  const render_camera *cam; /* what render_build_camera gives (NULL: none) */
} fake_state;

extern fake_state fake;

/* RiBegin("patchtest") + WorldBegin with a recording error handler. */
void fake_begin(void);
/* WorldEnd + RiEnd, dropping every piece. */
void fake_end(void);
/* Drops the recorded pieces and messages. */
void fake_reset(void);
/* Reads RIB text into the world. */
void fake_rib(const char *text);

/* Reads each of the n RIB texts alone: -1 when every one made no piece and an error (from
   libri or the builder), else the index of the first that did not. */
int fake_all_rejected(const char *const *ribs, int n);

/* P of piece i at (u, v) of its class square. */
void fake_eval(int i, float u, float v, float P[3]);

#endif
