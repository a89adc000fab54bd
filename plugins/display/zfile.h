/* zfile.h — depth maps: the Pixar zfile layout and the light-view matrices a shadow map
 * stores.  One definition for the zfile / shadow display drivers (which write maps) and
 * librender's texture.c (which reads them and makes shadow maps from them).
 *
 * zfile (native byte order; a reader seeing the magic byte-swapped swaps every field):
 *   uint32 magic 0x2f0867ab, int16 width, int16 height, float NP[16], float Nl[16],
 *   then width * height float depths (camera-space z, rows from the top).
 *
 * NP is world -> screen with the view's screen window mapped to [-1,1] x [-1,1] (the matrix
 * Prman stores as "worldtoscreen"); Nl is world -> camera ("worldtocamera").  Row vectors:
 * p' = p M.  A shadow lookup maps screen (x, y) to s = (x + 1) / 2, t = (1 - y) / 2.
 */
#ifndef GOBO_ZFILE_H
#define GOBO_ZFILE_H

#include "ndspy.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define GOBO_ZFILE_MAGIC 0x2f0867abu
#define GOBO_ZFILE_HEADER_BYTES (4 + 2 + 2 + 64 + 64) /* bytes before the depths */

/* The light view's matrices from a driver's parameters: Nl as given, NP from the display
   manager (world -> screen of the projection, the screen window not applied) normalized
   by the screen window: the "ScreenWindow" parameter when the renderer passes one, else
   the spec's default window for the frame ("OriginalSize", "PixelAspectRatio").  0 when
   NP or Nl is missing. */
static inline int gobo_zfile_matrices(int n, const UserParameter *p, float NP[16], float Nl[16])
{
  const float *np = 0, *nl = 0, *win = 0, *par = 0;
  const int *size = 0;
  for (int i = 0; i < n; i++) {
    if (!p[i].name) continue;
    if (p[i].vtype == 'f' && p[i].vcount == 16 && !strcmp(p[i].name, "NP")) np = (const float *)p[i].value;
    if (p[i].vtype == 'f' && p[i].vcount == 16 && !strcmp(p[i].name, "Nl")) nl = (const float *)p[i].value;
    if (p[i].vtype == 'f' && p[i].vcount == 4 && !strcmp(p[i].name, "ScreenWindow"))
      win = (const float *)p[i].value;
    if (p[i].vtype == 'f' && p[i].vcount >= 1 && !strcmp(p[i].name, "PixelAspectRatio"))
      par = (const float *)p[i].value;
    if (p[i].vtype == 'i' && p[i].vcount >= 2 && !strcmp(p[i].name, "OriginalSize"))
      size = (const int *)p[i].value;
  }
  if (!np || !nl) return 0;
  float l = -1, r = 1, b = -1, t = 1;
  if (win) {
    l = win[0], r = win[1], b = win[2], t = win[3];
  } else if (size && size[0] > 0 && size[1] > 0) {
    float fa = (float)size[0] * (par && par[0] > 0 ? par[0] : 1) / (float)size[1];
    if (fa >= 1) l = -fa, r = fa;
    else b = -1 / fa, t = 1 / fa;
  }
  if (r == l || t == b) return 0;
  /* x' = a x + c w, y' = d y + e w: the window's corners go to -1 and 1 */
  float a = 2 / (r - l), c = -(r + l) / (r - l), d = 2 / (t - b), e = -(t + b) / (t - b);
  for (int i = 0; i < 4; i++) {
    const float *row = np + 4 * i;
    NP[4 * i + 0] = row[0] * a + row[3] * c;
    NP[4 * i + 1] = row[1] * d + row[3] * e;
    NP[4 * i + 2] = row[2];
    NP[4 * i + 3] = row[3];
  }
  memcpy(Nl, nl, 16 * sizeof(float));
  return 1;
}

/* A depth pass being received: the "z" channel of each pixel (1e38 where nothing was). */
typedef struct gobo_depthmap {
  int width, height;
  int zchan, nch;   /* which format entry is z, of how many (all float) */
  float NP[16], Nl[16];
  float *z;         /* width * height */
} gobo_depthmap;

/* DspyImageOpen's work for a depth driver: the mode must have a "z" channel (every entry is
   asked as native float) and the parameters the view's matrices. */
static inline PtDspyError gobo_depthmap_open(gobo_depthmap *m, const char *module, int width,
                                             int height, int n, const UserParameter *p,
                                             int nfmt, PtDspyDevFormat *fmt)
{
  memset(m, 0, sizeof *m);
  m->zchan = -1;
  for (int k = 0; k < nfmt; k++) {
    fmt[k].type = PkDspyFloat32;
    if (fmt[k].name && (!strcmp(fmt[k].name, "z") || !strcmp(fmt[k].name, "Z"))) m->zchan = k;
  }
  if (m->zchan < 0) {
    DspyError(module, "a depth map needs the \"z\" mode (Display ... \"%s\" \"z\")", module);
    return PkDspyErrorBadParams;
  }
  if (width <= 0 || height <= 0 || width > 32767 || height > 32767) {
    DspyError(module, "a depth map of %d x %d pixels is not possible", width, height);
    return PkDspyErrorBadParams;
  }
  if (!gobo_zfile_matrices(n, p, m->NP, m->Nl)) {
    DspyError(module, "the renderer passed no NP / Nl matrices: the map would be unusable");
    return PkDspyErrorBadParams;
  }
  m->width = width, m->height = height, m->nch = nfmt;
  m->z = (float *)malloc((size_t)width * (size_t)height * sizeof(float));
  if (!m->z) return PkDspyErrorNoMemory;
  for (size_t i = 0; i < (size_t)width * (size_t)height; i++) m->z[i] = 1e38f;
  return PkDspyErrorNone;
}

/* DspyImageQuery's answers for a depth driver: overwrite, and the map's size. */
static inline PtDspyError gobo_depthmap_query(const gobo_depthmap *m, PtDspyQueryType type,
                                              int datalen, void *data)
{
  if (type == PkOverwriteQuery && datalen >= (int)sizeof(PtDspyOverwriteInfo)) {
    PtDspyOverwriteInfo o = {1, 0};
    memcpy(data, &o, sizeof o);
    return PkDspyErrorNone;
  }
  if (type == PkSizeQuery && datalen >= (int)sizeof(PtDspySizeInfo)) {
    PtDspySizeInfo s = {m ? (PtDspyUnsigned32)m->width : 512u,
                        m ? (PtDspyUnsigned32)m->height : 512u, 1.0f};
    memcpy(data, &s, sizeof s);
    return PkDspyErrorNone;
  }
  return PkDspyErrorUnsupported;
}

static inline PtDspyError gobo_depthmap_data(gobo_depthmap *m, int xmin, int xmax1, int ymin,
                                             int ymax1, int entrysize,
                                             const unsigned char *data)
{
  if (!m || !data || xmin < 0 || ymin < 0 || xmax1 > m->width || ymax1 > m->height ||
      xmin >= xmax1 || ymin >= ymax1 || entrysize != m->nch * 4)
    return PkDspyErrorBadParams;
  for (int y = ymin; y < ymax1; y++)
    for (int x = xmin; x < xmax1; x++) {
      const unsigned char *px =
          data + ((size_t)(y - ymin) * (size_t)(xmax1 - xmin) + (size_t)(x - xmin)) * entrysize;
      memcpy(&m->z[(size_t)y * m->width + x], px + 4 * m->zchan, 4);
    }
  return PkDspyErrorNone;
}

#endif
