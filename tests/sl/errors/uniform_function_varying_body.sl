// A function whose body reads a varying global gives a varying value even from uniform
// arguments: it cannot initialise a uniform.
float f(float x)
{
    return x * u;
}
surface t()
{
    uniform float a = f(1);
    Ci = a;
}
// expect error: 9:19: cannot assign a varying value to uniform variable 'a'
