/* t_msglight: a light that reads the surface's Kd through surface() (test_shade.c). */
light
t_msglight(float intensity = 1;)
{
    float kd = -1;
    if (surface("Kd", kd) == 0)
        kd = -2;
    solar(vector(0, 0, 1), 0)
        Cl = kd * intensity;
}
