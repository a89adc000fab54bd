/* parse.c — recursive-descent parser: preprocessed tokens -> AST.
 *
 * One function per grammar rule, the rule written above it.  Precedence
 * follows RI Spec 3.2 App. B (see spec/rsl.md §2.1), which is not C's:
 * `.` binds tighter than `*`, `^` sits between `*` and `+`, and a typecast
 * binds to the following unary expression only.
 *
 * Only type words, storage words and statement words are reserved:
 * `light`, `texture`, `incident`... are ordinary identifiers except where a
 * shader type is expected (the start of a top-level definition).
 *
 * Errors: each is reported once at the offending token; the parser then
 * skips to the next `;` or `}` (or, for a missing `;` before a token that
 * begins a new line, just goes on), so one mistake yields one message.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "slc_int.h"

const char *const slc_shader_kinds[6] = {
    "surface", "light", "displacement", "volume", "imager", "transformation",
};

const char *slc_type_name(int ty)
{
    static const char *names[] = {"void", "float", "point", "vector", "normal",
                                  "color", "matrix", "string", "<error>", "triple"};
    return ty >= 0 && ty <= TY_TRIPLE ? names[ty] : "?";
}

typedef struct parser {
    slc_ctx *c;
    slc_tok *t;          /* current token */
    slc_tok *prev;       /* last consumed */
    int depth;           /* expression nesting (bounded) */
    int panic;
    slc_node oom;        /* returned when out of memory (no static state) */
} parser;

/* The current token is s (first character compared inline: the parser asks
   this several times per token at each precedence level). */
static int is(parser *p, const char *s)
{
    const slc_tok *t = p->t;
    return t->len > 0 && t->text[0] == s[0] && slc_tok_is(t, s);
}

static void advance(parser *p)
{
    if (p->t->kind != TK_EOF) {
        p->prev = p->t;
        p->t = p->t->next;
    }
}

static int accept(parser *p, const char *s)
{
    if (is(p, s)) {
        advance(p);
        return 1;
    }
    return 0;
}

static const char *tok_str(parser *p, const slc_tok *t)
{
    if (t->kind == TK_EOF)
        return "end of file";
    return slc_strndup(&p->c->arena, t->text, (size_t)(t->len > 40 ? 40 : t->len));
}

static void error_at(parser *p, slc_pos pos, const char *fmt, const char *a, const char *b)
{
    if (p->panic)
        return;
    p->panic = 1;
    if (p->c->lex_errors)   /* an unterminated string or comment explains it */
        return;
    if (p->t->kind == TK_OTHER && strncmp(fmt, "expected", 8) == 0) {
        slc_error(p->c, p->t->pos, "unexpected character '%s'", tok_str(p, p->t));
        return;
    }
    slc_error(p->c, pos, fmt, a, b);
}

/* The position just after the previous token (for "expected ';'"). */
static slc_pos after_prev(parser *p)
{
    if (!p->prev)
        return p->t->pos;
    slc_pos pos = p->prev->pos;
    /* a token from a macro has the use's position: point at the use */
    if (p->prev->text && pos.line > 0 && pos.col > 0)
        pos.col += p->prev->len;
    return pos;
}

static void expect(parser *p, const char *s, const char *what)
{
    if (accept(p, s))
        return;
    if (strcmp(s, ";") == 0)
        error_at(p, after_prev(p), "expected '%s' %s", s, what);
    else if (*what)
        error_at(p, p->t->pos, "expected '%s' %s", s, what);
    else
        error_at(p, p->t->pos, "expected '%s' before '%s'", s, tok_str(p, p->t));
}

static slc_node *new_node(parser *p, int kind, slc_pos pos)
{
    slc_node *n = slc_alloc(&p->c->arena, sizeof *n);
    if (!n) {
        p->c->stop = 1;
        memset(&p->oom, 0, sizeof p->oom);
        p->oom.kind = N_EMPTY;
        p->oom.type = TY_ERROR;
        return &p->oom;
    }
    n->kind = kind;
    n->pos = pos;
    n->arrlen = -1;
    n->builtin = -1;
    n->channel = -1;
    return n;
}

static const char *ident_name(parser *p, const slc_tok *t)
{
    return slc_strndup(&p->c->arena, t->text, (size_t)t->len);
}

/* type word -> TY_*, else -1 */
static int type_word(const slc_tok *t)
{
    static const char *w[] = {"void", "float", "point", "vector", "normal", "color", "matrix", "string"};
    if (t->kind != TK_IDENT)
        return -1;
    for (int i = 0; i < 8; i++)
        if (slc_tok_is(t, w[i]))
            return i;
    return -1;
}

