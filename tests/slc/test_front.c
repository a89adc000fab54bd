/* Front-end tests: preprocessor and lexer positions, parse errors and each
   semantic error with its exact message and position (file:line:col). */
#include <slvm/slvm.h>
#include "testutil.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "slc.h"

typedef struct diags {
    char text[16384];
    size_t n;
    int errors, warnings;
} diags;

static void collect(void *ud, const slc_diag *d)
{
    diags *g = ud;
    size_t l = strlen(d->text);
    if (g->n + l < sizeof g->text) {
        memcpy(g->text + g->n, d->text, l + 1);
        g->n += l;
    }
    if (d->severity == SLC_ERROR)
        g->errors++;
    else if (d->severity == SLC_WARNING)
        g->warnings++;
}

/* Compiles src as "t.sl"; returns the number of errors, diagnostics in *g. */
static int compile(const char *src, diags *g, const slc_options *o)
{
    memset(g, 0, sizeof *g);
    slc_result *r = slc_compile(src, strlen(src), "t.sl", o, collect, g);
    assert_non_null(r);
    int e = slc_result_errors(r);
    if (e)
        assert_int_equal(slc_result_count(r), 0);   /* nothing produced on errors */
    slc_result_destroy(r);
    return e;
}

/* The diagnostics must contain the line `want` (a prefix of one line). */
static void expect_line(const diags *g, const char *want)
{
    const char *p = g->text;
    size_t wl = strlen(want);
    while (*p) {
        if (strncmp(p, want, wl) == 0)
            return;
        p = strchr(p, '\n');
        if (!p)
            break;
        p++;
    }
    fail_msg("expected a line starting \"%s\" in:\n%s", want, g->text);
}

#define EXPECT_ERROR(src, msg)                 \
    do {                                       \
        diags g_;                              \
        assert_true(compile(src, &g_, NULL) > 0); \
        expect_line(&g_, msg);                 \
    } while (0)

#define EXPECT_ONE_ERROR(src, msg)             \
    do {                                       \
        diags g_;                              \
        assert_int_equal(compile(src, &g_, NULL), 1); \
        expect_line(&g_, msg);                 \
    } while (0)

static void test_caret(void **state)
{
    (void)state;
    diags g;
    assert_int_equal(compile("surface t()\n{\n    Ci = Cz;\n}\n", &g, NULL), 1);
    assert_string_equal(g.text, "t.sl:3:10: error: unknown variable 'Cz' (did you mean 'Cs'?)\n"
                                "    Ci = Cz;\n"
                                "         ^\n");
}

static void test_seed_dent(void **state)
{
    (void)state;
    const char *dent =
        "surface\n"
        "dent( float Ks=.4, Kd=.5, Ka=.1, roughness=.25, dent=.4 )\n"
        "{\n"
        "    float turbulence;\n"
        "    point NE, V;\n"
        "    float I, freq;\n"
        "    V = transform(\"shader\",P);\n"
        "    turbulence = 0; freq = 1.0;\n"
        "    for( i=0; i<6; i+= 1 ) {\n"
        "        turbulence += 1/freq * abs( 0.5 - noise( 4*freq*V ) );\n"
        "        freq *= 2;\n"
        "    }\n"
        "    NF = faceforward( normalize( calculateNormal(P), I ), I );\n"
        "}\n";
    diags g;
    assert_int_equal(compile(dent, &g, NULL), 4);
    assert_int_equal(g.warnings, 1);
    expect_line(&g, "t.sl:6:11: warning: declaration of 'I' shadows the global variable 'I'");
    expect_line(&g, "t.sl:9:10: error: unknown variable 'i'");
    expect_line(&g, "t.sl:13:5: error: unknown variable 'NF' (did you mean 'NE'?)");
    expect_line(&g, "t.sl:13:34: error: unknown function 'calculateNormal' (did you mean 'calculatenormal'?)");
    expect_line(&g, "t.sl:13:23: error: no matching call to 'normalize'");
}

static void test_seed_brick(void **state)
{
    (void)state;
    const char *brick =
        "#define BMWIDTH (0.25 + 0.01)\n"
        "surface brick (\n"
        "    uniform Color Cbrick = color (0.5, 0.15, 0.1);\n"
        "    uniform color Cmortar = color (0.5, 0.5, 0.5))\n"
        "{\n"
        "    float row = t / 0.09;\n"
        "    if ( row % 2 == 0 ) Ci = (BMWIDTH/2);\n"
        "    color Ct = Cbrick;\n"
        "    if (s < 0.01)\n"
        "        Ct = Cmortar\n"
        "    Ci = Ct;\n"
        "}\n";
    diags g;
    assert_int_equal(compile(brick, &g, NULL), 3);
    expect_line(&g, "t.sl:3:13: error: unknown type 'Color' (did you mean 'color'?)");
    expect_line(&g, "t.sl:7:14: error: '%' is not an RSL operator");
    expect_line(&g, "t.sl:10:21: error: expected ';'");
}

