// Inside a loop a uniform may change once per iteration, but a varying if still splits the
// points: the assignment under it is an error (only the loop's own counter is exempt).
surface t()
{
    uniform float i, last = 0;
    for (i = 0; i < 4; i += 1) {
        if (u > i / 4)
            last = i;
    }
    Ci = last;
}
// expect error: 8:13: cannot assign to uniform variable 'last' under a varying condition
