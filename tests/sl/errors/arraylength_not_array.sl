// arraylength() takes an array.
surface t()
{
    float x = 1;
    Ci = arraylength(x);
}
// expect error: 5:10: arraylength takes one array