static int shader_word(const slc_tok *t)
{
    if (t->kind != TK_IDENT)
        return -1;
    for (int i = 0; i < 6; i++)
        if (slc_tok_is(t, slc_shader_kinds[i]))
            return i;
    return -1;
}

static int is_reserved(const slc_tok *t)
{
    /* quick reject: every reserved word starts with one of these letters */
    if (t->kind != TK_IDENT || !strchr("bcefgimnoprsuvw", t->text[0]))
        return 0;
    static const char *w[] = {"uniform", "varying", "output", "extern", "if", "else", "while",
                              "for", "break", "continue", "return", "illuminance", "illuminate",
                              "solar", "gather"};
    if (type_word(t) >= 0)
        return 1;
    for (size_t i = 0; i < sizeof w / sizeof *w; i++)
        if (slc_tok_is(t, w[i]))
            return 1;
    return 0;
}

/* Names users write for types RSL spells differently. */
static const char *type_suggestion(const char *name)
{
    static const char *w[] = {"void", "float", "point", "vector", "normal", "color", "matrix", "string"};
    if (strcmp(name, "int") == 0 || strcmp(name, "double") == 0 || strcmp(name, "bool") == 0 ||
        strcmp(name, "long") == 0 || strcmp(name, "short") == 0 || strcmp(name, "unsigned") == 0)
        return "float";
    if (strcmp(name, "colour") == 0)
        return "color";
    if (strcmp(name, "char") == 0)
        return "string";
    const char *best = NULL;
    int bd = 3;
    for (int i = 0; i < 8; i++) {
        int d = slc_edit_distance(name, w[i]);
        if (d < bd) {
            bd = d;
            best = w[i];
        }
    }
    return best;
}

/* An identifier where a type is expected that looks like one: IDENT IDENT. */
static int looks_like_bad_type(parser *p)
{
    return p->t->kind == TK_IDENT && !is_reserved(p->t) && p->t->next->kind == TK_IDENT &&
           !is_reserved(p->t->next) && !p->t->next->bol && type_suggestion(ident_name(p, p->t)) != NULL;
}

static void report_bad_type(parser *p)
{
    const char *name = ident_name(p, p->t);
    const char *sug = type_suggestion(name);
    if (strcmp(name, "int") == 0 || strcmp(name, "double") == 0 || strcmp(name, "bool") == 0)
        error_at(p, p->t->pos, "unknown type '%s' (RSL has no integer or boolean type: use '%s')", name, sug);
    else if (sug)
        error_at(p, p->t->pos, "unknown type '%s' (did you mean '%s'?)", name, sug);
    else
        error_at(p, p->t->pos, "unknown type '%s'%s", name, "");
    p->panic = 0;   /* keep parsing the declaration */
    advance(p);
}

static slc_node *expr(parser *p);
static slc_node *assign(parser *p);
static slc_node *unary(parser *p);
static slc_node *statement(parser *p, slc_func *fn);
static slc_func *function_def(parser *p, int kind, int ret, int ret_storage, slc_func *parent);

/* Skips to just after the next ';' or before '}' at this nesting. */
static void recover(parser *p)
{
    int depth = 0;
    while (p->t->kind != TK_EOF) {
        if (depth == 0 && is(p, ";")) {
            advance(p);
            break;
        }
        if (depth == 0 && is(p, "}"))
            break;
        if (is(p, "{") || is(p, "("))
            depth++;
        if ((is(p, "}") || is(p, ")")) && depth > 0)
            depth--;
        advance(p);
    }
    p->panic = 0;
}

/* primary = NUMBER | STRING+ | IDENT | IDENT '(' args ')' | '(' expr ')'
 *         | '(' expr ',' expr ',' expr ')' | '(' expr {',' expr}x16 ')'
 * postfix = primary { '[' expr ']' } */
