// random() becomes uniform only when nothing else in the value varies: times u it is a
// varying value, which a uniform cannot hold.
surface t()
{
    uniform float r = random() * u;
    Ci = r;
}
// expect error: 5:19: cannot assign a varying value to uniform variable 'r'
