/* A test backend that records every call it receives (request, args,
   params) so tests can check what the front end forwarded. */
#ifndef TEST_RECORDER_H
#define TEST_RECORDER_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ri.h>
#include <ri/backend.h>

#define REC_MAX 256

typedef struct rec_entry {
  ri_req req;
  int nargs, nparams, nkeys;
  int count[GOBO_CLASS_COUNT];
  RtFloat f0;        /* args[0].f */
  RtInt i0;          /* args[0].i */
  char s0[64];       /* args[0].s */
  char p0[64];       /* params[0].name */
  int p0how;
  ri_state *state;   /* snapshot at the call (primitives only) */
} rec_entry;

static rec_entry rec_log[REC_MAX];
static int rec_n;
static unsigned rec_flags;
static int rec_errors[128];
static int rec_nerrors;
static int rec_last_severity;
static char rec_last_msg[512];
static void (*rec_hook)(const ri_call *c); /* runs after each call is recorded */

static void rec_call(void *self, const ri_call *c)
{
  (void)self;
  if (rec_n >= REC_MAX)
    return;
  rec_entry *e = &rec_log[rec_n++];
  memset(e, 0, sizeof *e);
  e->req = c->req;
  e->nargs = c->nargs;
  e->nparams = c->nparams;
  e->nkeys = c->nkeys;
  memcpy(e->count, c->count, sizeof e->count);
  if (c->nargs > 0) {
    e->f0 = c->args[0].f;
    e->i0 = c->args[0].i;
    if (c->args[0].s)
      snprintf(e->s0, sizeof e->s0, "%s", c->args[0].s);
  }
  if (c->nparams > 0) {
    snprintf(e->p0, sizeof e->p0, "%s", c->params[0].name);
    e->p0how = c->params[0].how;
  }
  if (c->info->kind == GOBO_RK_GEOM)
    e->state = ri_state_current();
  if (rec_hook)
    rec_hook(c);
}

static void rec_end(void *self) { (void)self; }

static ri_backend_impl rec_impl = {"recorder", 0, NULL, rec_end, {0}, rec_call};

static int rec_factory(const char *target, void *user, const ri_backend_impl **impl, void **self)
{
  (void)target, (void)user;
  rec_impl.flags = rec_flags;
  *impl = &rec_impl;
  *self = NULL;
  return 0;
}

static inline void rec_handler(RtInt code, RtInt severity, char *msg)
{
  if (rec_nerrors < 128)
    rec_errors[rec_nerrors++] = code;
  rec_last_severity = severity;
  snprintf(rec_last_msg, sizeof rec_last_msg, "%s", msg);
}

static inline void rec_reset(unsigned flags)
{
  for (int i = 0; i < rec_n; i++)
    ri_state_unref(rec_log[i].state);
  rec_n = 0;
  rec_nerrors = 0;
  rec_last_msg[0] = 0;
  rec_flags = flags;
  rec_hook = NULL;
  ri_backend_register("recorder", rec_factory, NULL);
  RiErrorHandler(rec_handler);
}

/* Index of the n-th logged call of request req, or -1. */
static inline int rec_find(ri_req req, int nth)
{
  for (int i = 0; i < rec_n; i++)
    if (rec_log[i].req == req && nth-- == 0)
      return i;
  return -1;
}

static inline int rec_has_error(int code)
{
  for (int i = 0; i < rec_nerrors; i++)
    if (rec_errors[i] == code)
      return 1;
  return 0;
}

#endif
