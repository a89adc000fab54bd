/* geom_proc.c — Procedural (DelayedReadArchive, RunProgram, DynamicLoad and C subdivide
 * functions) as deferred pieces for the pipeline (geom.h).
 *
 * A Procedural becomes one piece with the request's bound and an expand entry: the
 * pipeline calls expand when the bound first reaches a bucket, during WorldEnd; expand
 * reopens the Procedural's graphics state with ri_procedural_begin (ri/backend.h), runs
 * the procedural, whose Ri calls reach the backend and so the pipeline again (nested
 * procedurals become deferred pieces in turn), and closes it.  What never reaches a
 * bucket is never read, run or loaded.  The detail given to the procedural is the raster
 * area of its bound (RI_INFINITY when the bound crosses the eye plane).
 *
 * Files: DelayedReadArchive goes through RiReadArchive (libri searches the "archive"
 * path).  DynamicLoad and RunProgram names are looked for on Option "searchpath"
 * "procedural" (libri's ri_find_file), else taken as given when they hold a '/', else
 * looked for in $GOBO_PROCEDURAL_PATH (':'-separated), then the current folder; programs
 * then on $PATH.
 * `Geometry` belongs to geom_patch.c.
 */
#include "geom.h"
#include "geom_poly.h"

#include <ri.h>
#include <ri/rib.h>

#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

enum { PROC_C, PROC_ARCHIVE, PROC_PROGRAM, PROC_DSO };

typedef struct proc_data {
  int kind;                  /* PROC_* */
  char *s[2];                /* the string arguments (copies) */
  RtPointer cdata;           /* C: the caller's data, its functions */
  RtProcSubdivFunc subdivide;
  RtProcFreeFunc freefunc;
} proc_data;

static void proc_free(void *data)
{
  proc_data *d = data;
  if (!d) return;
  if (d->freefunc) d->freefunc(d->cdata);
  free(d->s[0]);
  free(d->s[1]);
  free(d);
}

/* ------------------------------------------------------------------ files */

/* name (or name+suffix) on Option "searchpath" "procedural" when the RIB set one, else
   as given when it holds a '/', else in the first folder of $GOBO_PROCEDURAL_PATH and "."
   holding it; 0 when found.  (Called while expanding: the options are frozen.) */
static int find_file(const char *name, const char *suffix, char *out, size_t size)
{
  if (ri_search_path("procedural")) {
    char alt[1024];
    if (ri_find_file("procedural", name, out, size) == 0) return 0;
    int n = snprintf(alt, sizeof alt, "%s%s", name, suffix);
    if (n >= 0 && (size_t)n < sizeof alt && ri_find_file("procedural", alt, out, size) == 0)
      return 0;
  }
  const char *env = getenv("GOBO_PROCEDURAL_PATH");
  char path[4096];
  int full = strchr(name, '/') != NULL;
  /* a name with a '/' is tried as it is: one empty folder */
  if (full) path[0] = 0;
  else if (snprintf(path, sizeof path, "%s%s.", env ? env : "", env && *env ? ":" : "") >=
           (int)sizeof path)
    return -1;
  for (char *dir = path, *end; dir; dir = end ? end + 1 : NULL) {
    end = strchr(dir, ':');
    if (end) *end = 0;
    if (!*dir && !full) continue;
    for (int s = 0; s < 2; s++) {
      int n = snprintf(out, size, "%s%s%s%s", dir, full ? "" : "/", name, s ? suffix : "");
      if (n >= 0 && (size_t)n < size && access(out, F_OK) == 0) return 0;
    }
  }
  return -1;
}

/* ------------------------------------------------------------------ DynamicLoad */

typedef RtPointer (*dso_convert_fn)(RtString paramstr);
typedef RtVoid (*dso_subdivide_fn)(RtPointer blind, RtFloat detail);
typedef RtVoid (*dso_free_fn)(RtPointer blind);

/* Loaded DSOs stay loaded until the process ends: a DSO's Subdivide may submit
   RiProcedural(..., Subdivide, Free) pieces that run later. */
