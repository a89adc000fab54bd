/* txplane: a matte surface coloured by a texture read at (s, t) with the filter region of
   the grid's s, t differences (texture(name, s, t)). */
surface
txplane(float Ka = 1;
        float Kd = 0.8;
        string texturename = "";)
{
    normal Nf = faceforward(normalize(N), I);
    color Ct = Cs;
    if (texturename != "")
        Ct = color texture(texturename, s, t);
    Oi = Os;
    Ci = Os * Ct * (Ka * ambient() + Kd * diffuse(Nf));
}
