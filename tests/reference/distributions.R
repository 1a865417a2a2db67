# Reference values for src/stats/distributions.rs, written to
# tests/fixtures/distributions.json.
#
# Run from the crate root:  Rscript tests/reference/distributions.R
#
# Upper tails come from R's lower.tail = FALSE (never 1 - cdf). Points whose
# value is 0, subnormal or below 1e-300 are dropped. Known limits of R that
# shape the grid:
# * pt()/qt() switch to a normal approximation for df > 4e5, so df stays below.
# * qf(p) is computed as (1 / qbeta(p, df2/2, df1/2, upper) - 1) * df2/df1,
#   which cancels when the quantile is small (x = df1 q / (df1 q + df2) < 1/2).
#   There the reference is computed as df2/df1 * x / (1 - x) with
#   x = qbeta(p, df1/2, df2/2), which is well conditioned; above it, qf().

args <- commandArgs(trailingOnly = FALSE)
here <- dirname(normalizePath(sub("^--file=", "", args[grep("^--file=", args)])))
source(file.path(here, "json17.R"))

keep <- function(p) is.finite(p) & p >= 1e-300

# TRUE where an upper tail from R agrees with numerical integration of the
# density over [x, Inf) to 1e-9, or where that check does not apply: tails
# above 1/2 (the integral would have to find the mode) or integrals whose
# error estimate is too large to judge. Used to drop the rare points where R's TOMS 708 pbeta is off
# (pf(50, 31.98, 10000, lower.tail = FALSE) is 2e-5 too large; a 80-digit
# mpmath evaluation agrees with the integral).
confirmed_by_integral <- function(x, tail, density) {
  mapply(function(x, tail) {
    if (tail >= 0.5) return(TRUE)
    r <- tryCatch(integrate(density, x, Inf, rel.tol = 1e-12, abs.tol = 0,
                            subdivisions = 1000L),
                  error = function(e) NULL)
    if (is.null(r) || !(r$abs.error < 1e-11 * r$value)) return(TRUE)
    abs(r$value / tail - 1) < 1e-9
  }, x, tail)
}

# ---- Student's t: pt -------------------------------------------------------
t_dfs <- c(0.5, 1, 1.5, 2, 2.28, 3, 4.7, 5, 7, 10, 14, 22.414, 25.194, 30, 50.5,
           100, 1000, 12345.6, 1e5, 3e5)
t_vals <- c(0, 1e-10, 1e-4, 0.01, 0.1, 0.25, 0.5, 0.9, 1, 1.375, 1.96, 2.1, 2.5, 3,
            4, 5, 7.5, 10, 15, 20, 30, 38, 50, 100, 300, 1e3, 1e4, 1e5, 1e6,
            1e8, 1e10, 1e15, 1e20, 1e30, 1e50, 1e100, 1e150, 1e200, 1e250, 1e300)
t_p <- do.call(rbind, lapply(t_dfs, function(df) {
  do.call(rbind, lapply(c(-rev(t_vals[-1]), t_vals), function(t) {
    data.frame(t = t, df = df,
               cdf = pt(t, df), sf = pt(t, df, lower.tail = FALSE))
  }))
}))
t_p <- t_p[keep(t_p$cdf) & keep(t_p$sf), ]
t_ok <- unlist(lapply(seq_len(nrow(t_p)), function(i) with(t_p[i, ],
  t <= 0 || confirmed_by_integral(t, sf, function(x) dt(x, df)))))
t_p_dropped <- t_p[!t_ok, ]
t_p <- t_p[t_ok, ]

# ---- Student's t: qt -------------------------------------------------------
probs <- c(1e-300, 1e-250, 1e-200, 1e-150, 1e-100, 1e-50, 1e-30, 1e-20, 1e-15,
           1e-10, 1e-8, 1e-6, 1e-5, 1e-4, 0.001, 0.005, 0.01, 0.025, 0.05, 0.1,
           0.2, 0.25, 0.3, 0.4, 0.45, 0.55, 0.6, 0.7, 0.75, 0.8, 0.9, 0.95,
           0.975, 0.99, 0.995, 0.999, 0.9999, 1 - 1e-6, 1 - 1e-10, 1 - 2^-40)
t_q <- do.call(rbind, lapply(t_dfs, function(df) {
  data.frame(p = probs, df = df, q = qt(probs, df))
}))
t_q <- t_q[is.finite(t_q$q) & abs(t_q$q) < 1e300, ]
# R's qt is approximate for df < 1 (bisection to 1e-13 on a scale that loses
# the exact 1 - p) and in the far tails of small df (qt(1e-300, 1.5) is off
# by 1%: pt(qt(1e-300, 1.5), 1.5) = 9.85e-301). Keep the quantiles that R's
# own pt confirms: the implied relative error of q, |pt(q) - p| / (|q| dt(q)),
# must be below 1e-14.
t_q$err <- with(t_q, abs(ifelse(p < 0.5, pt(q, df) - p, pt(q, df, lower.tail = FALSE) - (1 - p))) /
                  (abs(q) * dt(q, df)))
t_dropped <- sum(!(t_q$err < 1e-14))
t_q <- t_q[t_q$err < 1e-14, c("p", "df", "q")]

