/* t_query: attribute() and option() answers, as uniform output variables (test_shade.c). */
surface
t_query(output uniform float rate = -1;
        output uniform float sides = -1;
        output uniform float tint = -1;
        output uniform float xres = -1;
        output uniform float far = -1;
        output uniform float dbound = -1;
        output uniform float missing = -1;
        output uniform float useropt = -1;)
{
    uniform float r = 0;
    if (attribute("ShadingRate", r) == 1)
        rate = r;
    if (attribute("Sides", r) == 1)
        sides = r;
    uniform color c = 0;
    if (attribute("user:tint", c) == 1)
        tint = comp(c, 1);
    uniform float f[3];
    if (option("Format", f) == 1)
        xres = f[0];
    uniform float clip[2];
    if (option("Clipping", clip) == 1)
        far = clip[1];
    if (attribute("displacementbound:sphere", r) == 1)
        dbound = r;
    missing = attribute("user:nosuch", r);
    if (option("user:quality", r) == 1)
        useropt = r;
    Ci = 1;
    Oi = 1;
}
