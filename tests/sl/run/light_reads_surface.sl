// Message passing from a light to the surface (spec/rsl.md §8.8): the light's Cl is the
// surface's Kd, so matte (Ka = 0) at the plane's centre gives Kd * Kd * cos = 0.25 * 0.25 = 0.0625.
// (slrun answers surface() messages from the shader being shaded.)
// source: shaders/matte.sl
// run: -g 3 3 --geometry plane -p Ka=0 -p Kd=0.25 --light tests/sl/lights/reads_surface_light.sl --print Ci
// expect: 1 1 0.0625 0.0625 0.0625