static slc_node *primary(parser *p)
{
    slc_tok *t = p->t;
    slc_node *n;
    if (t->kind == TK_NUM) {
        advance(p);
        n = new_node(p, N_NUM, t->pos);
        n->num = t->num;
    } else if (t->kind == TK_STR) {
        n = new_node(p, N_STR, t->pos);
        /* adjacent literals concatenate */
        size_t len = 0;
        for (slc_tok *u = t; u->kind == TK_STR; u = u->next)
            len += (size_t)u->slen;
        char *buf = slc_alloc(&p->c->arena, len + 1);
        size_t k = 0;
        while (p->t->kind == TK_STR) {
            if (buf)
                memcpy(buf + k, p->t->str, (size_t)p->t->slen);
            k += (size_t)p->t->slen;
            advance(p);
        }
        n->str = buf ? buf : "";
        n->slen = (int)k;
    } else if (t->kind == TK_IDENT && !is_reserved(t)) {
        advance(p);
        if (is(p, "(")) {
            n = new_node(p, N_CALL, t->pos);
            n->str = ident_name(p, t);
            advance(p);
            slc_node head = {0}, *cur = &head;
            if (!is(p, ")")) {
                do {
                    cur = cur->next = assign(p);
                    n->nlist++;
                } while (accept(p, ","));
            }
            expect(p, ")", "after the function's arguments");
            n->list = head.next;
        } else {
            n = new_node(p, N_VAR, t->pos);
            n->str = ident_name(p, t);
        }
    } else if (is(p, "(") && type_word(t->next) > 0 && slc_tok_is(t->next->next, ")")) {
        /* (float) x: a C cast */
        error_at(p, t->pos, "C-style casts are not RSL: write '%s x' (no parentheses)%s",
                 slc_strndup(&p->c->arena, t->next->text, (size_t)t->next->len), "");
        advance(p);
        advance(p);
        advance(p);
        n = unary(p);
        n->type = TY_ERROR;
        return n;
    } else if (is(p, "(")) {
        advance(p);
        slc_node *first = expr(p);
        if (is(p, ",")) {
            slc_node head = {0}, *cur = &head;
            cur = cur->next = first;
            int k = 1;
            while (accept(p, ",")) {
                cur = cur->next = expr(p);
                k++;
            }
            n = new_node(p, k == 16 ? N_MATRIX : N_TRIPLE, t->pos);
            n->list = head.next;
            n->nlist = k;
            if (k != 3 && k != 16) {
                char count[16];
                snprintf(count, sizeof count, "%d", k);
                error_at(p, t->pos, "a parenthesised list must have 3 (point, color...) or 16 (matrix) values, not %s%s",
                         count, "");
            }
        } else {
            n = first;
        }
        expect(p, ")", "to close '('");
    } else if (t->kind == TK_OTHER) {
        if (t->len > 0 && t->text[0] == '\'')
            error_at(p, t->pos, "character constants are not RSL: use a string \"...\"%s%s", "", "");
        else
            error_at(p, t->pos, "unexpected character '%s'%s", tok_str(p, t), "");
        advance(p);
        n = new_node(p, N_NUM, t->pos);
        n->type = TY_ERROR;
    } else if (t->kind == TK_PPNUM_BAD) {
        error_at(p, t->pos, "malformed number '%s'%s", tok_str(p, t), "");
        advance(p);
        n = new_node(p, N_NUM, t->pos);
        n->type = TY_ERROR;
    } else {
        error_at(p, t->pos, "expected an expression before '%s'%s", tok_str(p, t), "");
        n = new_node(p, N_NUM, t->pos);
        n->type = TY_ERROR;
        return n;
    }
    while (is(p, "[")) {
        slc_pos pos = p->t->pos;
        advance(p);
        slc_node *ix = new_node(p, N_INDEX, pos);
        ix->a = n;
        ix->b = expr(p);
        expect(p, "]", "");
        n = ix;
    }
    if (is(p, "++") || is(p, "--"))
        error_at(p, p->t->pos, "'%s' is not an RSL operator (write 'x %s 1')", tok_str(p, p->t),
                 is(p, "++") ? "+=" : "-=");
    if (is(p, "++") || is(p, "--"))
        advance(p);
    return n;
}

/* unary = ('-' | '!' ) unary | type [STRING] unary | postfix */
static slc_node *unary(parser *p)
{
    slc_tok *t = p->t;
    if (++p->depth > 400) {
        error_at(p, t->pos, "expression nested too deeply%s%s", "", "");
        p->c->stop = 1;
        p->depth--;
        slc_node *n = new_node(p, N_NUM, t->pos);
        n->type = TY_ERROR;
        while (p->t->kind != TK_EOF)
            advance(p);
        return n;
    }
    slc_node *n;
    if (is(p, "-") || is(p, "!")) {
        advance(p);
        n = new_node(p, t->text[0] == '-' ? N_NEG : N_NOT, t->pos);
        n->a = unary(p);
    } else if (is(p, "+")) {
        advance(p);   /* unary plus: harmless, accepted */
        n = unary(p);
    } else if (is(p, "++") || is(p, "--")) {
        error_at(p, t->pos, "'%s' is not an RSL operator (write 'x %s 1')", tok_str(p, t), t->text[0] == '+' ? "+=" : "-=");
        advance(p);
        n = unary(p);
    } else if (type_word(t) > 0) {
        advance(p);
        n = new_node(p, N_CAST, t->pos);
        n->op = type_word(t);
        if (p->t->kind == TK_STR) {
            n->str = p->t->str;
            advance(p);
        }
        n->a = unary(p);
    } else {
        n = primary(p);
    }
    p->depth--;
    return n;
}

