// gobo_cgal.cpp — constrained Delaunay triangulation of polygons with holes (gobo_cgal.h).
//
// The loops are inserted as constraints of one CGAL::Constrained_Delaunay_triangulation_2
// over the exact-predicates kernel, so orientation and in-circle tests are exact whatever
// the input.  Crossing edges are refused (the tag throws instead of constructing a new,
// inexact point that no input index could name), and the caller falls back.  Inside faces are found by flooding from the
// infinite face: each constrained edge crossed adds one to the depth; odd depth = inside.
#include "gobo_cgal.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <exception>
#include <vector>

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Triangulation_vertex_base_with_info_2<int, K> Vb;
typedef CGAL::Triangulation_face_base_with_info_2<int, K> Fi; // depth; -1: not reached
typedef CGAL::Constrained_triangulation_face_base_2<K, Fi> Fb;
typedef CGAL::Triangulation_data_structure_2<Vb, Fb> Tds;
typedef CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag> Cdt;

// Breadth-first over faces of equal depth; the far sides of constrained edges seed the
// next depth.
void mark_depths(Cdt &cdt)
{
  for (Cdt::All_faces_iterator f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f)
    f->info() = -1;
  std::vector<Cdt::Face_handle> next(1, cdt.infinite_face()), queue;
  for (int depth = 0; !next.empty(); depth++) {
    queue.swap(next);
    next.clear();
    while (!queue.empty()) {
      Cdt::Face_handle f = queue.back();
      queue.pop_back();
      if (f->info() != -1) continue;
      f->info() = depth;
      for (int e = 0; e < 3; e++) {
        Cdt::Face_handle g = f->neighbor(e);
        if (g->info() != -1) continue;
        if (cdt.is_constrained(Cdt::Edge(f, e))) next.push_back(g);
        else queue.push_back(g);
      }
    }
  }
}

} // namespace

extern "C" int gobo_cgal_triangulate(int npts, const double *xy, int nloops,
                                     const int *loop_len, int *tri, int maxtri)
{
  if (npts < 3 || nloops < 1 || !xy || !loop_len || !tri || maxtri < 0)
    return GOBO_CGAL_EBADARG;
  long sum = 0;
  for (int l = 0; l < nloops; l++) {
    if (loop_len[l] < 0) return GOBO_CGAL_EBADARG;
    sum += loop_len[l];
  }
  if (sum != npts) return GOBO_CGAL_EBADARG;
  for (int i = 0; i < 2 * npts; i++)
    if (!std::isfinite(xy[i])) return GOBO_CGAL_EBADARG;
  try {
    Cdt cdt;
    std::vector<Cdt::Vertex_handle> vh(npts);
    for (int i = 0; i < npts; i++) {
      Cdt::size_type before = cdt.number_of_vertices();
      vh[i] = cdt.insert(Cdt::Point(xy[2 * i], xy[2 * i + 1]));
      if (cdt.number_of_vertices() > before) vh[i]->info() = i;
    }
    int base = 0;
    for (int l = 0; l < nloops; l++) {
      int n = loop_len[l];
      for (int k = 0; k < n; k++) {
        Cdt::Vertex_handle a = vh[base + k], b = vh[base + (k + 1) % n];
        if (a != b) cdt.insert_constraint(a, b);
      }
      base += n;
    }
    mark_depths(cdt);
    int nt = 0;
    for (Cdt::Finite_faces_iterator f = cdt.finite_faces_begin(); f != cdt.finite_faces_end();
         ++f) {
      if (f->info() % 2 != 1) continue;
      if (nt >= maxtri) return GOBO_CGAL_ESPACE;
      for (int k = 0; k < 3; k++) {
        int v = f->vertex(k)->info();
        if (v < 0 || v >= npts) return GOBO_CGAL_EINTERNAL;
        tri[3 * nt + k] = v;
      }
      nt++;
    }
    return nt;
  } catch (const Cdt::Intersection_of_constraints_exception &) {
    return GOBO_CGAL_ECROSS;
  } catch (...) {
    return GOBO_CGAL_EINTERNAL;
  }
}