# ---- F: pf -----------------------------------------------------------------
f_df1 <- c(0.7, 1, 2, 2.28, 3, 5, 7.5, 10, 31.98, 50, 200, 1500)
f_df2 <- c(1, 2.5, 5, 10, 31.98, 42, 100, 1000, 1e4, 1e5)
f_vals <- c(1e-10, 1e-6, 1e-3, 0.01, 0.1, 0.3, 0.5, 0.8, 1, 1.2, 1.64, 2, 3,
            4.97, 7, 10, 20, 50, 100, 300, 1e3, 1e4, 1e6, 1e10, 1e20, 1e50, 1e100,
            1e200, 1e300)
f_p <- do.call(rbind, lapply(f_df1, function(d1) {
  do.call(rbind, lapply(f_df2, function(d2) {
    data.frame(f = f_vals, df1 = d1, df2 = d2,
               cdf = pf(f_vals, d1, d2), sf = pf(f_vals, d1, d2, lower.tail = FALSE))
  }))
}))
f_p <- f_p[keep(f_p$sf), ]
f_ok <- unlist(lapply(seq_len(nrow(f_p)), function(i) with(f_p[i, ],
  confirmed_by_integral(f, sf, function(x) df(x, df1, df2)))))
f_p_dropped <- f_p[!f_ok, ]
f_p <- f_p[f_ok, ]
f_p$cdf[!keep(f_p$cdf)] <- NA  # cdf checked only where it is representable

# ---- F: qf -----------------------------------------------------------------
f_probs <- probs[c(TRUE, FALSE)]  # every other probability keeps the fixture small
f_q <- do.call(rbind, lapply(f_df1, function(d1) {
  do.call(rbind, lapply(f_df2, function(d2) {
    q_upper <- qf(f_probs, d1, d2)
    x <- qbeta(f_probs, d1 / 2, d2 / 2)
    q_lower <- d2 / d1 * x / (1 - x)
    data.frame(p = f_probs, df1 = d1, df2 = d2,
               q = ifelse(x < 0.5, q_lower, q_upper))
  }))
}))
f_q <- f_q[is.finite(f_q$q) & f_q$q > 1e-300 & f_q$q < 1e300, ]
# As for qt: keep the quantiles that R's pf confirms to an implied relative
# error below 1e-14 (|pf(q) - p| / (q df(q))).
f_q$err <- with(f_q, abs(ifelse(p < 0.5, pf(q, df1, df2) - p, pf(q, df1, df2, lower.tail = FALSE) - (1 - p))) /
                  (q * df(q, df1, df2)))
f_dropped <- sum(!(f_q$err < 1e-14))
f_q <- f_q[f_q$err < 1e-14, c("p", "df1", "df2", "q")]

# ---- chi-squared: pchisq ---------------------------------------------------
c_dfs <- c(0.5, 1, 2, 3, 4.5, 5, 10, 20.5, 50, 100, 333.3, 1000, 1e4)
c_vals <- c(1e-10, 1e-5, 0.01, 0.1, 0.5, 1, 2, 3.84, 5, 10, 20, 30, 50, 80, 100,
            150, 200, 300, 500, 700, 1000, 1100, 1300, 1500, 2000, 1e4, 1.1e4, 1.3e4)
c_p <- do.call(rbind, lapply(c_dfs, function(df) {
  data.frame(x = c_vals, df = df, sf = pchisq(c_vals, df, lower.tail = FALSE))
}))
c_p <- c_p[keep(c_p$sf), ]
c_ok <- unlist(lapply(seq_len(nrow(c_p)), function(i) with(c_p[i, ],
  confirmed_by_integral(x, sf, function(u) dchisq(u, df)))))
c_p_dropped <- c_p[!c_ok, ]
c_p <- c_p[c_ok, ]

# ---- standard normal -------------------------------------------------------
z_vals <- c(-37.5, -37, -30, -20, -10, -8, -5, -3, -1.96, -1, -0.5, -1e-3, 0, 1e-3,
            0.5, 1, 1.96, 3, 5, 8)
n_p <- data.frame(x = z_vals, cdf = pnorm(z_vals))
n_p <- n_p[keep(n_p$cdf), ]
n_q <- data.frame(p = probs, q = qnorm(probs))

out <- list(
  generated_by = scalar("tests/reference/distributions.R"),
  r_version = scalar(R.version.string),
  t_p = t_p, t_q = t_q, f_p = f_p[, c("f", "df1", "df2", "sf")],
  f_p_cdf = f_p[!is.na(f_p$cdf), c("f", "df1", "df2", "cdf")],
  f_q = f_q, chisq_p = c_p, normal_p = n_p, normal_q = n_q
)
dir.create(file.path(here, "..", "fixtures"), showWarnings = FALSE)
writeLines(to_json17(out), file.path(here, "..", "fixtures", "distributions.json"))
cat("dropped quantiles: t", t_dropped, "F", f_dropped, "\n")
cat("tail probabilities not confirmed by integration (dropped):\n")
print(t_p_dropped, digits = 17); print(f_p_dropped, digits = 17); print(c_p_dropped, digits = 17)
cat("rows: t_p", nrow(t_p), "t_q", nrow(t_q), "f_p", nrow(f_p), "f_q", nrow(f_q),
    "chisq_p", nrow(c_p), "\n")
