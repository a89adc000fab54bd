/* slvm_int.h — private to libslvm: what builtins see of a running exec, and
 * the loaded-shader and exec structures of the core.
 *
 * Layering (SQLite's sqlite3.h / vdbe.h / vdbeInt.h): slvm/slvm.h is the
 * host's door, slvm/slo.h the compiler's, this file the library's inside.
 */
#ifndef SLVM_INT_H
#define SLVM_INT_H

#include <stddef.h>
#include <stdint.h>

#include <slvm/proto.h>
#include <slvm/slo.h>
#include <slvm/slvm.h>

/* The hot loops of the interpreter and the builtins, compiled once per
   x86-64 level (AVX-512, AVX2, baseline SSE2) and picked when the library
   loads (GCC's target_clones: an ifunc resolver over cpuid), so one build
   uses the widest vectors of whichever CPU runs it; the floats are the same
   on every path (the project never contracts a*b+c into an FMA).  Plain
   functions elsewhere (clang, other CPUs). */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define SLVM_WIDE __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define SLVM_WIDE
#endif

/* Points per chunk of the batch kernels (stack arrays of this size). */
#define SLVM_CHUNK 64

/* ---- the contract with the builtins (slvm-builtins) ---------------------- */

/* A value a builtin reads or writes, structure of arrays: component c of
   point i is f[c * n + i] when varying, f[c] when uniform; array element e,
   component c at f[(e * ncomp + c) * n + i] (uniform: f[e * ncomp + c]);
   strings s[i] or s[0] (s[e * n + i] / s[e] for string arrays).
   n is the exec's n.  A varying result is written only where the run mask
   is on.  count is the number of array elements (1 for a non-array). */
typedef struct slvm_val {
    float *f;
    const char **s;
    int type;    /* slvm_type */
    int varying;
    int count;
} slvm_val;

/* slvm_exec is typedef'd in slvm/slvm.h (included above). */

/* The per-light results of a grid, surface side (see slvm_exec_lights). */
typedef struct slvm_light {
    float *L;             /* 3n SoA: surface-to-light vector, unnormalised */
    float *Cl;            /* 3n SoA */
    unsigned char *on;    /* n: the light reaches the point */
    int ambient;          /* no illuminate/solar: feeds ambient() only */
    const char *category; /* the light's __category ("" when none) */
    /* ---- added by slvm-core (after the contract's fields) ---- */
    float *Ol;            /* 3n SoA */
    void *handle;         /* host's light handle (lightsource()) */
    int nonspecular;      /* __nonspecular != 0 (uniform, from the light) */
    int nondiffuse;       /* __nondiffuse != 0 */
    float *Ln;            /* 3n SoA: normalize(L), filled on first use (bi_light.c) */
    int ln_ready;         /* Ln holds this grid's normalize(L) where on[i] */
} slvm_light;

typedef void (*slvm_builtin_fn)(slvm_exec *ex, slvm_val *ret, const slvm_val *args, int nargs);

typedef struct slvm_mask_entry slvm_mask_entry;
typedef struct slvm_call slvm_call;

struct slvm_exec {
    int n;                      /* points in the grid */
    int nu, nv;                 /* grid shape, n == nu * nv (nv == 1: no v neighbours) */
    const unsigned char *mask;  /* run mask: point i active when mask[i] != 0 */
    int all_on;                 /* every point is active (fast path) */
    /* ... private to the core after this line ... */
    int none_on;                /* no point is active */
    const slvm_instance *inst;
    const slvm_shader *sh;
    slvm_host host;             /* copy of the host callbacks */
    unsigned char *run;         /* the run mask (ex->mask points here) */
    unsigned char *hostmask;    /* the mask the run started with */
    slvm_val *vals;             /* one per register */
    float *arena;               /* register storage */
    const char **sarena;        /* string register storage */
    slvm_val gstore[SLVM_G_COUNT]; /* each global's own storage */
    slvm_val gvals[SLVM_G_COUNT];  /* each global as bound for this run */
    float *gbind[SLVM_G_COUNT];    /* host storage, or NULL */
    unsigned char gbind_varying[SLVM_G_COUNT];
    unsigned char *pset;        /* per register: parameter has a value (PARAM skips) */
    const float **pbound;       /* per register: per-point parameter values */
    float *pscratch;            /* 3n floats */
    /* mask stack */
    slvm_mask_entry *stack;
    int depth, maxdepth;
    unsigned char *stackbuf;    /* 2 * maxdepth masks of n bytes */
    /* string arena for results (freed at the next run) */
    char **strs;
    int nstrs, capstrs;
    /* lights, run once per grid on first use */
    int lights_valid;
    int lights_pos;             /* register of the position they were run for */
    int nlights;
    slvm_light *lights;
    float *lightbuf;            /* kept across grids: lights_cap x 12n floats + 3n (N) */
    unsigned char *lightmask;   /* lights_cap x n */
    int lights_cap;             /* lights the three buffers above have room for */
    const slvm_light *cur_light; /* inside illuminance */
    /* light shader side (when the exec runs a light) */
    unsigned char *illum_on;    /* points where illuminate/solar ran */
    float lightP[3], lightE[3]; /* uniform P and E of a light (slvm_light_run) */
    int illum_ran;
    /* error */
    long step_limit, steps;     /* 0: no limit (fuzzing sets one) */
    int bind_failed;
    uint32_t pc;
    int failed;
    char err[256];
};

