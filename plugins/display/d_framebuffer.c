/* d_framebuffer.c — the "framebuffer" display: the image in a window (GLFW,
 * OpenGL 1.x glDrawPixels), buckets appearing as the renderer finishes them.
 *
 * Without a display (no DISPLAY / WAYLAND_DISPLAY, or one that does not
 * answer) it says so once and takes the pixels like the null display: the
 * render goes on and its other displays are written.
 *
 * Buckets may arrive from any rendering thread (one at a time: the display
 * manager serialises data calls), so the GL context is made current by the
 * thread that draws and released after; window events are polled only on the
 * thread that opened the window, as GLFW requires.  Redraws are at most one
 * per 20 ms, and one at close.
 *
 * At close the window stays until it is closed (Esc, q or the window's close
 * button) when standard input is a terminal, else it closes at once; the
 * environment can say otherwise:
 *   GOBO_FRAMEBUFFER_HOLD=SECONDS   keep the window that long (0: close at once)
 *   GOBO_FRAMEBUFFER_SHOT=FILE.ppm  read the window back at close (tests)
 */
#include "dspy_driver.h"

#include <GLFW/glfw3.h>
#include <GL/gl.h>

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

typedef struct fb {
  int width, height;
  int nch, chan[4];       /* per incoming channel: which of r g b a it is, or -1 */
  unsigned char *rgba;    /* width x height, top row first */
  GLFWwindow *win;        /* NULL: no display, the pixels are dropped */
  pthread_t owner;        /* the thread that opened the window (events) */
  double last_draw;
  long buckets, draws;
} fb;

static double now_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* Draws the image into the back buffer (the context current on this thread). */
static void fb_paint(fb *f, int w, int h)
{
  glViewport(0, 0, w, h);
  glClearColor(0.1f, 0.1f, 0.1f, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  /* the image's top row at the window's top: from the top left corner, drawn
     downwards with a negative zoom (just inside the corner, a valid raster position) */
  glRasterPos2f(-1, 1 - 1e-6f);
  glPixelZoom((float)w / f->width, -(float)h / f->height);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glDrawPixels(f->width, f->height, GL_RGBA, GL_UNSIGNED_BYTE, f->rgba);
}

static void fb_draw(fb *f)
{
  glfwMakeContextCurrent(f->win);
  int w, h;
  glfwGetFramebufferSize(f->win, &w, &h);
  fb_paint(f, w, h);
  glfwSwapBuffers(f->win);
  glfwMakeContextCurrent(NULL);
  f->last_draw = now_s();
  f->draws++;
}

/* A warning, not DspyError's error: the render goes on. */
static void no_display(const char *why)
{
  fprintf(stderr, "framebuffer: warning: %s: the image is not shown; the render goes on (its "
          "other displays are written)\n", why);
}

static PtDspyError fb_open(PtDspyImageHandle *image, const char *drivername,
                           const char *filename, int width, int height, int paramCount,
                           const UserParameter *parameters, int formatCount,
                           PtDspyDevFormat *format, PtFlagStuff *flagstuff)
{
  (void)drivername, (void)paramCount, (void)parameters, (void)flagstuff;
  if (width <= 0 || height <= 0) return PkDspyErrorBadParams;
  fb *f = calloc(1, sizeof *f);
  if (!f) return PkDspyErrorNoMemory;
  f->width = width, f->height = height;
  f->rgba = calloc((size_t)width * height, 4);
  if (!f->rgba) {
    free(f);
    return PkDspyErrorNoMemory;
  }
  for (size_t i = 0; i < (size_t)width * height; i++) f->rgba[4 * i + 3] = 255;
  /* 8 bits a channel (the renderer quantizes and dithers); r g b a by name */
  f->nch = formatCount < 4 ? formatCount : 4;
  for (int i = 0; i < formatCount; i++) {
    const char *n = format[i].name;
    int k = !strcmp(n, "r") ? 0 : !strcmp(n, "g") ? 1 : !strcmp(n, "b") ? 2 : !strcmp(n, "a") ? 3 : -1;
    if (i < 4) f->chan[i] = k;
    format[i].type = i < 4 ? PkDspyUnsigned8 : PkDspyNone;
  }
  *image = f;
  const char *x = getenv("DISPLAY"), *wl = getenv("WAYLAND_DISPLAY");
  if ((!x || !*x) && (!wl || !*wl)) {
    no_display("no display (DISPLAY is not set)");
    return PkDspyErrorNone;
  }
  if (!glfwInit()) {
    no_display("the display does not answer");
    return PkDspyErrorNone;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 1);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  char title[512];
  snprintf(title, sizeof title, "%s — rendering", filename && *filename ? filename : "framebuffer");
  f->win = glfwCreateWindow(width, height, title, NULL, NULL);
  if (!f->win) {
    glfwTerminate();
    no_display("no OpenGL window could be opened");
    return PkDspyErrorNone;
  }
  f->owner = pthread_self();
  fb_draw(f);
  glfwPollEvents();
  return PkDspyErrorNone;
}

static PtDspyError fb_query(PtDspyImageHandle image, PtDspyQueryType type, int datalen,
                            void *data)
{
  fb *f = image;
  if (type == PkOverwriteQuery && datalen >= (int)sizeof(PtDspyOverwriteInfo)) {
    PtDspyOverwriteInfo *o = data;
    o->overwrite = 1;
    o->interactive = 1;
    return PkDspyErrorNone;
  }
  if (type == PkSizeQuery && datalen >= (int)sizeof(PtDspySizeInfo)) {
    PtDspySizeInfo *s = data;
    s->width = f ? (PtDspyUnsigned32)f->width : 640;
    s->height = f ? (PtDspyUnsigned32)f->height : 480;
    s->aspectRatio = 1;
    return PkDspyErrorNone;
  }
  return PkDspyErrorUnsupported;
}

static PtDspyError fb_data(PtDspyImageHandle image, int xmin, int xmax1, int ymin, int ymax1,
                           int entrysize, const unsigned char *data)
{
  fb *f = image;
  if (xmin < 0 || ymin < 0 || xmax1 > f->width || ymax1 > f->height || xmin >= xmax1 ||
      ymin >= ymax1)
    return PkDspyErrorBadParams;
  for (int y = ymin; y < ymax1; y++)
    for (int x = xmin; x < xmax1; x++) {
      const unsigned char *s = data + ((size_t)(y - ymin) * (xmax1 - xmin) + (x - xmin)) * entrysize;
      unsigned char *d = f->rgba + ((size_t)y * f->width + x) * 4;
      for (int c = 0; c < f->nch && c < entrysize; c++)
        if (f->chan[c] >= 0) d[f->chan[c]] = s[c];
    }
  f->buckets++;
  if (!f->win) return PkDspyErrorNone;
  if (now_s() - f->last_draw > 0.02) fb_draw(f);
  if (pthread_equal(f->owner, pthread_self())) glfwPollEvents();
  return PkDspyErrorNone;
}

static void write_shot(fb *f, const char *path)
{
  int w, h;
  glfwMakeContextCurrent(f->win);
  glfwGetFramebufferSize(f->win, &w, &h);
  unsigned char *px = malloc((size_t)w * h * 3);
  FILE *out = px ? fopen(path, "wb") : NULL;
  if (out) {
    /* what the window shows, drawn again and read before the swap (a swapped
       front buffer need not be readable) */
    fb_paint(f, w, h);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, px);
    fprintf(out, "P6\n%d %d\n255\n", w, h);
    for (int y = h - 1; y >= 0; y--) fwrite(px + (size_t)y * w * 3, 1, (size_t)w * 3, out);
    if (fclose(out) != 0) DspyError("framebuffer", "%s: could not be written", path);
  } else {
    DspyError("framebuffer", "%s: could not be written", path);
  }
  free(px);
  glfwMakeContextCurrent(NULL);
}