static void test_semantic_messages(void **state)
{
    (void)state;
    EXPECT_ONE_ERROR("surface t() { float a = 1; a = P; }", "t.sl:1:30: error: cannot assign 'point' to 'float'");
    EXPECT_ONE_ERROR("surface t() { color c = P; Ci = c; }", "t.sl:1:23: error: cannot assign 'point' to 'color'");
    EXPECT_ONE_ERROR("surface t() { Ng = N; }", "t.sl:1:15: error: cannot assign to read-only variable 'Ng' in a surface shader");
    EXPECT_ONE_ERROR("displacement t() { P += N; Ci = 1; }", "t.sl:1:28: error: unknown variable 'Ci'");
    EXPECT_ONE_ERROR("surface t(float Kd = 1) { Kd = 2; }", "t.sl:1:27: error: cannot assign to read-only variable 'Kd'");
    EXPECT_ONE_ERROR("surface t() { uniform float x = 0; x = u; }", "t.sl:1:36: error: cannot assign a varying value to uniform variable 'x'");
    EXPECT_ONE_ERROR("surface t(float Kd = u) { Ci = Kd; }", "t.sl:1:17: error: cannot assign a varying value to uniform variable 'Kd'");
    EXPECT_ONE_ERROR("float f(float x) { float y = x; }\nsurface t() { Ci = f(u); }", "t.sl:1:7: error: missing return in function 'f'");
    EXPECT_ONE_ERROR("void f() { return 1; }\nsurface t() { f(); }", "t.sl:1:12: error: return with a value in void function 'f'");
    EXPECT_ONE_ERROR("surface t() { illuminate(P) { Ci = 1; } }", "t.sl:1:15: error: 'illuminate' is only allowed in light shaders");
    EXPECT_ONE_ERROR("surface t() { solar() { Ci = 1; } }", "t.sl:1:15: error: 'solar' is only allowed in light shaders");
    EXPECT_ONE_ERROR("light t() { illuminance(P) { Cl = 1; } }", "t.sl:1:13: error: 'illuminance' is not allowed in light shaders");
    EXPECT_ONE_ERROR("surface t() { illuminance(P) { illuminance(P) { Ci = Cl; } } }", "t.sl:1:32: error: nested 'illuminance'");
    EXPECT_ONE_ERROR("void e() {\n illuminate(P) { Cl = 1; }\n}\nsurface t() { e(); }", "t.sl:2:2: error: 'illuminate' is only allowed in light shaders");
    EXPECT_ONE_ERROR("float f(float n) { return n * f(n - 1); }\nsurface t() { Ci = f(3); }", "t.sl:1:31: error: recursive call to 'f'");
    EXPECT_ONE_ERROR("surface t() { float r; float r; }", "t.sl:1:30: error: redeclaration of 'r'");
    EXPECT_ONE_ERROR("surface t() { break; }", "t.sl:1:15: error: 'break' outside a loop");
    EXPECT_ONE_ERROR("surface t() { while (u > 0) break 2; }", "t.sl:1:29: error: 'break 2' exits more loops than enclose it");
    EXPECT_ONE_ERROR("surface t() { Ci = sin(P); }", "t.sl:1:20: error: no matching call to 'sin'");
    EXPECT_ONE_ERROR("surface t() { Ci = smoothstep(0, 1); }", "t.sl:1:20: error: no matching call to 'smoothstep'");
    EXPECT_ONE_ERROR("surface t() { Ci = P + Cs; }", "t.sl:1:22: error: invalid operands to '+'");
    EXPECT_ONE_ERROR("surface t() { float a = u ^ v; }", "t.sl:1:27: error: invalid operands to '^'");
    EXPECT_ONE_ERROR("surface t() { float a[4] = {1, 2, 3}; }", "t.sl:1:28: error: initializer has 3 values for an array of 4");
    EXPECT_ONE_ERROR("surface t(float Kd) { Ci = Kd; }", "t.sl:1:17: error: parameter 'Kd' has no default value");
    EXPECT_ONE_ERROR("void s(output float x) { x = 1; }\nsurface t() { s(2); }", "t.sl:2:17: error: output argument 'x' of 's' must be a variable");
    EXPECT_ONE_ERROR("surface t() { Ci = nosie(P); }", "t.sl:1:20: error: unknown function 'nosie' (did you mean 'noise'?)");
    EXPECT_ONE_ERROR("surface t() { Ci = os; }", "t.sl:1:20: error: unknown variable 'os' (did you mean 'Os'?)");
    EXPECT_ONE_ERROR("surface t() { Ci = zz; Oi = zz; }", "t.sl:1:20: error: unknown variable 'zz'");
    /* outputs: a varying value cannot land in a uniform variable */
    EXPECT_ERROR("surface t() { uniform float kr, kt; fresnel(normalize(I), normalize(N), 1.5, kr, kt); Ci = kr; }",
                 "t.sl:1:78: error: cannot assign a varying value to uniform variable 'kr'");
    EXPECT_ONE_ERROR("void f(output float y) { y = u; }\nsurface t() { uniform float a = 0; f(a); Ci = a; }",
                     "t.sl:2:38: error: cannot pass uniform variable 'a' as the varying output 'y' of 'f'");
    /* uniform under varying control */
    EXPECT_ONE_ERROR("surface t() { uniform float a = 0; if (u > 0.5) a = 1; Ci = a; }",
                     "t.sl:1:49: error: cannot assign to uniform variable 'a' under a varying condition");
    /* globals a function uses are checked against the shader that calls it */
    EXPECT_ERROR("void paint() { Ci = Cs; }\ndisplacement d() { paint(); P += N; }",
                 "t.sl:1:16: error: unknown variable 'Ci' (displacement shaders have no global 'Ci'; used through 'paint')");
    EXPECT_ONE_ERROR("void bend() { P = Ps; }\nsurface s() { bend(); }",
                     "t.sl:1:19: error: unknown variable 'Ps' (surface shaders have no global 'Ps'; used through 'bend')");
    EXPECT_ONE_ERROR("void bend() { Ng = N; }\nsurface s() { bend(); }",
                     "t.sl:1:15: error: cannot assign to read-only variable 'Ng'");
    EXPECT_ONE_ERROR("void lit() { Cl = 1; }\nsurface s() { lit(); }",
                     "t.sl:1:14: error: cannot assign to read-only variable 'Cl' in a surface shader (through 'lit')");
    /* a loop variable that was never declared */
    EXPECT_ONE_ERROR("surface t() { float s2 = 0; for (k = 0; k < 3; k += 1) s2 += k; Ci = s2; }",
                     "t.sl:1:34: error: unknown variable 'k' (declare the loop variable before the loop: float k;)");
}

