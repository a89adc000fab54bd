/* bi_table.c — the VM's builtin table, expanded from builtins.def, and the
 * lookup the loader uses to resolve a call's prototype text.
 *
 * Host rows (BI_HOST) point at slvm-core's bi_host.c; until that file is
 * built (SLVM_HAVE_HOST_BUILTINS) they resolve to a row with a NULL
 * function, which the loader reports as "builtin not available".
 */
#include "bi.h"

#include <stdio.h>

#ifdef SLVM_HAVE_HOST_BUILTINS
#define BI_HOST(p, fn, fl) { p, fn, fl },
#else
#define BI_HOST(p, fn, fl) { p, NULL, fl },
#endif
#define BI(p, fn, fl) { p, fn, fl },
static const slvm_builtin table[] = {
#include "slvm/builtins.def"
};

const slvm_builtin *slvm_builtin_table(int *count)
{
    if (count)
        *count = (int)(sizeof table / sizeof table[0]);
    return table;
}

const slvm_builtin *slvm_builtin_find(const char *proto)
{
    slvm_proto p;
    char canon[512];
    size_t i;
    if (!proto)
        return NULL;
    /* Fast path: the text is already canonical (slc writes it so). */
    for (i = 0; i < sizeof table / sizeof table[0]; i++)
        if (strcmp(table[i].proto, proto) == 0)
            return &table[i];
    if (slvm_proto_parse(proto, &p, NULL, 0) != 0)
        return NULL;
    if (slvm_proto_format(&p, canon, sizeof canon) >= (int)sizeof canon)
        return NULL;
    for (i = 0; i < sizeof table / sizeof table[0]; i++)
        if (strcmp(table[i].proto, canon) == 0)
            return &table[i];
    return NULL;
}

/* Globals a builtin reads beyond its arguments (bits of slvm_global), so
   the .slo's "globals read" set makes the renderer compute them: the
   derivative family steps by du/dv (u/v where du is 0), calculatenormal
   and faceforward's 2-argument form read Ng (and N as a fallback), the
   lighting functions read what illuminance reads, random() seeds from P. */
uint32_t slvm_builtin_implicit_reads(const char *proto)
{
    slvm_proto p;
    uint32_t r = 0;
    const uint32_t steps = (1u << SLVM_G_DU) | (1u << SLVM_G_DV) | (1u << SLVM_G_U) | (1u << SLVM_G_V);
    if (!proto || slvm_proto_parse(proto, &p, NULL, 0) != 0)
        return 0;
    if (strcmp(p.name, "Du") == 0 || strcmp(p.name, "Dv") == 0 || strcmp(p.name, "filterstep") == 0)
        r |= steps;
    if (strcmp(p.name, "calculatenormal") == 0)
        r |= steps | (1u << SLVM_G_NG) | (1u << SLVM_G_N);
    if (strcmp(p.name, "faceforward") == 0 && p.nargs == 2)
        r |= 1u << SLVM_G_NG;
    if (strcmp(p.name, "ambient") == 0 || strcmp(p.name, "diffuse") == 0 ||
        strcmp(p.name, "specular") == 0 || strcmp(p.name, "phong") == 0)
        r |= (1u << SLVM_G_P) | (1u << SLVM_G_N) | (1u << SLVM_G_L) | (1u << SLVM_G_CL);
    if (strcmp(p.name, "random") == 0)
        r |= 1u << SLVM_G_P;
    return r;
}
