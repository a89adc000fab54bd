/* checks: a checkerboard in (s, t), lit by diffuse: shows each object's
   texture coordinates (tests/preview goldens). */
surface checks(float freq = 4; color c1 = color(0.9, 0.9, 0.85), c2 = color(0.2, 0.3, 0.6))
{
    float a = mod(floor(s * freq) + floor(t * freq), 2);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * mix(c1, c2, a) * (0.15 + 0.85 * diffuse(Nf));
}
