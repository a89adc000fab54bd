// compile
// RI Spec 3.2 §14.2 (and the lecture: "Only one return statement allowed") allows one
// return per function; later PRMan versions and real shaders use early returns, so slc
// compiles them (and runs them right: run/early_return.sl) with a warning naming the rule.
float f(float x)
{
    if (x > 0.5)
        return 1;
    return 0;
}
surface t()
{
    Ci = f(u);
}
// expect warning: 9:5: more than one return in function 'f'
