/* t_disp: moves P along N by Km u (a slope along u), recomputes N (test_shade.c). */
displacement
t_disp(float Km = 0.5;
       output varying float amount = 0;)
{
    amount = Km * u;
    P += amount * normalize(N);
    N = calculatenormal(P);
}
