// compile
// PRMan's hemisphere gathers, as lecture and production shaders call them (with optional
// "name", value pairs, and the older form naming a map first): indirectdiffuse() averages trace() over the hemisphere,
// occlusion() answers 0 until the host can say whether a ray hits.
surface prman_gathers(float samples = 64)
{
    normal Nf = faceforward(normalize(N), I);
    color bounce = indirectdiffuse(P, Nf, samples, "coneangle", PI/3, "maxdist", 100);
    float occ = occlusion(P, Nf, samples);
    occ += occlusion("occl.sm", P, Nf, 0, "blur", 0.01);   /* PRMan 11's shadow-map form */
    Ci = Cs * (1 - occ) * diffuse(Nf) + bounce;
}