static void test_syntax_messages(void **state)
{
    (void)state;
    EXPECT_ONE_ERROR("surface t() {\n float i = 0;\n i++;\n}", "t.sl:3:3: error: '++' is not an RSL operator");
    EXPECT_ONE_ERROR("surface t() {\n Ci = 1 @ 2;\n}", "t.sl:2:9: error: unexpected character '@'");
    EXPECT_ONE_ERROR("surface t() {\n if (u > 0.5\n  Ci = 1;\n}", "t.sl:3:3: error: expected ')'");
    EXPECT_ONE_ERROR("surface t() {\n Ci = 1;\n", "t.sl:3:1: error: expected '}'");
    EXPECT_ONE_ERROR("surface t() {\n int i = 0;\n}", "t.sl:2:2: error: unknown type 'int'");
    EXPECT_ONE_ERROR("surfce t() {\n Ci = 1;\n}", "t.sl:1:1: error: unknown type 'surfce' (did you mean 'surface'?)");
    EXPECT_ONE_ERROR("surface t() {\n Ci = 1; /* open\n}\n", "t.sl:2:10: error: unterminated comment");
    EXPECT_ONE_ERROR("surface t(string n = \"abc)\n{\n}\n", "t.sl:1:22: error: unterminated string");
    EXPECT_ONE_ERROR("surface t() {\n if (u > 0) Ci = 1;\n else Ci = 0;\n else Ci = 2;\n}", "t.sl:4:2: error: unexpected 'else'");
    EXPECT_ONE_ERROR("surface t() {\n float n = 3;\n float a[n];\n}", "t.sl:3:9: error: array size must be a constant");
}