typedef struct dso {
  char *path;
  void *handle;
  dso_convert_fn convert;
  dso_subdivide_fn subdivide;
  dso_free_fn free;
  struct dso *next;
} dso;
static dso *dsos;

static const dso *dso_load(render_build *b, const char *name)
{
  char path[4096];
  if (find_file(name, ".so", path, sizeof path)) {
    render_build_msg(b, RENDER_ERROR, "Procedural DynamicLoad: cannot find \"%s\"", name);
    return NULL;
  }
  for (dso *d = dsos; d; d = d->next)
    if (!strcmp(d->path, path)) return d;
  void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    render_build_msg(b, RENDER_ERROR, "Procedural DynamicLoad: %s", dlerror());
    return NULL;
  }
  dso *d = calloc(1, sizeof *d);
  void *c = dlsym(h, "ConvertParameters"), *s = dlsym(h, "Subdivide"), *f = dlsym(h, "Free");
  if (!d || !c || !s || !f) {
    if (d)
      render_build_msg(b, RENDER_ERROR,
                       "Procedural DynamicLoad \"%s\": incomplete (needs ConvertParameters, "
                       "Subdivide and Free)", path);
    free(d);
    dlclose(h);
    return NULL;
  }
  d->path = render_strdup(path);
  d->handle = h;
  memcpy(&d->convert, &c, sizeof c); /* POSIX: object to function pointer */
  memcpy(&d->subdivide, &s, sizeof s);
  memcpy(&d->free, &f, sizeof f);
  d->next = dsos;
  dsos = d;
  return d;
}

/* ------------------------------------------------------------------ RunProgram */

/* One helper process per distinct command, alive for the whole run and reused. */
typedef struct helper {
  char *cmd;
  pid_t pid;
  int to, from;   /* its stdin, its stdout */
  int dead;
  struct helper *next;
} helper;
static helper *helpers;

static helper *helper_start(render_build *b, const char *cmd)
{
  for (helper *h = helpers; h; h = h->next)
    if (!strcmp(h->cmd, cmd)) return h;
  helper *h = calloc(1, sizeof *h);
  char *words = render_strdup(cmd);
  char **argv = calloc(strlen(cmd) / 2 + 2, sizeof *argv);
  if (!h || !words || !argv) {
    free(h), free(words), free(argv);
    return NULL;
  }
  int argc = 0;
  for (char *w = strtok(words, " \t\n"); w; w = strtok(NULL, " \t\n")) argv[argc++] = w;
  char exe[4096];
  if (argc > 0 && !find_file(argv[0], "", exe, sizeof exe)) argv[0] = exe;
  int in[2] = {-1, -1}, out[2] = {-1, -1};
  h->cmd = render_strdup(cmd);
  h->dead = 1;
  if (argc == 0 || pipe(in) || pipe(out) || fcntl(in[1], F_SETFD, FD_CLOEXEC) ||
      fcntl(out[0], F_SETFD, FD_CLOEXEC)) { /* other helpers must not hold our ends */
    render_build_msg(b, RENDER_ERROR, "Procedural RunProgram \"%s\": %s", cmd,
                     argc ? strerror(errno) : "no program");
  } else if ((h->pid = fork()) == 0) {
    dup2(in[0], 0);
    dup2(out[1], 1);
    close(in[0]), close(in[1]), close(out[0]), close(out[1]);
    execvp(argv[0], argv);
    fprintf(stderr, "RunProgram: cannot run %s: %s\n", argv[0], strerror(errno));
    _exit(127);
  } else if (h->pid < 0) {
    render_build_msg(b, RENDER_ERROR, "Procedural RunProgram \"%s\": %s", cmd, strerror(errno));
  } else {
    h->to = in[1], h->from = out[0], h->dead = 0;
    close(in[0]), close(out[1]);
    in[0] = in[1] = out[0] = out[1] = -1;
  }
  for (int k = 0; k < 2; k++) {
    if (in[k] >= 0) close(in[k]);
    if (out[k] >= 0) close(out[k]);
  }
  free(words);
  free(argv);
  h->next = helpers;
  helpers = h;
  return h;
}

