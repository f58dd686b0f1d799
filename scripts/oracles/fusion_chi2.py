#!/usr/bin/python3
"""Oracle values for src/fusion/kalman_test.cpp: chi-square quantiles and the regularised
lower incomplete gamma function from SciPy (Debian python3-scipy). Run: /usr/bin/python3 $0"""
from scipy.stats import chi2
from scipy.special import gammainc

for p, d in [(0.99, 1), (0.95, 2), (0.999, 3), (0.9999, 3), (0.5, 10), (0.9999, 1)]:
    print("chi2.ppf", p, d, repr(chi2.ppf(p, d)))
for a, x in [(0.5, 0.1), (1.5, 3.0), (5, 2.0), (2.5, 20.0)]:
    print("gammainc", a, x, repr(gammainc(a, x)))
