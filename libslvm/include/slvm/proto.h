/* proto.h — RSL value types and the one prototype parser.
 *
 * One parser reads every function signature in Gobo: slc's builtin table
 * (builtins.def), the DSO loader's SHADEOP_TABLE entries and the VM's builtin
 * table.  A prototype is the text of an RSL declaration without a body:
 *
 *     "float sin(float)"
 *     "color noise(point)"
 *     "float spline(string, float, float[])"
 *     "string format(string, ...)"
 *     "void fresnel(vector, normal, float, output float, output float)"
 *
 * For DSO tables the word after the return type is the C symbol of the
 * method ("float sqr_f(float)"), so callers read it as they need.
 *
 * Accepted, beyond the bare shape: argument names ("float sin(float x)"),
 * storage words `uniform`/`varying` before a type (ignored: the table row's
 * flags say what varies), "f(void)" for no arguments, `...` as the last
 * argument (varargs), whitespace anywhere between words.
 */
#ifndef SLVM_PROTO_H
#define SLVM_PROTO_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The RSL value types.  The numbers are stored in .slo files: append only. */
typedef enum slvm_type {
    SLVM_T_VOID,
    SLVM_T_FLOAT,
    SLVM_T_POINT,
    SLVM_T_VECTOR,
    SLVM_T_NORMAL,
    SLVM_T_COLOR,
    SLVM_T_MATRIX,
    SLVM_T_STRING
} slvm_type;

#define SLVM_T_COUNT 8

/* Floats per value: float 1, point/vector/normal/color 3, matrix 16,
   string and void 0 (also 0 for a number outside the enum). */
int slvm_type_ncomp(slvm_type t);

/* The RSL type word ("float", "point"...); "?" for a number outside the enum. */
const char *slvm_type_name(slvm_type t);

/* The type for an RSL type word; -1 when the word is not one. */
int slvm_type_from_name(const char *word, size_t len);

/* Point, vector or normal (a triple that transforms as geometry). */
#define SLVM_TYPE_IS_PTYPE(t) ((t) == SLVM_T_POINT || (t) == SLVM_T_VECTOR || (t) == SLVM_T_NORMAL)

#define SLVM_PROTO_MAXARGS 16
#define SLVM_PROTO_NAMELEN 64

typedef struct slvm_proto_arg {
    slvm_type type;           /* never SLVM_T_VOID */
    unsigned char is_output;  /* written by the function ("output float") */
    unsigned char is_array;   /* "float[]": an array of any length */
} slvm_proto_arg;

typedef struct slvm_proto {
    char name[SLVM_PROTO_NAMELEN];  /* the word after the return type */
    char cname[SLVM_PROTO_NAMELEN]; /* empty from the parser; filled by table users */
    slvm_type ret;                  /* SLVM_T_VOID for "void f(...)" */
    int nargs;                      /* fixed arguments in args[] */
    slvm_proto_arg args[SLVM_PROTO_MAXARGS];
    int varargs;                    /* 1 when "..." follows the fixed arguments */
} slvm_proto;

/* Parses text into *out.  Returns 0, or -1 with a NUL-terminated message in
   err (when err != NULL and errlen > 0) naming the column and the offending
   text, e.g. "column 7: unknown type 'flaot'".  *out is fully written on
   success (cname empty) and unspecified on error. */
int slvm_proto_parse(const char *text, slvm_proto *out, char *err, size_t errlen);

/* Writes the canonical text of *p ("float sin(float)", single spaces after
   commas, no argument names, "output " and "[]" where set) into buf.  Two
   prototypes are the same overload exactly when their canonical texts are
   equal; .slo files name builtin calls by this text.  Returns the length
   it needs (like snprintf): the text is complete when the result < len. */
int slvm_proto_format(const slvm_proto *p, char *buf, size_t len);

/* 1 when a and b have the same name, return type and arguments. */
int slvm_proto_equal(const slvm_proto *a, const slvm_proto *b);

/* Flags of a builtins.def row (third field). */
#define SLVM_BIF_VARYING       0x01u /* result varying even from uniform args (random, Du...) */
#define SLVM_BIF_DERIV         0x02u /* reads grid neighbours (Du Dv Deriv area calculatenormal) */
#define SLVM_BIF_LIGHTS        0x04u /* uses the light list (ambient diffuse specular phong) */
#define SLVM_BIF_HOST          0x08u /* asks the host (texture, trace, attribute...) */
#define SLVM_BIF_STRING_RESULT 0x10u /* result is a string (allocated in the exec arena) */
#define SLVM_BIF_CONTEXT       0x20u /* varying, unless the caller stores it uniform (random():
                                        one value per grid in `uniform float r = random()`) */

#ifdef __cplusplus
}
#endif

#endif
