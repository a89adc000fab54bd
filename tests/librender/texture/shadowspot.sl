/* shadowspot: spotlight (RI Spec 3.2 Appendix A) whose light is cut by a shadow map:
   Cl *= 1 - shadow(shadowname, Ps, "samples", samples, "blur", blur, "bias", bias). */
light
shadowspot(float intensity = 1;
           color lightcolor = 1;
           point from = point "shader" (0, 0, 0);
           point to = point "shader" (0, 0, 1);
           float coneangle = radians(30);
           float conedeltaangle = radians(5);
           float beamdistribution = 2;
           string shadowname = "";
           float samples = 16;
           float blur = 0;
           float bias = 0.01;)
{
    uniform vector A = normalize(to - from);
    uniform float cosoutside = cos(coneangle);
    uniform float cosinside = cos(coneangle - conedeltaangle);
    float atten, cosangle;

    illuminate(from, A, coneangle) {
        cosangle = (L . A) / length(L);
        atten = pow(cosangle, beamdistribution) / (L . L);
        atten *= smoothstep(cosoutside, cosinside, cosangle);
        if (shadowname != "")
            atten *= 1 - shadow(shadowname, Ps, "samples", samples, "blur", blur, "bias", bias);
        Cl = atten * intensity * lightcolor;
    }
}