static slc_node *binary(parser *p, int kind, int op, slc_tok *t, slc_node *a, slc_node *b)
{
    slc_node *n = new_node(p, kind, t->pos);
    n->op = op;
    n->a = a;
    n->b = b;
    return n;
}

/* dot = unary { '.' unary } */
static slc_node *dot(parser *p)
{
    slc_node *n = unary(p);
    while (is(p, ".")) {
        slc_tok *t = p->t;
        advance(p);
        n = binary(p, N_BIN, OP_DOT, t, n, unary(p));
    }
    return n;
}

/* mul = dot { ('*' | '/') dot }   ('%' is reported: not RSL) */
static slc_node *mul(parser *p)
{
    slc_node *n = dot(p);
    for (;;) {
        slc_tok *t = p->t;
        if (is(p, "*") || is(p, "/")) {
            advance(p);
            n = binary(p, N_BIN, t->text[0] == '*' ? OP_MUL : OP_DIV, t, n, dot(p));
        } else if (is(p, "%")) {
            if (!p->panic && !p->c->lex_errors)
                slc_error(p->c, t->pos, "'%%' is not an RSL operator (there are no integers): use mod(a, b)");
            advance(p);
            n = binary(p, N_BIN, OP_MOD, t, n, dot(p));
        } else {
            return n;
        }
    }
}

/* cross = mul { '^' mul } */
static slc_node *cross(parser *p)
{
    slc_node *n = mul(p);
    while (is(p, "^")) {
        slc_tok *t = p->t;
        advance(p);
        n = binary(p, N_BIN, OP_CROSS, t, n, mul(p));
    }
    return n;
}

/* add = cross { ('+' | '-') cross } */
static slc_node *add(parser *p)
{
    slc_node *n = cross(p);
    while (is(p, "+") || is(p, "-")) {
        slc_tok *t = p->t;
        advance(p);
        n = binary(p, N_BIN, t->text[0] == '+' ? OP_ADD : OP_SUB, t, n, cross(p));
    }
    return n;
}

/* relation = add { ('<' | '<=' | '>' | '>=' | '==' | '!=') add } */
static slc_node *relation(parser *p)
{
    slc_node *n = add(p);
    for (;;) {
        slc_tok *t = p->t;
        int op = is(p, "<") ? OP_LT : is(p, "<=") ? OP_LE : is(p, ">") ? OP_GT : is(p, ">=") ? OP_GE
               : is(p, "==") ? OP_EQ : is(p, "!=") ? OP_NE : 0;
        if (!op) {
            if (is(p, "&") || is(p, "|") || is(p, "<<") || is(p, ">>")) {
                error_at(p, t->pos, "RSL has no bitwise operator '%s'%s", tok_str(p, t),
                         (is(p, "&") || is(p, "|")) ? " (did you mean '&&' or '||'?)" : "");
                advance(p);
                add(p);
                continue;
            }
            return n;
        }
        advance(p);
        n = binary(p, N_BIN, op, t, n, add(p));
    }
}

/* and = relation { '&&' relation } ; or = and { '||' and } */
static slc_node *and_expr(parser *p)
{
    slc_node *n = relation(p);
    while (is(p, "&&")) {
        slc_tok *t = p->t;
        advance(p);
        n = binary(p, N_AND, 0, t, n, relation(p));
    }
    return n;
}

static slc_node *or_expr(parser *p)
{
    slc_node *n = and_expr(p);
    while (is(p, "||")) {
        slc_tok *t = p->t;
        advance(p);
        n = binary(p, N_OR, 0, t, n, and_expr(p));
    }
    return n;
}

/* cond = or [ '?' assign ':' cond ] */
static slc_node *cond_expr(parser *p)
{
    slc_node *n = or_expr(p);
    if (is(p, "?")) {
        slc_tok *t = p->t;
        advance(p);
        slc_node *q = new_node(p, N_COND, t->pos);
        q->a = n;
        q->b = assign(p);
        expect(p, ":", "");
        q->c = cond_expr(p);
        return q;
    }
    return n;
}