static PtDspyError fb_close(PtDspyImageHandle image)
{
  fb *f = image;
  if (f->win) {
    fb_draw(f);
    glfwSetWindowTitle(f->win, "framebuffer — done (Esc or q closes)");
    const char *shot = getenv("GOBO_FRAMEBUFFER_SHOT"), *hold = getenv("GOBO_FRAMEBUFFER_HOLD");
    if (shot && *shot) write_shot(f, shot);
    double secs = hold && *hold ? atof(hold) : isatty(0) ? 1e30 : 0;
    double t0 = now_s();
    if (secs > 0 && pthread_equal(f->owner, pthread_self())) {
      if (secs > 1e29) fprintf(stderr, "framebuffer: close the window (Esc or q) to finish\n");
      while (!glfwWindowShouldClose(f->win) && now_s() - t0 < secs &&
             glfwGetKey(f->win, GLFW_KEY_ESCAPE) != GLFW_PRESS &&
             glfwGetKey(f->win, GLFW_KEY_Q) != GLFW_PRESS) {
        glfwWaitEventsTimeout(0.1);
        fb_draw(f); /* a resized or exposed window */
      }
    }
    if (getenv("GOBO_FRAMEBUFFER_VERBOSE"))
      fprintf(stderr, "framebuffer: %ld buckets, %ld redraws\n", f->buckets, f->draws);
    glfwDestroyWindow(f->win);
    glfwTerminate();
  }
  free(f->rgba);
  free(f);
  return PkDspyErrorNone;
}

GOBO_DSPY_DRIVER(framebuffer, fb_open, fb_query, fb_data, fb_close)
