// Uniform variables changed inside varying control flow, as real shaders do (BMRT's
// noises.h sums octaves with `uniform float i, amp` in a loop whose condition `fw < 1` is
// varying; glass.sl runs `uniform float i` loops inside `if (kr > 0.001)`).  Every point
// still in the loop sees the same counter and amplitude, so the result is per point:
// fw = u, then 2 (fw + 0.1) each octave: u = 0 runs 3 octaves (0.2, 0.6, 1.4: 1.75),
// 0.25 two (1.5), 0.5 and 0.75 one (1), 1 none (0).  The inner loop runs only where u > 0.4: 1+2+3 = 6.
// run: -g 5 1 --print Ci
// expect-each: (v1, {0: 1.75, 0.25: 1.5, 0.5: 1, 0.75: 1, 1: 0}[v1], 6 if v1 > 0.4 else 0)
surface uniform_counter_varying_loop(float n = 3)
{
    uniform float i, amp = 1;
    float sum = 0, fw = u;
    for (i = 0; i < 8 && fw < 1; i += 1) {
        sum += amp;
        amp *= 0.5;
        fw = 2 * (fw + 0.1);
    }
    float acc = 0;
    if (u > 0.4) {
        uniform float j;
        for (j = 1; j <= n; j += 1)
            acc += j;
    }
    Ci = color(u, sum, acc);
}