/* assign = cond [ ('=' | '+=' | '-=' | '*=' | '/=') assign ] */
static slc_node *assign(parser *p)
{
    slc_node *n = cond_expr(p);
    slc_tok *t = p->t;
    int op = is(p, "=") ? OP_NONE : is(p, "+=") ? OP_ADD : is(p, "-=") ? OP_SUB
           : is(p, "*=") ? OP_MUL : is(p, "/=") ? OP_DIV : is(p, "%=") ? OP_MOD : -1;
    if (op < 0)
        return n;
    advance(p);
    if (n->kind != N_VAR && !(n->kind == N_INDEX && n->a->kind == N_VAR))
        error_at(p, t->pos, "the left side of '%s' must be a variable or an array element%s",
                 tok_str(p, t), "");
    slc_node *a = new_node(p, N_ASSIGN, t->pos);
    a->op = op;
    a->a = n;
    a->b = assign(p);
    return a;
}

static slc_node *expr(parser *p) { return assign(p); }

/* Reads `= expr` or `= { expr, ... }` after a declared name. */
static void initializer(parser *p, slc_var *v)
{
    if (!is(p, "="))
        return;
    v->init_pos = p->t->pos;
    advance(p);
    if (is(p, "{")) {
        v->init_pos = p->t->pos;
        advance(p);
        slc_node head = {0}, *cur = &head;
        if (!is(p, "}"))
            do {
                cur = cur->next = assign(p);
                v->ninit++;
            } while (accept(p, ",") && !is(p, "}"));
        expect(p, "}", "");
        v->init_list = head.next;
    } else {
        v->init = assign(p);
    }
}

/* def = IDENT [ '[' [NUMBER] ']' ] [ initializer ] */
static slc_var *def_expr(parser *p, int type, int storage, int output, int ext)
{
    slc_tok *t = p->t;
    if (t->kind != TK_IDENT || is_reserved(t)) {
        error_at(p, t->pos, "expected a name before '%s'%s", tok_str(p, t), "");
        return NULL;
    }
    advance(p);
    slc_var *v = slc_alloc(&p->c->arena, sizeof *v);
    if (!v) {
        p->c->stop = 1;
        return NULL;
    }
    v->name = ident_name(p, t);
    v->pos = t->pos;
    v->type = type;
    v->storage = storage;
    v->is_output = output;
    v->is_extern = ext;
    v->arrlen = -1;
    v->reg = -1;
    if (is(p, "[")) {
        slc_pos bpos = p->t->pos;
        advance(p);
        v->arrlen = 0;
        if (p->t->kind == TK_NUM) {
            double d = p->t->num;
            if (d < 1 || d > 65536 || d != (int)d)
                error_at(p, p->t->pos, "array length must be a whole number from 1 to 65536%s%s", "", "");
            else
                v->arrlen = (int)d;
            advance(p);
        } else if (!is(p, "]")) {
            error_at(p, bpos, "array size must be a constant%s%s", "", "");
            assign(p);
            p->panic = 0;
        }
        expect(p, "]", "");
    }
    initializer(p, v);
    return v;
}

/* storage words and type: ['output'] ['uniform'|'varying'] type.  Returns
   the type or -1 (nothing type-like here); TY_ERROR after a bad type word. */
static int decl_spec(parser *p, int *storage, int *output, int *ext)
{
    *storage = 0;
    *output = *ext = 0;
    for (;;) {
        if (accept(p, "output")) {
            *output = 1;
        } else if (accept(p, "extern")) {
            *ext = 1;
        } else if (accept(p, "uniform")) {
            *storage = 1;
        } else if (accept(p, "varying")) {
            *storage = 2;
        } else {
            break;
        }
    }
    int ty = type_word(p->t);
    if (ty >= 0) {
        advance(p);
        return ty;
    }
    if (p->t->kind == TK_IDENT && !is_reserved(p->t) && (p->t->next->kind == TK_IDENT) &&
        (*storage || *output || *ext || looks_like_bad_type(p))) {
        report_bad_type(p);
        return TY_ERROR;
    }
    if (*storage || *output || *ext) {
        error_at(p, p->t->pos, "expected a type before '%s'%s", tok_str(p, p->t), "");
        return TY_ERROR;
    }
    return -1;
}

/* formals = group { ';' { ';' } group } [';'] ; group = decl_spec def { ',' def }
   Extra ';' are empty groups: a macro that ends in ';' used as `ALLAOV;` (PRMan
   accepts them). */
