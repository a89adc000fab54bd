/* geom_poly.c — Polygon GeneralPolygon PointsPolygons PointsGeneralPolygons as pieces for the pipeline (geom.h). */
#include "geom.h"

const render_geom_entry render_geom_polys[] = {
  {GOBO_REQ_COUNT, NULL},
};