/* The request "detail datablock\n" (RI spec 3.2), a write that cannot raise SIGPIPE. */
static int helper_ask(helper *h, float detail, const char *datablock)
{
  size_t len = (size_t)snprintf(NULL, 0, "%g %s\n", detail, datablock);
  char *msg = malloc(len + 1);
  if (!msg) return -1;
  snprintf(msg, len + 1, "%g %s\n", detail, datablock);
  struct sigaction ign, old;
  memset(&ign, 0, sizeof ign);
  ign.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ign, &old);
  size_t done = 0;
  while (done < len) {
    ssize_t n = write(h->to, msg + done, len - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += (size_t)n;
  }
  sigaction(SIGPIPE, &old, NULL);
  free(msg);
  return done == len ? 0 : -1;
}

/* After a reply: the program is gone when its end of the pipe hung up. */
static void helper_check(render_build *b, helper *h)
{
  int status;
  if (h->dead) return;
  struct pollfd pf = {h->from, POLLIN, 0};
  int hup = poll(&pf, 1, 0) == 1 && (pf.revents & POLLHUP);
  if (waitpid(h->pid, &status, hup ? 0 : WNOHANG) != h->pid) return;
  h->dead = 1;
  close(h->to), close(h->from);
  render_build_msg(b, RENDER_ERROR, "Procedural RunProgram \"%s\": the program ended (%s %d)",
                   h->cmd, WIFEXITED(status) ? "status" : "signal",
                   WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status));
}

/* ------------------------------------------------------------------ the piece */

/* Raster area of the bound's screen box; RI_INFINITY when a corner is behind the eye. */
static float detail_of(const render_patch *p, render_build *b)
{
  const render_camera *cam = render_build_camera(b);
  if (!cam) return RI_INFINITY;
  float lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (int j = 0; j < 8; j++) {
    double q[3] = {p->bound[j & 1], p->bound[2 + (j >> 1 & 1)], p->bound[4 + (j >> 2)]}, c[3];
    render_mat_xform(p->geom->obj_to_cam[0], q, c);
    float cf[3] = {(float)c[0], (float)c[1], (float)c[2]}, r[3];
    if (!render_camera_project(cam, cf, r)) return RI_INFINITY;
    for (int k = 0; k < 2; k++) {
      if (r[k] < lo[k]) lo[k] = r[k];
      if (r[k] > hi[k]) hi[k] = r[k];
    }
  }
  float a = (hi[0] - lo[0]) * (hi[1] - lo[1]);
  return isfinite(a) ? a : RI_INFINITY;
}

static void run_program(render_build *b, proc_data *d, float detail)
{
  helper *h = helper_start(b, d->s[0]);
  if (!h) return;
  if (!h->dead && helper_ask(h, detail, d->s[1] ? d->s[1] : "")) helper_check(b, h);
  if (!h->dead) {
    ri_rib_read_fd(h->from, h->cmd, GOBO_RIB_FF_IS_EOF);
    helper_check(b, h);
    return;
  }
  render_build_msg(b, RENDER_ERROR, "Procedural RunProgram \"%s\": no program to ask", h->cmd);
}

/* How deep the procedural being expanded is (its piece's index; 0 outside any): the
   procedurals it makes are one deeper.  Expansions are serialised (geom.h), so one value
   is enough. */
static int expand_depth;
#define PROC_MAX_DEPTH 100 /* a procedural that makes itself forever stops here */

static int proc_expand(const render_patch *p, render_build *b)
{
  proc_data *d = p->geom->data;
  float detail = detail_of(p, b);
  int outer = expand_depth;
  expand_depth = p->index;
  if (ri_procedural_begin(p->geom->state)) {
    render_build_msg(b, RENDER_ERROR, "Procedural: the graphics state is gone");
    expand_depth = outer;
    return RENDER_EBADARG;
  }
  switch (d->kind) {
  case PROC_ARCHIVE:
    RiReadArchive(d->s[0], NULL, RI_NULL);
    break;
  case PROC_PROGRAM:
    run_program(b, d, detail);
    break;
  case PROC_DSO: {
    const dso *so = dso_load(b, d->s[0]);
    if (so) {
      RtPointer blind = so->convert(d->s[1] ? d->s[1] : "");
      so->subdivide(blind, detail);
      so->free(blind);
    }
    break;
  }
  default:
    d->subdivide(d->cdata, detail);
    break;
  }
  ri_procedural_end();
  expand_depth = outer;
  return 0;
}