static slc_var *formals(parser *p, int *count)
{
    slc_var head = {0}, *cur = &head;
    *count = 0;
    if (is(p, "void") && slc_tok_is(p->t->next, ")")) {   /* f(void): no parameters (C habit) */
        advance(p);
        return NULL;
    }
    while (!is(p, ")") && p->t->kind != TK_EOF && !p->c->stop) {
        if (*count > 0 && accept(p, ";"))
            continue;
        int storage, output, ext;
        int ty = decl_spec(p, &storage, &output, &ext);
        if (ty < 0) {
            error_at(p, p->t->pos, "expected a parameter type before '%s'%s", tok_str(p, p->t), "");
            break;
        }
        if (ty == TY_VOID)
            error_at(p, p->prev->pos, "a parameter cannot be void%s%s", "", "");
        do {
            slc_var *v = def_expr(p, ty, storage, output, ext);
            if (!v)
                break;
            v->is_param = 1;
            cur = cur->next = v;
            ++*count;
            /* C style "float a, float b": a type after ',' starts a group */
            if (is(p, ",") && (type_word(p->t->next) >= 0 || slc_tok_is(p->t->next, "output") ||
                               slc_tok_is(p->t->next, "uniform") || slc_tok_is(p->t->next, "varying"))) {
                advance(p);
                goto next_group;
            }
        } while (accept(p, ","));
        if (p->panic)
            break;
        if (!accept(p, ";"))
            break;
    next_group:;
    }
    if (p->panic) {
        /* skip to the ')' */
        int depth = 0;
        while (p->t->kind != TK_EOF && !(depth == 0 && is(p, ")"))) {
            if (is(p, "("))
                depth++;
            if (is(p, ")"))
                depth--;
            if (is(p, "{") && depth == 0)
                break;
            advance(p);
        }
        p->panic = 0;
    }
    return head.next;
}

/* block = '{' { statement } '}' */
static slc_node *block(parser *p, slc_func *fn)
{
    slc_node *b = new_node(p, N_BLOCK, p->t->pos);
    if (!accept(p, "{")) {
        error_at(p, p->t->pos, "expected '{' before '%s'%s", tok_str(p, p->t), "");
        return b;
    }
    slc_node head = {0}, *cur = &head;
    while (!is(p, "}") && p->t->kind != TK_EOF && !p->c->stop) {
        slc_tok *before = p->t;
        slc_node *s = statement(p, fn);
        if (p->panic)
            recover(p);
        if (s)
            cur = cur->next = s;
        if (p->t == before)   /* no progress: skip the token */
            advance(p);
    }
    if (!accept(p, "}"))
        error_at(p, p->t->pos, "expected '}'%s%s", p->t->kind == TK_EOF ? " at end of file (a '{' is not closed)" : "", "");
    b->list = head.next;
    return b;
}

/* end of a simple statement: ';' */
static void end_stmt(parser *p)
{
    if (accept(p, ";"))
        return;
    if (p->panic)
        return;
    if (p->t->kind == TK_OTHER || p->c->lex_errors) {
        error_at(p, p->t->pos, "expected ';'%s%s", "", "");
        return;
    }
    slc_error(p->c, after_prev(p), "expected ';' after %s", p->prev && p->prev->kind == TK_PUNCT && slc_tok_is(p->prev, ")") ? "statement" : "expression");
    /* A missing ';' at the end of a line: go on with the next line. */
    if (p->t->bol || is(p, "}"))
        return;
    p->panic = 1;
}

/* declaration = ['extern'] [storage] type def {',' def} ';'
 *             | [storage] type IDENT '(' formals ')' block   (nested function) */
static slc_node *declaration(parser *p, slc_func *fn, int ty, int storage, int output, int ext, slc_pos pos)
{
    if (p->t->kind == TK_IDENT && slc_tok_is(p->t->next, "(") && !is_reserved(p->t)) {
        slc_node *n = new_node(p, N_FUNCDEF, pos);
        n->func = function_def(p, SH_FUNCTION, ty, storage, fn);
        return n;
    }
    slc_node *n = new_node(p, N_DECL, pos);
    slc_var head = {0}, *cur = &head;
    if (ty == TY_VOID)
        error_at(p, pos, "a variable cannot be void%s%s", "", "");
    if (output)
        error_at(p, pos, "'output' is only for parameters%s%s", "", "");
    do {
        slc_var *v = def_expr(p, ty, storage, output, ext);
        if (!v)
            break;
        cur = cur->next = v;
    } while (accept(p, ","));
    n->vars = head.next;
    end_stmt(p);
    return n;
}

static slc_node *stmt_body(parser *p, slc_func *fn)
{
    slc_node *s = statement(p, fn);
    if (p->panic)
        recover(p);
    return s ? s : new_node(p, N_EMPTY, p->t->pos);
}

/* paren_args = '(' [expr {',' expr}] ')' for the light statements */
static int paren_args(parser *p, slc_node **list)
{
    slc_node head = {0}, *cur = &head;
    int n = 0;
    expect(p, "(", "");
    if (!is(p, ")"))
        do {
            cur = cur->next = expr(p);
            n++;
        } while (accept(p, ","));
    expect(p, ")", "after the arguments");
    *list = head.next;
    return n;
}

