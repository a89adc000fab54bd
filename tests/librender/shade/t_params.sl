/* t_params: parameters given in RIB without declarations, echoed as outputs (test_shade.c). */
surface
t_params(color tint = 0;
         string label = "";
         float arr[2] = {0, 0};
         point p = 0;
         float n = 0;
         output varying color otint = 0;
         output varying float olabel = 0;
         output varying float oarr = 0;
         output varying point op = 0;
         output varying float on = 0;)
{
    otint = tint;
    if (label == "hello")
        olabel = 1;
    oarr = arr[0] + 10 * arr[1];
    op = p;
    on = n;
    Ci = 1;
    Oi = 1;
}