/* core accessors builtins use */
const slvm_val *slvm_exec_global(slvm_exec *ex, int global_id);  /* u v du dv P N ... */
const char *slvm_exec_strdup(slvm_exec *ex, const char *s);        /* arena for string results */
int slvm_exec_space(slvm_exec *ex, const char *from, const char *to, float m[16]); /* 0 ok */
int slvm_exec_lights(slvm_exec *ex, slvm_light **lights);  /* runs lights once per grid; count */
/* The host callbacks (for bi_host.c and builtins that need them). */
const slvm_host *slvm_exec_host(slvm_exec *ex);
/* Reports a run-time error (first one wins); the run stops after the
   current instruction. */
void slvm_exec_fail(slvm_exec *ex, const char *fmt, ...);

/* ---- the builtin table (builtins.def, src/bi_table.c by slvm-builtins) ---- */
typedef struct slvm_builtin {
    const char *proto;
    slvm_builtin_fn fn;
    unsigned flags;
} slvm_builtin;

/* builtins.def table lookup (bi_table.c, slvm-builtins): the row of a
   prototype text, NULL when none. */
const slvm_builtin *slvm_builtin_find(const char *proto);

/* Globals a builtin reads beyond its arguments (bi_table.c, slvm-builtins). */
uint32_t slvm_builtin_implicit_reads(const char *proto);

/* exec.c */
int slvm_mat_invert(const float *m, float *out); /* 0 ok; singular: zeros, -1 */
const slvm_light *slvm_exec_current_light(slvm_exec *ex); /* inside illuminance, else NULL */
int slvm_exec_run_init(slvm_exec *ex);                    /* defaults only */
/* At most steps instructions per run, then a run-time error (0: none). */
void slvm_exec_set_step_limit(slvm_exec *ex, long steps);

/* ---- loaded shaders ------------------------------------------------------ */

typedef struct slvm_reg {
    slvm_type type;
    unsigned flags;     /* SLO_R_* */
    int global;         /* slvm_global for SLO_R_GLOBAL, else -1 */
    int arraylen;       /* 0: not an array */
    int ncomp;          /* floats per element (0 for strings) */
    uint32_t name;      /* string index or SLO_NONE */
    uint32_t value;     /* CNST word index or SLO_NONE */
} slvm_reg;

struct slvm_call {
    uint32_t proto;        /* string index of the prototype text */
    slvm_proto p;          /* parsed */
    slvm_builtin_fn fn;    /* builtin, or NULL for a DSO */
    unsigned flags;        /* SLVM_BIF_* */
    void *dso;             /* slvm_dso_fn (dso.c) for DSOCALL */
};

typedef struct slvm_line {
    uint32_t pc, file, line;
} slvm_line;

struct slvm_shader {
    slo_kind kind;
    uint32_t name;            /* string index */
    int nstrings;
    char **strings;
    int nconst;
    uint32_t *cwords;
    int nregs;
    slvm_reg *regs;
    int nparams;
    uint32_t *params;         /* registers */
    uint32_t gread, gwritten;
    uint32_t init_len, code_len;
    uint32_t *code;           /* CALL/DSOCALL operand 1 rewritten to a call index */
    int nlines;
    slvm_line *lines;
    int ncalls;
    slvm_call *calls;
    int npush;                /* mask-pushing instructions: bound on stack depth */
    int has_illuminate;       /* ILLUMINATE or SOLAR present (else an ambient light) */
    int global_reg[SLVM_G_COUNT]; /* register of each global, -1 if none */
    struct slvm_dso_lib *dsos; /* loaded DSO libraries (dso.c) */
};

struct slvm_instance {
    const slvm_shader *sh;
    unsigned char *set;       /* per parameter index: host gave a value */
    float **f;                /* per parameter: values (ncomp * max(1,arraylen)) */
    char ***s;                /* per parameter: strings (copied) */
};

/* slo.c: operand tokens of op's shape (see ops.def); the number of fixed
   operands, -1 for an unknown op. */
int slvm_shape_parse(int op, char *kinds, char *classes, int max, int *variadic);
/* slo.c: checks one instruction's operands (not label targets) against its
   row; proto for CALL/DSOCALL (NULL: skip argument checks). 0 or -1 + err. */
int slvm_check_insn(const slvm_reg *regs, uint32_t nregs, uint32_t nstrings, int op,
                    const uint32_t *ops, int nops, const slvm_proto *proto, int in_init,
                    char *err, size_t errlen);

/* slo.c: global reads/writes (bit sets) of one instruction, explicit and
   implicit; ORed into *rd / *wr. */
void slvm_insn_globals(const slvm_reg *regs, uint32_t nregs, int op, const uint32_t *ops,
                       int nops, const slvm_proto *proto, uint32_t *rd, uint32_t *wr);

/* line of pc ("file:line" into buf); "" when unknown */
void slvm_pc_line(const slvm_shader *sh, uint32_t pc, char *buf, size_t len);

/* dso.c */
struct slvm_dso_lib;
int slvm_dso_resolve(slvm_shader *sh, slvm_call *c, const char *searchpath, char *err, size_t errlen);
void slvm_dso_free(struct slvm_dso_lib *libs);
void slvm_dso_call(slvm_exec *ex, const slvm_call *c, slvm_val *ret, const slvm_val *args, int nargs);

#endif
