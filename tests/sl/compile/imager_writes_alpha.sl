// compile
// An imager may set alpha: RI Spec 3.2's standard background imager ends with `alpha = 1`
// (BMRT's background.sl the same).
imager imager_writes_alpha(color bgcolor = 1)
{
    Ci += (1 - alpha) * bgcolor;
    Oi = 1;
    alpha = 1;
}
