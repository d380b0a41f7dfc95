# Chebyshev interpolation of P(z) = (atan(sqrt z)/sqrt z - 1)/z on [0, (sqrt2-1)^2],
# at 60 digits; prints the monomial coefficients rounded to double.
import mpmath as mp
mp.mp.dps = 60
zmax = (mp.sqrt(2) - 1) ** 2
def P(z):
    if z == 0:
        return mp.mpf(-1) / 3
    r = mp.sqrt(z)
    return (mp.atan(r) / r - 1) / z
import sys
deg = int(sys.argv[1])
nodes = [zmax / 2 * (1 - mp.cos(mp.pi * (k + mp.mpf(1) / 2) / (deg + 1))) for k in range(deg + 1)]
A = mp.matrix([[z ** j for j in range(deg + 1)] for z in nodes])
b = mp.matrix([P(z) for z in nodes])
c = mp.lu_solve(A, b)
coefs = [float(c[j]) for j in range(deg + 1)]
import math, random
worst = 0.0
random.seed(1)
for i in range(20000):
    t = random.uniform(-0.41421356, 0.41421356) if i % 2 else 10 ** random.uniform(-8, math.log10(0.4142))
    z = t * t
    p = 0.0
    for a in reversed(coefs):
        p = p * z + a
    v = t + t * z * p
    exact = mp.atan(mp.mpf(t))
    err = abs((mp.mpf(v) - exact) / exact) / 2.0 ** -52
    worst = max(worst, float(err))
print("deg", deg, "worst ulp", worst)
for a in coefs:
    print(repr(a))