/* statement = block | declaration | 'if' '(' expr ')' statement ['else' statement]
 *   | 'while' '(' expr ')' statement | 'for' '(' expr ';' expr ';' expr ')' statement
 *   | ('break'|'continue') [NUMBER] ';' | 'return' [expr] ';'
 *   | ('illuminance'|'illuminate'|'solar') '(' args ')' statement
 *   | 'gather' '(' args ')' statement ['else' statement] | expr ';' | ';' */
static slc_node *statement1(parser *p, slc_func *fn);

/* Bounds the nesting of statements (hostile input cannot exhaust the stack). */
static slc_node *statement(parser *p, slc_func *fn)
{
    if (++p->depth > 400) {
        error_at(p, p->t->pos, "statements nested too deeply%s%s", "", "");
        p->c->stop = 1;
        while (p->t->kind != TK_EOF)
            advance(p);
        p->depth--;
        return NULL;
    }
    slc_node *s = statement1(p, fn);
    p->depth--;
    return s;
}

static slc_node *statement1(parser *p, slc_func *fn)
{
    slc_tok *t = p->t;
    slc_pos pos = t->pos;
    if (is(p, "{"))
        return block(p, fn);
    if (accept(p, ";"))
        return new_node(p, N_EMPTY, pos);
    if (is(p, "if")) {
        advance(p);
        slc_node *n = new_node(p, N_IF, pos);
        expect(p, "(", "");
        n->a = expr(p);
        expect(p, ")", "after the condition");
        if (p->panic)
            return n;
        n->b = stmt_body(p, fn);
        if (accept(p, "else"))
            n->c = stmt_body(p, fn);
        return n;
    }
    if (is(p, "while")) {
        advance(p);
        slc_node *n = new_node(p, N_WHILE, pos);
        expect(p, "(", "");
        n->b = expr(p);
        expect(p, ")", "after the condition");
        if (p->panic)
            return n;
        n->d = stmt_body(p, fn);
        return n;
    }
    if (is(p, "for")) {
        advance(p);
        slc_node *n = new_node(p, N_FOR, pos);
        expect(p, "(", "");
        if (type_word(p->t) > 0 || (looks_like_bad_type(p) && p->t->next->next && slc_tok_is(p->t->next->next, "="))) {
            error_at(p, p->t->pos, "a declaration is not allowed in 'for' (declare the loop variable before the loop)%s%s", "", "");
            return n;
        }
        if (!is(p, ";"))
            n->a = expr(p);
        expect(p, ";", "after the loop's initialisation");
        if (!is(p, ";"))
            n->b = expr(p);
        expect(p, ";", "after the loop's condition");
        if (!is(p, ")"))
            n->c = expr(p);
        expect(p, ")", "after the loop's step");
        if (p->panic)
            return n;
        n->d = stmt_body(p, fn);
        return n;
    }
    if (is(p, "break") || is(p, "continue")) {
        advance(p);
        slc_node *n = new_node(p, t->text[0] == 'b' ? N_BREAK : N_CONTINUE, pos);
        n->num = 1;
        if (p->t->kind == TK_NUM) {
            n->num = p->t->num;
            if (n->num < 1 || n->num != (int)n->num || n->num > 64)
                error_at(p, p->t->pos, "the level of '%s' must be a whole number >= 1%s", tok_str(p, t), "");
            advance(p);
        }
        end_stmt(p);
        return n;
    }
    if (is(p, "return")) {
        advance(p);
        slc_node *n = new_node(p, N_RETURN, pos);
        if (!is(p, ";"))
            n->a = expr(p);
        end_stmt(p);
        return n;
    }
    if (is(p, "illuminance") || is(p, "illuminate") || is(p, "solar")) {
        advance(p);
        slc_node *n = new_node(p, slc_tok_is(t, "illuminance") ? N_ILLUMINANCE : t->text[0] == 's' ? N_SOLAR : N_ILLUMINATE, pos);
        n->nlist = paren_args(p, &n->list);
        if (p->panic)
            return n;
        n->d = stmt_body(p, fn);
        return n;
    }
    if (is(p, "gather")) {
        advance(p);
        slc_node *n = new_node(p, N_GATHER, pos);
        n->nlist = paren_args(p, &n->list);
        if (p->panic)
            return n;
        n->d = stmt_body(p, fn);
        if (accept(p, "else"))
            n->c = stmt_body(p, fn);
        return n;
    }
    if (is(p, "else")) {
        error_at(p, pos, "unexpected 'else' (no 'if' before it)%s%s", "", "");
        advance(p);
        return NULL;
    }
    int storage, output, ext;
    int ty = decl_spec(p, &storage, &output, &ext);
    if (ty >= 0)
        return declaration(p, fn, ty, storage, output, ext, pos);
    /* a function without a return type: name '(' ... ')' '{' */
    slc_node *n = new_node(p, N_EXPR, pos);
    n->a = expr(p);
    if (!p->panic && is(p, "{") && n->a->kind == N_CALL) {
        error_at(p, pos, "a function definition needs a return type (void, float...)%s%s", "", "");
        return n;
    }
    end_stmt(p);
    return n;
}

