/* t_pv: a primitive variable bound to a varying parameter (test_shade.c). */
surface
t_pv(varying float myvar = 7;
     output varying float seen = 0;)
{
    seen = myvar;
    Ci = myvar;
    Oi = 1;
}
