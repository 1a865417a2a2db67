"""High-precision reference values for src/stats/distributions.rs where R is
not usable as the reference, written to tests/fixtures/distributions_mpmath.json.

Run from the crate root:  python3 tests/reference/distributions_mpmath.py

Uses mpmath at 40 significant digits. Covers
* t tails for df > 4e5, where R's pt switches to a normal approximation;
* points where R's pbeta (TOMS 708) is inaccurate (pf(50, 31.98, 10000));
* t quantiles for df < 1 and in the far tails of small df, where R's qt is
  approximate (see tests/reference/distributions.R);
* F quantiles in the far lower tail for a large df1.
Quantiles are found by bisection and the Illinois method on ln(q), independently
of any double-precision code.
"""

import json
import os

import mpmath as mp

mp.mp.dps = 40
HALF = mp.mpf(1) / 2


def beta_lower(a, b, ln_odds):
    """I_x(a, b) with ln(x / (1 - x)) = ln_odds, by tanh-sinh quadrature of
    the beta density in the logit variable u (t = 1/(1 + e^-u),
    dt = t (1 - t) du). The tail away from the mode is integrated, with
    u = u_x - w / c where c is the slope of the log density at u_x (or the
    inverse width of the peak), so that the integrand decays like e^-w.
    mpmath's betainc fails to converge for the large parameters needed here."""
    a, b, ux = mp.mpf(a), mp.mpf(b), mp.mpf(ln_odds)
    if ux > mp.log(a / b):
        return 1 - beta_lower(b, a, -ux)
    ln_beta = mp.loggamma(a) + mp.loggamma(b) - mp.loggamma(a + b)

    def ln_g(u):
        # ln t = -ln(1 + e^-u), ln(1 - t) = -ln(1 + e^u)
        return -a * mp.log1p(mp.e ** -u) - b * mp.log1p(mp.e ** u) - ln_beta

    tx = 1 / (1 + mp.e ** -ux)
    c = max(abs(a * (1 - tx) - b * tx), mp.sqrt(a * b / (a + b)))
    g0 = ln_g(ux)
    val = mp.quad(lambda w: mp.e ** (ln_g(ux - w / c) - g0), [0, 1, 4, 16, 64, mp.inf])
    return mp.e ** g0 * val / c


def beta_upper(a, b, ln_odds):
    """1 - I_x(a, b), integrated directly (see beta_lower)."""
    return beta_lower(b, a, -mp.mpf(ln_odds))


def t_sf(t, df):
    t, df = mp.mpf(t), mp.mpf(df)
    # P(T > t) = I_x(df/2, 1/2) / 2, x = df/(df + t^2), odds x/(1-x) = df/t^2, for t > 0
    v = beta_lower(df / 2, HALF, mp.log(df / (t * t))) / 2
    return v if t > 0 else 1 - v


def f_sf(f, d1, d2):
    f, d1, d2 = mp.mpf(f), mp.mpf(d1), mp.mpf(d2)
    return beta_upper(d1 / 2, d2 / 2, mp.log(d1 * f / d2))


def f_cdf(f, d1, d2):
    f, d1, d2 = mp.mpf(f), mp.mpf(d1), mp.mpf(d2)
    return beta_lower(d1 / 2, d2 / 2, mp.log(d1 * f / d2))


def bisect_log(fun, target, lo, hi, increasing):
    """Root of fun(q) = target for q in [lo, hi]: bisection on ln q down to
    a bracket of width 1, then the Illinois method on ln fun(q) - ln target
    (bracketing, superlinear) to 1e-30."""
    a, b = mp.log(lo), mp.log(hi)
    while b - a > 1:
        m = (a + b) / 2
        if (fun(mp.e ** m) > target) == increasing:
            b = m
        else:
            a = m
    ln_t = mp.log(target)
    g = lambda u: mp.log(fun(mp.e ** u)) - ln_t
    u = mp.findroot(g, (a, b), solver="illinois", tol=mp.mpf(10) ** -60, maxsteps=200)
    return mp.e ** u


def t_quantile(p, df):
    p = mp.mpf(p)
    pp = p if p < HALF else 1 - p  # exact: p is a double
    s = bisect_log(lambda s: t_sf(s, df), pp, mp.mpf("1e-300"), mp.mpf("1e300"), increasing=False)
    return -s if p < HALF else s


def f_quantile(p, d1, d2):
    p = mp.mpf(p)
    if p <= HALF:
        return bisect_log(lambda f: f_cdf(f, d1, d2), p, mp.mpf("1e-300"), mp.mpf("1e300"), increasing=True)
    return bisect_log(lambda f: f_sf(f, d1, d2), 1 - p, mp.mpf("1e-300"), mp.mpf("1e300"), increasing=False)


def f64(x):
    return float(x)


t_p = []
for df in [5e5, 1e6, 1e7, 1e9]:
    for t in [-30.0, -5.0, -2.0, -0.5, 0.5, 1.0, 1.96, 2.0, 3.0, 5.0, 10.0, 20.0, 30.0, 37.0]:
        t_p.append({"t": t, "df": df, "sf": f64(t_sf(t, df)), "cdf": f64(t_sf(-t, df))})

f_p = []
for f, d1, d2 in [(50.0, 31.98, 10000.0), (1.64, 200.0, 100000.0), (1.2, 1500.0, 100000.0),
                  (3.0, 1500.0, 10000.0), (1.05, 3000.0, 3000.0), (0.9, 20000.0, 50000.0),
                  (4.0, 2.0, 1e6), (1.5, 64.0, 100000.0)]:
    f_p.append({"f": f, "df1": d1, "df2": d2, "sf": f64(f_sf(f, d1, d2)), "cdf": f64(f_cdf(f, d1, d2))})

t_q = []
for df in [0.5, 0.8, 1.5, 2.28, 3.0]:
    for p in [1e-300, 1e-200, 1e-100, 1e-30, 1e-10, 1e-4, 0.01, 0.3, 0.7, 0.99, 0.9999, 1 - 1e-6, 1 - 1e-10]:
        q = t_quantile(p, df)
        if abs(q) < mp.mpf("1e300") * 0.999:
            t_q.append({"p": p, "df": df, "q": f64(q)})

f_q = []
for d1, d2 in [(1500.0, 1.0), (1500.0, 10.0), (1500.0, 31.98), (200.0, 100000.0), (0.7, 1.0)]:
    for p in [1e-300, 1e-200, 1e-50, 1e-5, 0.5, 0.95, 1 - 1e-8]:
        q = f_quantile(p, d1, d2)
        if mp.mpf("1e-299") < q < mp.mpf("1e299"):
            f_q.append({"p": p, "df1": d1, "df2": d2, "q": f64(q)})

out = {
    "generated_by": "tests/reference/distributions_mpmath.py",
    "mpmath_version": mp.__version__,
    "t_p": t_p,
    "f_p": f_p,
    "t_q": t_q,
    "f_q": f_q,
}
here = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(here, "..", "fixtures", "distributions_mpmath.json"), "w") as fh:
    json.dump(out, fh, indent=0)
    fh.write("\n")
print({k: len(v) for k, v in out.items() if isinstance(v, list)})
