/* gobo_cgal.h — the CGAL triangulation adapter's C interface (a plug-in, loaded with dlopen).
 *
 * librender is built before plugins/, so it cannot link the adapter: it opens the module
 * (libgobo_cgal.so) at run time and looks up GOBO_CGAL_SYMBOL.  Without the module the
 * renderer falls back to its own ear clipping (librender/NOTES-geom-poly.md).
 */
#ifndef GOBO_CGAL_H
#define GOBO_CGAL_H

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__)
#define GOBO_CGAL_API __attribute__((visibility("default"))) /* the module hides the rest */
#else
#define GOBO_CGAL_API
#endif

#define GOBO_CGAL_SYMBOL "gobo_cgal_triangulate"
#define GOBO_CGAL_MODULE "libgobo_cgal.so"

enum {
  GOBO_CGAL_EBADARG = -1,   /* bad counts, NaN or infinite coordinates */
  GOBO_CGAL_ECROSS = -2,    /* two edges of the outline or its holes cross */
  GOBO_CGAL_ESPACE = -3,    /* more triangles than maxtri */
  GOBO_CGAL_EINTERNAL = -4  /* anything else CGAL threw (out of memory...) */
};

/* Triangulates a polygon with holes in the plane: nloops closed loops (the outline and
   its holes, any orientation), loop i made of loop_len[i] points, the loops' points one
   after the other in xy (2 doubles each, npts in all).  A constrained Delaunay
   triangulation with exact predicates; the faces inside (crossing an odd number of loop
   edges from outside: even-odd rule) are written as 3 indices into xy each, counter-
   clockwise, in tri (room for maxtri triangles; 2 npts is always enough).  Repeated points
   are merged (the first index is used).  Returns the number of triangles, or GOBO_CGAL_E*. */
GOBO_CGAL_API int gobo_cgal_triangulate(int npts, const double *xy, int nloops,
                                        const int *loop_len, int *tri, int maxtri);
typedef int (*gobo_cgal_triangulate_fn)(int npts, const double *xy, int nloops,
                                        const int *loop_len, int *tri, int maxtri);

#ifdef __cplusplus
}
#endif

#endif
