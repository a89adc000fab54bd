// A user function called with uniform arguments gives a uniform value when nothing in its
// body varies by itself (functions are inlined per call): PSshapes.h's
// `uniform float area = tri_area(p1, p2, p3)`.  The same function still runs per point
// where its arguments vary.  a = 2 * 1.5 / 2 = 1.5, b = 1.5 * 2 + 1 = 4; c = the area of
// (P, (1,0,1), (0,1,1)) per point: P = (u - .5, .5 - v, 1) on slrun's plane, so the
// cross product is (0, 0, 1 - x - y) and c = |1 - (u - .5) - (.5 - v)| / 2 = |1 - u + v| / 2.
// run: -g 3 3 --print Ci --print Oi
// expect-each 1e-5: (v1, 5.5, abs(1 - v1 + v4) / 2, v4, 0, 0)
float tri_area(point p1, p2, p3)
{
    return length((p2 - p1) ^ (p3 - p1)) / 2;
}
float scaled(float x)
{
    float y = x * 2;
    if (x > 1)
        y = y + 1;
    return y;
}
surface uniform_function_instance(float k = 1.5)
{
    uniform float a = tri_area(point(0, 0, 0), point(2, 0, 0), point(0, k, 0));
    uniform float b = scaled(k);
    float c = tri_area(P, point(1, 0, 1), point(0, 1, 1));
    Ci = color(u, a + b, c);
    Oi = color(v, 0, 0);
}