static void test_preprocessor(void **state)
{
    (void)state;
    EXPECT_ONE_ERROR("#defne X 1\nsurface t() { Ci = 1; }", "t.sl:1:1: error: unknown preprocessor directive '#defne'");
    EXPECT_ONE_ERROR("#if 1\nsurface t() { Ci = 1; }\n", "t.sl:1:1: error: unterminated '#if'");
    EXPECT_ONE_ERROR("surface t() { Ci = 1; }\n#else\n", "t.sl:2:1: error: '#else' without '#if'");
    EXPECT_ONE_ERROR("surface t() { Ci = 1; }\n#endif\n", "t.sl:2:1: error: '#endif' without '#if'");
    EXPECT_ONE_ERROR("#ifndef NEEDED\n#error NEEDED must be defined\n#endif\nsurface t() { Ci = 1; }",
                     "t.sl:2:1: error: #error NEEDED must be defined");
    EXPECT_ONE_ERROR("#include \"nothere.h\"\nsurface t() { Ci = 1; }", "t.sl:1:1: error: cannot open include file 'nothere.h'");
    /* a macro's expansion is reported where it is used */
    EXPECT_ONE_ERROR("#define SCALE(x) ((x) * undefined_scale)\nsurface t()\n{\n    Ci = SCALE(u);\n}",
                     "t.sl:4:10: error: unknown variable 'undefined_scale'");
    /* arguments keep their own positions */
    EXPECT_ONE_ERROR("#define ID(x) (x)\nsurface t()\n{\n    Ci = ID(  nope);\n}",
                     "t.sl:4:15: error: unknown variable 'nope'");
    /* #line renumbers the lines after it */
    EXPECT_ONE_ERROR("#line 100 \"other.sl\"\nsurface t() { Ci = nope; }", "other.sl:100:20: error: unknown variable 'nope'");
    /* conditionals, defined(), arithmetic, #elif, #undef, ## and # */
    diags g;
    const char *src =
        "#define A 2\n"
        "#if defined(A) && A * 3 == 6 && !defined B\n"
        "#define OK 1\n"
        "#elif 1\n"
        "#error wrong branch\n"
        "#else\n"
        "#error wrong branch\n"
        "#endif\n"
        "#undef A\n"
        "#ifdef A\n"
        "#error A is undefined\n"
        "#endif\n"
        "#define CAT(a, b) a ## b\n"
        "#define STR(x) #x\n"
        "#define LONG(x) \\\n"
        "    ((x) + \\\n"
        "     1)\n"
        "surface t() {\n"
        "    float CAT(ab, cd) = LONG(OK);\n"
        "    string s = STR(hello world);\n"
        "    if (s == \"hello world\") Ci = abcd;\n"
        "}\n";
    assert_int_equal(compile(src, &g, NULL), 0);
    /* -D / -U */
    slc_options o;
    memset(&o, 0, sizeof o);
    const char *defs[] = {"GAIN=3", "FLAG"};
    o.defines = defs;
    o.n_defines = 2;
    assert_int_equal(compile("#if GAIN != 3 || !FLAG\n#error no\n#endif\nsurface t() { Ci = GAIN; }", &g, &o), 0);
}

static void test_lexer_positions(void **state)
{
    (void)state;
    /* tabs count as one column; the caret line repeats them */
    diags g;
    assert_int_equal(compile("surface t()\n{\n\tCi =\tnope;\n}\n", &g, NULL), 1);
    assert_string_equal(g.text, "t.sl:3:7: error: unknown variable 'nope'\n\tCi =\tnope;\n\t    \t^\n");
    /* comments of both kinds, string escapes, numbers of every shape */
    assert_int_equal(compile("// line\nsurface t() { /* block\n */ float a = 1. + .5 + 1.5e-3 + 2E+4 + 1;\n"
                             " string s = \"a\\tb\\\"c\\101\" \"d\"; Ci = a; }\n", &g, NULL), 0);
}

static void test_keep_going_cap(void **state)
{
    (void)state;
    /* 30 different unknown names: reporting stops at 20 (+ one line saying so) */
    char src[4096] = "surface t() {\n";
    for (int i = 0; i < 30; i++) {
        char line[64];
        snprintf(line, sizeof line, " Ci = unknown%d;\n", i);
        strcat(src, line);
    }
    strcat(src, "}\n");
    diags g;
    compile(src, &g, NULL);
    assert_int_equal(g.errors, 21);
    expect_line(&g, "slc: error: too many errors, stopping");
}

static void test_inline_bound(void **state)
{
    (void)state;
    /* f24 inlines 2^24 bodies: refused cleanly instead of running away */
    char src[8192];
    size_t n = (size_t)snprintf(src, sizeof src, "float f0(float x) { return x + 1; }\n");
    for (int i = 1; i < 25; i++)
        n += (size_t)snprintf(src + n, sizeof src - n, "float f%d(float x) { return f%d(x) + f%d(x * 2); }\n", i, i - 1, i - 1);
    snprintf(src + n, sizeof src - n, "surface t() { Ci = f24(u); }\n");
    diags g;
    assert_int_equal(compile(src, &g, NULL), 1);
    expect_line(&g, "t.sl:3:28: error: the shader is too large once its functions are inlined");
}

