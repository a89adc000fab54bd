// compile
// sloinfo: "Oa" "output parameter varying color"
// A macro holding whole parameter declarations, each ended by ';', used as `OUTS;`: the
// list then has an empty group (';;'), which PRMan's compiler accepts.  A leading ';'
// is still an error (formals_grammar.sl has the grammar proper).
#define OUTS \
    output varying color Oa = 0; \
    output varying color Ob = 0;
surface formals_empty_groups(float Kd = 1; OUTS; float Ks = 0.5;;)
{
    Oa = Kd;
    Ob = Ks;
    Ci = Oa + Ob;
}
