/* t_msgsurf: what the lights send and what the displacement shader left (test_shade.c). */
surface
t_msgsurf(float Kd = 0.25;
          output varying color lit = 0;
          output varying float li = -1;
          output varying float dispamt = -1;)
{
    color sum = 0;
    float got = -1;
    illuminance(P) {
        sum += Cl;
        float x = 0;
        if (lightsource("intensity", x) == 1)
            got = x;
    }
    lit = sum;
    li = got;
    float d = -1;
    if (displacement("amount", d) == 1)
        dispamt = d;
    Ci = sum;
    Oi = 1;
}