static void test_names_not_reserved(void **state)
{
    (void)state;
    diags g;
    /* builtin function and shader-type names are ordinary variable names */
    const char *src =
        "surface t(float light = 1; float texture = 2; float incident = 3) {\n"
        "    float opposite = light + texture + incident;\n"
        "    float surface = opposite, diffuse = 1, displacement = 2, volume = 3, imager = 4;\n"
        "    Ci = surface * diffuse + displacement + volume + imager;\n"
        "}\n";
    assert_int_equal(compile(src, &g, NULL), 0);
}

/* No global state: compilations on several threads at once give the same bytes. */
static const char *thread_src =
    "float f(float x; uniform float n) { float i, r = 0; for (i = 0; i < n; i += 1) r += sin(x * i); return r; }\n"
    "surface t(float K = 2; color tint = color(1, .5, .2)) {\n"
    "  normal Nf = faceforward(normalize(N), I);\n"
    "  float a = f(u * K, 4) + noise(P * 3);\n"
    "  if (a > 0.5) Ci = tint * diffuse(Nf); else Ci = color \"hsv\" (a, 1, 1);\n"
    "}\n";

typedef struct job { unsigned char *bytes; size_t len; int ok; } job;

static void *compile_job(void *arg)
{
    job *j = arg;
    for (int k = 0; k < 20; k++) {
        slc_result *r = slc_compile(thread_src, strlen(thread_src), "t.sl", NULL, NULL, NULL);
        size_t len = 0;
        const unsigned char *b = r ? slc_result_slo(r, 0, &len) : NULL;
        if (!r || slc_result_errors(r) || !b) {
            j->ok = 0;
        } else if (!j->bytes) {
            j->bytes = malloc(len);
            if (j->bytes)
                memcpy(j->bytes, b, len);
            j->len = len;
        } else if (len != j->len || memcmp(b, j->bytes, len) != 0) {
            j->ok = 0;
        }
        slc_result_destroy(r);
    }
    return NULL;
}

static void test_threads(void **state)
{
    (void)state;
    pthread_t th[4];
    job jobs[4];
    memset(jobs, 0, sizeof jobs);
    for (int i = 0; i < 4; i++) {
        jobs[i].ok = 1;
        assert_int_equal(pthread_create(&th[i], NULL, compile_job, &jobs[i]), 0);
    }
    for (int i = 0; i < 4; i++)
        pthread_join(th[i], NULL);
    for (int i = 0; i < 4; i++) {
        assert_true(jobs[i].ok);
        assert_non_null(jobs[i].bytes);
        assert_int_equal(jobs[i].len, jobs[0].len);
        assert_memory_equal(jobs[i].bytes, jobs[0].bytes, jobs[0].len);
    }
    for (int i = 0; i < 4; i++)
        free(jobs[i].bytes);
}

/* texture(name) without coordinates reads s and t: the .slo's read set must say so,
   or a renderer that computes only what is read leaves them 0 (one texel). */
static void test_texture_reads_st(void **state)
{
    (void)state;
    const char *srcs[2] = {
        "surface a(string m = \"x.tx\") { Ci = color texture(m); }",
        "surface b(string m = \"x.tx\") { Ci = color texture(m, u, v); }",
    };
    for (int k = 0; k < 2; k++) {
        slc_result *r = slc_compile(srcs[k], strlen(srcs[k]), "t.sl", NULL, NULL, NULL);
        assert_non_null(r);
        assert_int_equal(slc_result_count(r), 1);
        size_t len = 0;
        const unsigned char *slo = slc_result_slo(r, 0, &len);
        char err[256];
        slvm_shader *sh = slvm_load_memory(slo, len, NULL, err, sizeof err);
        assert_non_null(sh);
        uint32_t st = (1u << SLVM_G_S) | (1u << SLVM_G_T);
        assert_int_equal(slvm_shader_globals_read(sh) & st, k == 0 ? st : 0);
        slvm_shader_destroy(sh);
        slc_result_destroy(r);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_caret),
        cmocka_unit_test(test_seed_dent),
        cmocka_unit_test(test_seed_brick),
        cmocka_unit_test(test_semantic_messages),
        cmocka_unit_test(test_syntax_messages),
        cmocka_unit_test(test_preprocessor),
        cmocka_unit_test(test_lexer_positions),
        cmocka_unit_test(test_keep_going_cap),
        cmocka_unit_test(test_names_not_reserved),
        cmocka_unit_test(test_threads),
        cmocka_unit_test(test_texture_reads_st),
        cmocka_unit_test(test_inline_bound),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
