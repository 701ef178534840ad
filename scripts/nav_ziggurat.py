#!/usr/bin/env python3
"""Writes fleet/nav_ziggurat.h: the layer table of the ziggurat normal generator (fleet_nav.c's
shoal_nav_normal), Marsaglia & Tsang, "The Ziggurat Method for Generating Random Variables",
J. Stat. Software 5(8), 2000: 256 layers of equal area v under f(x) = exp(-x^2/2), the base
layer's edge r and v as published there (r = 3.6541528853610088, v = 0.00492867323399).
  x_0 = v / f(r), x_1 = r, x_{i+1} = f^-1(f(x_i) + v / x_i), x_256 = 0; f_i = f(x_i), f_256 = 1.
Run from the repository root: python3 scripts/nav_ziggurat.py (the numbers are exact hex
doubles, so every build reads the same bits; tests/fleet/test_nav_normal.c checks the areas)."""
import math

N = 256
R = 3.6541528853610088
V = 4.92867323399e-3


def f(x):
    return math.exp(-0.5 * x * x)


x = [0.0] * (N + 1)
x[0] = V / f(R)
x[1] = R
for i in range(1, N - 1):
    x[i + 1] = math.sqrt(-2.0 * math.log(V / x[i] + f(x[i])))
fx = [f(t) for t in x]
fx[N] = 1.0


def emit(name, arr, what):
    rows = ["    " + ", ".join(a.hex() for a in arr[k:k + 3]) + "," for k in range(0, len(arr), 3)]
    return ("/* %s */\n// clang-format off\nstatic const double %s[SHOAL_ZIG_LAYERS + 1] = {\n%s\n};\n"
            "// clang-format on\n" % (what, name, "\n".join(rows)))


with open("fleet/nav_ziggurat.h", "w") as out:
    out.write("""/* nav_ziggurat.h — the layer table of the ziggurat normal generator (fleet_nav.c,
 * shoal_nav_normal). Written by scripts/nav_ziggurat.py: do not edit by hand.
 * Marsaglia & Tsang, J. Stat. Software 5(8), 2000: 256 layers of equal area v = 0.00492867323399
 * under f(x) = exp(-x^2/2), base edge r = 3.6541528853610088;
 *   x_0 = v / f(r), x_1 = r, x_{i+1} = f^-1(f(x_i) + v / x_i), x_256 = 0, f_i = f(x_i), f_256 = 1.
 * Layer i >= 1 is the box |x| < x_i between heights f_i and f_{i+1}; layer 0 the box |x| < x_0
 * below f(r), whose part beyond r stands for the tail. */
#ifndef SHOAL_NAV_ZIGGURAT_H
#define SHOAL_NAV_ZIGGURAT_H

#define SHOAL_ZIG_LAYERS 256
#define SHOAL_ZIG_R 3.6541528853610088
#define SHOAL_ZIG_V 4.92867323399e-3

""")
    out.write(emit("shoal_zig_x", x, "x_i, the layers' half-widths (decreasing)"))
    out.write("\n")
    out.write(emit("shoal_zig_f", fx, "f_i = f(x_i) = exp(-x_i^2 / 2)"))
    out.write("\n#endif\n")
