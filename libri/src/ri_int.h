/* ri_int.h -- libri's internal door: what the RIB reader and writer (rib_*.c)
 * need from the front end (api.c, state.c, stack.c, params.c) and what the
 * front end needs from them.  Private to libri; never installed.
 *
 * The reader never calls Ri procedures by their C signatures: it builds the
 * positional arguments from the request's shape (requests.def) and calls
 * ri_dispatch(), which does exactly what the Ri*V call would (mode checks,
 * declarations, counting, state, backend).  Errors raised while dispatching
 * carry the position the reader set with ri_set_position().
 */
#ifndef RI_INT_H
#define RI_INT_H

#include <stdarg.h>
#include <stddef.h>

#include <ri.h>
#include <ri/backend.h>

/* Internal functions are hidden in the shared library (-fvisibility=hidden);
   catrib and the unit tests link the static core (libri_core_dep). */

/* ---- Dispatch ---------------------------------------------------------- */

/* The type of values as the RIB lexer saw them. */
enum { GOBO_VAL_FLOAT, GOBO_VAL_INT, GOBO_VAL_STRING };

/* A parameter as the reader has it: token (possibly with an inline
   declaration) and its values, typed as lexed.  Integers are accepted where
   floats are declared (converted); floats where integers are declared are
   an error unless integral. */
typedef struct ri_rawparam {
  const char *token;
  int type;           /* GOBO_VAL_* */
  int n;              /* number of values */
  const void *values; /* RtFloat[], RtInt[] or RtString[] (by type) */
} ri_rawparam;

/* Does request `req` as the Ri call would.  args[0..nargs) follow the
   request's shape, without the P (nargs must equal that length; for 'b' set
   either s (a basis name) or fv (16 floats); for 'h' set s or i; for 'L' set
   s (the filter name); for 'c' fv/n; counts implicit in RIB are the arrays'
   n).  Polygon and Points take no positional argument: their size comes from
   "P" (or "Pw", "Pz").  Returns RIE_NOERROR, or the code of the first error
   reported (the error handler has already been called). */
RtInt ri_dispatch(ri_req req, const ri_arg *args, int nargs, int nparams,
                  const ri_rawparam *params);

/* ---- Declarations --------------------------------------------------------- */

/* Parses a declaration "[class] [type] ['[' n ']']" followed, when with_name,
   by a name (the inline form "uniform color Cd").  Class defaults to uniform,
   arraylen to 1.  On success fills *d and (when with_name) *name, *namelen
   (the bare name, pointing into text) and returns 0; returns RIE_SYNTAX on a
   malformed text.  Without with_name, trailing text is an error. */
int ri_decl_parse(const char *text, int with_name, ri_decl *d, const char **name,
                  size_t *namelen);

/* Resolves a token in the active context: an inline declaration first, then
   RiDeclare'd names, then the standard ones.  Returns 0 and fills *d, *how
   (GOBO_DECL_*), *name, *namelen; RIE_BADTOKEN when undeclared; RIE_SYNTAX
   when an inline declaration is malformed. */
int ri_decl_lookup(const char *token, ri_decl *d, int *how, const char **name,
                   size_t *namelen);

/* Base values per item of a declaration (float 1, color ncomps, point 3,
   hpoint 4, matrix 16...) times arraylen.  ncomps: the current
   RiColorSamples count (ri_ncomps()). */
int ri_decl_size(const ri_decl *d, int ncomps);
int ri_ncomps(void);

/* Names of classes and types ("uniform", "color") for writers and messages. */
const char *ri_class_name(ri_class c);
const char *ri_type_name(ri_type t);

/* ---- Errors ------------------------------------------------------------- */

/* The position of the request being dispatched: file (NULL = none), line and
   1-based column (line > 0 for ASCII RIB; col <= 0 = unknown) or byte offset
   (>= 0 when line <= 0; -1 = unknown).  The string must stay valid until the
   next call; ri_set_position(NULL, 0, 0, -1) clears it. */
void ri_set_position(const char *file, long line, long col, long offset);

/* Reports an error to the active RiErrorHandler (prefixing the position when
   known), sets RiLastError.  printf-style message. */
void ri_error(RtInt code, RtInt severity, const char *fmt, ...);
void ri_verror(RtInt code, RtInt severity, const char *fmt, va_list ap);

/* ---- Search paths: ri_search_path / ri_find_file are public (ri/backend.h). */

/* ---- RIB writer and reader (libri-rib: rib_write.c, rib_read.c) ----------- */

/* The RIB writer backend for RiBegin(target): target is a file name, "-"
   (stdout), "fd:N" or "| command".  Binary or ASCII, gzip or not: decided by
   the writer from the environment and the Option "rib" calls it receives.
   Returns 0 and fills *impl and *self, or an RIE_* code.  Built only when
   rib_write.c exists (GOBO_HAVE_RIB_WRITER); otherwise RiBegin reports
   RIE_UNIMPLEMENT for RIB targets. */
int ri_rib_writer_create(const char *target, const ri_backend_impl **impl, void **self);

/* Reads the RIB file `path` (already found on the search path) into the
   active context, through ri_dispatch; comment and structure records go to
   cb when not NULL.  Returns 0 or the first RIE_* code.  Built only when
   rib_read.c exists (GOBO_HAVE_RIB_READER); otherwise RiReadArchive reports
   RIE_UNIMPLEMENT. */
int ri_rib_read_archive(const char *path, RtArchiveCallback cb);

#endif /* RI_INT_H */
