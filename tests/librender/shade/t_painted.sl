/* t_painted: paintedplastic with texture(name, s, t) spelt out: the implicit form of the
   standard shader reads s, t without listing them in its globals (shade_balls.c). */
surface
t_painted(float Ka = 1;
          float Kd = .5;
          float Ks = .5;
          float roughness = .1;
          color specularcolor = 1;
          string texturename = "";)
{
    normal Nf = faceforward(N, I);
    vector V = -normalize(I);
    color Ct = Cs;

    if (texturename != "")
        Ct *= color texture(texturename, s, t);
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf))
          + specularcolor * Ks * specular(Nf, V, roughness));
}
