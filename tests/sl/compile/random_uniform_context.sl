// compile
// random() stored into a uniform takes one number per grid (Aqsis's randgrid colours each
// grid so): the uniform context decides, as in PRMan.  Elsewhere it is varying.
surface random_uniform_context()
{
    uniform color c;
    c = color(random(), random(), random());
    uniform float jitter = 2 * random() - 1;
    uniform float acc = 0;
    acc += random();
    float per_point = random();
    Ci = c * (jitter + acc) + per_point;
}