static void proc_eval(const render_patch *p, int key, int n, const float *u, const float *v,
                      float *P)
{
  (void)key; /* never diced: the bound's box, should anyone ask */
  for (int i = 0; i < n; i++) {
    P[3 * i] = p->bound[0] + u[i] * (p->bound[1] - p->bound[0]);
    P[3 * i + 1] = p->bound[2] + v[i] * (p->bound[3] - p->bound[2]);
    P[3 * i + 2] = p->bound[4];
  }
}

static const render_patch_class proc_class = {
  .name = "procedural", .flags = 0, .eval = proc_eval, .eval_vertex = NULL,
  .bound = NULL, .expand = proc_expand,
};

static int build_procedural(render_build *b, const ri_call *c)
{
  const char *name = c->args[0].s;
  const ri_arg *strs = &c->args[1], *bd = &c->args[2];
  proc_data *d = calloc(1, sizeof *d);
  if (!d) return RENDER_ENOMEM;
  d->cdata = c->data;
  d->freefunc = c->freefunc;
  d->subdivide = c->subdivide;
  int need = 0;
  if (!name) d->kind = PROC_C;
  else if (!strcmp(name, "DelayedReadArchive")) d->kind = PROC_ARCHIVE, need = 1;
  else if (!strcmp(name, "RunProgram")) d->kind = PROC_PROGRAM, need = 2;
  else if (!strcmp(name, "DynamicLoad")) d->kind = PROC_DSO, need = 2;
  else {
    render_build_msg(b, RENDER_ERROR, "\"%s\": unknown (DelayedReadArchive, "
                     "RunProgram or DynamicLoad)", name);
    proc_free(d);
    return RENDER_EBADARG;
  }
  if (d->kind == PROC_C && !d->subdivide) {
    render_build_msg(b, RENDER_ERROR, "no subdivide function");
    proc_free(d);
    return RENDER_EBADARG;
  }
  if (strs->n < need || (need && (!strs->sv || !strs->sv[0]))) {
    render_build_msg(b, RENDER_ERROR, "\"%s\": %d string(s) given, %d needed", name,
                     strs->n, need);
    proc_free(d);
    return RENDER_EBADARG;
  }
  for (int k = 0; k < need; k++) d->s[k] = render_strdup(strs->sv[k] ? strs->sv[k] : "");
  int ok = bd->fv && bd->n >= 6;
  for (int k = 0; ok && k < 6; k++) ok = isfinite(bd->fv[k]);
  for (int k = 0; ok && k < 3; k++) ok = bd->fv[2 * k] <= bd->fv[2 * k + 1];
  if (!ok) {
    render_build_msg(b, RENDER_ERROR, "\"%s\": bad bound (xmin xmax ymin ymax zmin "
                     "zmax, finite, min <= max)", name ? name : "C");
    proc_free(d);
    return RENDER_EBADARG;
  }
  if (expand_depth >= PROC_MAX_DEPTH) {
    render_build_msg(b, RENDER_ERROR, "procedurals nested %d deep: this one is dropped",
                     expand_depth + 1);
    proc_free(d);
    return RENDER_EBADARG;
  }
  render_geom *g = render_geom_new(b, c, d, proc_free);
  if (!g) {
    proc_free(d);
    return RENDER_ENOMEM;
  }
  render_patch p = render_poly_piece(&proc_class, g, expand_depth + 1, 0); /* index: depth */
  for (int k = 0; k < 6; k++) p.bound[k] = bd->fv[k];
  int rc = render_submit(b, &p);
  render_geom_unref(g);
  return rc;
}

const render_geom_entry render_geom_procs[] = {
  {GOBO_REQ_Procedural, build_procedural},
  {GOBO_REQ_COUNT, NULL},
};
