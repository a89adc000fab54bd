/* grass.c — an example RunProgram helper: blades of grass as cubic Curves.
 *
 *   Procedural "RunProgram" ["gobo_grass" "n seed size"] [bound]
 *
 * The renderer starts the program once and writes one request per line on its standard
 * input, "detail datablock" (the raster area of the bound, then the string given in the
 * RIB); the program answers each with RIB on its standard output ended by the byte 0377,
 * and ends when its input does.  The blades stand in the square [-size, size]^2 of the
 * xz plane, growing along +y; fewer blades are drawn when the detail is small.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* A small deterministic generator, so every run draws the same field. */
static double next(unsigned *state)
{
  *state = *state * 1664525u + 1013904223u;
  return (*state >> 8) / 16777216.0;
}

int main(void)
{
  char line[4096];
  while (fgets(line, sizeof line, stdin)) {
    double detail = 0, size = 1;
    int n = 0;
    unsigned seed = 1;
    if (sscanf(line, "%lf %d %u %lf", &detail, &n, &seed, &size) < 2 || n < 0) n = 0;
    if (detail < 100 && n > 16) n = 16; /* a few pixels: a few blades are enough */
    if (n > 0) {
      printf("AttributeBegin\nBasis \"bezier\" 3 \"bezier\" 3\n");
      printf("Curves \"cubic\" [");
      for (int i = 0; i < n; i++) printf(" 4");
      printf(" ] \"nonperiodic\" \"P\" [");
      for (int i = 0; i < n; i++) {
        double x = (2 * next(&seed) - 1) * size, z = (2 * next(&seed) - 1) * size;
        double h = size * (0.3 + 0.3 * next(&seed)), lean = (next(&seed) - 0.5) * h;
        for (int k = 0; k < 4; k++) {
          double t = k / 3.0;
          printf(" %g %g %g", x + lean * t * t, h * t, z);
        }
      }
      printf(" ] \"constantwidth\" [%g]\nAttributeEnd\n", size * 0.02);
    }
    putchar(0377);
    fflush(stdout);
  }
  return 0;
}
