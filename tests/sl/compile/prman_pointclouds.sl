// compile
// PRMan's point-cloud calls as the point-based GI examples write them: bake3d with
// "name", value pairs, texture3d reading into a variable ("name", output pairs).
surface prman_pointclouds(string ptc = "")
{
    normal Nn = normalize(N);
    color rad = 0;
    if (ptc != "") {
        bake3d(ptc, "", P, Nn, "_area", area(P), "_radiosity", Cs, "interpolate", 1);
        if (texture3d(ptc, P, Nn, "_radiosity", rad) == 0)
            rad = Cs;
    }
    Ci = rad * diffuse(Nn);
}
