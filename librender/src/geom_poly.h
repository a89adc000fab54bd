/* geom_poly.h — what geom-poly's files share (geom_poly.c, geom_curves.c, geom_proc.c):
 * a piece's defaults, and geom_poly.c's triangulation of one polygon (for its tests). */
#ifndef GOBO_GEOM_POLY_H
#define GOBO_GEOM_POLY_H

#include "geom.h"

#include <string.h>

/* A piece of cls over the class's whole square, RSL u v = the class's, number `index`,
   every storage-class item (face, corners) `item`: the caller changes what differs. */
static inline render_patch render_poly_piece(const render_patch_class *cls, render_geom *g,
                                             int index, int item)
{
  render_patch p;
  memset(&p, 0, sizeof p);
  p.cls = cls;
  p.geom = g;
  p.u1 = p.v1 = 1;
  p.gu[1] = p.gv[1] = 1;
  p.index = index;
  p.face = item;
  for (int k = 0; k < 4; k++) p.varying[k] = p.vertex[k] = p.facevarying[k] = item;
  return p;
}

/* How render_poly_cells may triangulate a polygon that is not convex. */
enum {
  RENDER_TRI_AUTO,    /* the CGAL module when it loads, else ear clipping */
  RENDER_TRI_EARCLIP  /* ear clipping of the outline (holes are ignored) */
};

/* Why render_poly_cells gave no cell, or used the fallback (bit set). */
#define RENDER_TRI_DEGENERATE 0x1u  /* zero area or fewer than 3 distinct points: dropped */
#define RENDER_TRI_NONFINITE 0x2u   /* NaN or infinite coordinates: dropped */
#define RENDER_TRI_HOLES_LOST 0x4u  /* ear clipping: the holes were not cut out */
#define RENDER_TRI_CROSSING 0x8u    /* edges cross: CGAL refused, ear clipping used */
#define RENDER_TRI_NOCGAL 0x10u     /* concave, and no CGAL module: ear clipping used */

/* A polygon of ncorners 3-float points P (its loops one after the other: loop l has
   loop_len[l] corners; loop 0 is the outline, the others holes) as bilinear cells: 4
   corner indices each, in the order of a piece's corners (0,0) (1,0) (0,1) (1,1); a
   triangle a b c is a b c c.  Convex outlines without holes become a fan of quads (the
   last cell a triangle when the count is odd); the others are triangulated.  Every cell
   winds like the outline.  cells has room for RENDER_POLY_CELLS(ncorners) cells; *flags
   gets RENDER_TRI_* bits.  Returns the number of cells, or -1 when out of memory. */
int render_poly_cells(int ncorners, const float *P, int nloops, const int *loop_len,
                      int mode, int *cells, unsigned *flags);
#define RENDER_POLY_CELLS(ncorners) (2 * (ncorners) + 2) /* never more cells than that */

/* 1 when the CGAL module is loaded (it is looked for once: $GOBO_CGAL_PLUGIN, then
   ../plugins/cgal/ beside the running program, then the loader's path). */
int render_poly_have_cgal(void);

#endif
