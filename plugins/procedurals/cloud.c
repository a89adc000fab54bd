/* cloud.c — an example DynamicLoad procedural: a cloud of Points that splits itself.
 *
 *   Procedural "DynamicLoad" ["cloud" "n radius seed"] [bound]
 *
 * ConvertParameters reads the string; Subdivide either emits the n points (spread in a
 * ball of the given radius at the origin) or, when they are many and cover a large part
 * of the image, hands the renderer eight smaller procedurals, one per octant, which it
 * subdivides only if their bounds are seen.  Free releases the data.
 */
#include <ri.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct cloud {
  int n;                 /* points */
  float radius;          /* of the ball */
  unsigned seed;
  float box[6];          /* this part's box (the whole ball's when not split) */
} cloud;

#if defined(__GNUC__)
#define EXPORT __attribute__((visibility("default")))
#else
#define EXPORT
#endif

EXPORT RtPointer ConvertParameters(RtString paramstr);
EXPORT RtVoid Subdivide(RtPointer blind, RtFloat detail);
EXPORT RtVoid Free(RtPointer blind);

static double next(unsigned *state)
{
  *state = *state * 1664525u + 1013904223u;
  return (*state >> 8) / 16777216.0;
}

RtPointer ConvertParameters(RtString paramstr)
{
  cloud *c = calloc(1, sizeof *c);
  if (!c) return NULL;
  c->n = 100, c->radius = 1, c->seed = 7;
  if (paramstr) sscanf(paramstr, "%d %f %u", &c->n, &c->radius, &c->seed);
  if (c->n < 0) c->n = 0;
  for (int k = 0; k < 3; k++) c->box[2 * k] = -c->radius, c->box[2 * k + 1] = c->radius;
  return c;
}

RtVoid Free(RtPointer blind) { free(blind); }

RtVoid Subdivide(RtPointer blind, RtFloat detail)
{
  const cloud *c = blind;
  if (!c) return;
  if (c->n > 64 && detail > 64) { /* split into octants */
    for (int o = 0; o < 8; o++) {
      cloud *part = malloc(sizeof *part);
      if (!part) return;
      *part = *c;
      part->n = c->n / 8 + (o < c->n % 8);
      part->seed = c->seed * 8 + (unsigned)o + 1;
      for (int k = 0; k < 3; k++) {
        float mid = (c->box[2 * k] + c->box[2 * k + 1]) / 2;
        if (o >> k & 1) part->box[2 * k] = mid;
        else part->box[2 * k + 1] = mid;
      }
      RiProcedural(part, part->box, Subdivide, Free);
    }
    return;
  }
  RtPoint *P = malloc(sizeof *P * (size_t)(c->n ? c->n : 1));
  if (!P) return;
  unsigned s = c->seed;
  int n = 0;
  while (n < c->n) { /* uniform in the part of the ball inside this part's box */
    float p[3];
    for (int k = 0; k < 3; k++)
      p[k] = (float)(c->box[2 * k] + next(&s) * (c->box[2 * k + 1] - c->box[2 * k]));
    if (p[0] * p[0] + p[1] * p[1] + p[2] * p[2] > c->radius * c->radius) continue;
    P[n][0] = p[0], P[n][1] = p[1], P[n][2] = p[2];
    n++;
  }
  RtFloat width = c->radius * 0.02f;
  if (n > 0) RiPoints(n, "P", P, "constantwidth", &width, RI_NULL);
  free(P);
}