/* function_def = IDENT '(' formals ')' block  (after kind / return type) */
static slc_func *function_def(parser *p, int kind, int ret, int ret_storage, slc_func *parent)
{
    slc_func *f = slc_alloc(&p->c->arena, sizeof *f);
    if (!f) {
        p->c->stop = 1;
        return NULL;
    }
    f->kind = kind;
    f->ret = ret;
    f->ret_storage = ret_storage;
    f->parent = parent;
    slc_tok *t = p->t;
    if (t->kind != TK_IDENT || is_reserved(t)) {
        error_at(p, t->pos, "expected a name before '%s'%s", tok_str(p, t), "");
        f->name = "?";
        f->pos = t->pos;
    } else {
        f->name = ident_name(p, t);
        f->pos = t->pos;
        advance(p);
    }
    expect(p, "(", "");
    if (!p->panic) {
        f->params = formals(p, &f->nparams);
        expect(p, ")", "after the parameters");
    }
    if (p->panic) {
        /* go to the body */
        while (p->t->kind != TK_EOF && !is(p, "{"))
            advance(p);
        p->panic = 0;
    }
    for (slc_var *v = f->params; v; v = v->next)
        v->owner = f;
    f->body = block(p, f);
    p->panic = 0;
    return f;
}

/* file = { shader_def | function_def } */
slc_ast *slc_parse(slc_ctx *c, slc_tok *toks)
{
    slc_ast *ast = slc_alloc(&c->arena, sizeof *ast);
    if (!ast || !toks)
        return ast;
    parser P, *p = &P;
    memset(&P, 0, sizeof P);
    P.c = c;
    P.t = toks;
    slc_func head = {0}, *cur = &head;
    while (p->t->kind != TK_EOF && !c->stop) {
        slc_tok *start = p->t;
        int sk = shader_word(p->t);
        slc_func *f = NULL;
        if (sk >= 0 && p->t->next->kind == TK_IDENT) {
            advance(p);
            f = function_def(p, sk, TY_VOID, 0, NULL);
        } else if (p->t->kind == TK_IDENT && !is_reserved(p->t) && p->t->next->kind == TK_IDENT &&
                   slc_tok_is(p->t->next->next, "(")) {
            /* "surfce t(" or "Color f(": an unknown type or shader type */
            const char *name = ident_name(p, p->t);
            const char *best = type_suggestion(name);
            int bd = best ? slc_edit_distance(name, best) : 99, kind = SH_FUNCTION;
            for (int i = 0; i < 6; i++) {
                int d = slc_edit_distance(name, slc_shader_kinds[i]);
                if (d < bd && d <= 4) {
                    bd = d;
                    best = slc_shader_kinds[i];
                    kind = i;
                }
            }
            if (best)
                error_at(p, p->t->pos, "unknown type '%s' (did you mean '%s'?)", name, best);
            else
                error_at(p, p->t->pos, "unknown type '%s'%s", name, "");
            p->panic = 0;
            advance(p);
            f = function_def(p, kind, kind == SH_FUNCTION ? TY_ERROR : TY_VOID, 0, NULL);
        } else {
            int storage, output, ext;
            int ty = decl_spec(p, &storage, &output, &ext);
            if (ty >= 0 && p->t->kind == TK_IDENT && slc_tok_is(p->t->next, "(")) {
                f = function_def(p, SH_FUNCTION, ty, storage, NULL);
            } else if (ty < 0 && p->t->kind == TK_IDENT && slc_tok_is(p->t->next, "(")) {
                f = function_def(p, SH_FUNCTION, TY_VOID, 0, NULL);
            } else {
                if (ty >= 0)
                    error_at(p, start->pos, "only shaders and functions may appear at the top level (a variable here is not RSL)%s%s", "", "");
                else
                    error_at(p, p->t->pos, "expected a shader or function definition before '%s'%s", tok_str(p, p->t), "");
                recover(p);
                if (is(p, "}"))
                    advance(p);
            }
        }
        if (f)
            cur = cur->next = f;
        if (p->t == start)
            advance(p);
        p->panic = 0;
    }
    ast->items = head.next;
    return ast;
}
