/* t_fail: a run-time error (array index out of range) (test_shade.c). */
surface
t_fail(float k = 5;)
{
    float a[2] = {1, 2};
    Ci = a[k];
    Oi = 1;
}
