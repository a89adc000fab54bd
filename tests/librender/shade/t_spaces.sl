/* t_spaces: P in the named spaces, as output variables (test_shade.c). */
surface
t_spaces(output varying point pw = 0;
         output varying point po = 0;
         output varying point psh = 0;
         output varying point pm = 0;
         output varying point pr = 0;
         output varying point pn = 0;)
{
    pw = transform("world", P);
    po = transform("object", P);
    psh = transform("shader", P);
    pm = transform("mine", P);
    pr = transform("raster", P);
    pn = transform("NDC", P);
    Ci = 1;
    Oi = 1;
}
