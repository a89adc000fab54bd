// PRMan's arraylength(): the size of a fixed-size array (a constant here), also of a
// shader parameter array, usable as a loop bound: 5 and 1 + 2 + 3.
// run: -g 2 1 --print Ci
// expect-each: (5, 6, v1 * 0)
surface arraylength_run(float w[3] = {1, 2, 3})
{
    float a[5];
    uniform float i, sum = 0;
    for (i = 0; i < arraylength(w); i += 1)
        sum += w[i];
    Ci = color(arraylength(a), sum, 0);
}
