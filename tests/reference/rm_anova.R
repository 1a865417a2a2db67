# Reference values for the one-way repeated-measures ANOVA with sphericity.
#
# Generates the datasets (fixed seed) and writes tests/fixtures/rm_anova.json with the
# data (n x k matrix, row-major: rows = subjects, columns = levels) and, from R:
#   * afex::aov_ez(id, y, within = "cond", anova_table = list(correction = "none",
#     es = c("ges", "pes"))): F, df, MSE, p, generalized and partial eta^2;
#   * summary() of that object (car::summary.Anova.mlm): Mauchly W and p,
#     Greenhouse-Geisser eps and p, Huynh-Feldt eps (uncapped) and p (eps capped at 1);
#   * stats::aov(y ~ cond + Error(id / cond)): SS_effect, SS_subject, SS_error;
#   * stats::mauchly.test on the multivariate lm, as a second Mauchly reference;
#   * r_hand: the same quantities by hand in R (centred sums, Helmert contrasts,
#     det(), pf(), pchisq()), which stay accurate where car declares a small-scale
#     SSP matrix singular and reports nothing.
# For k = 2 levels, and when the error SSP matrix is singular (n <= k - 1), car / afex
# report no sphericity test and no corrections; those fields are null here.
# Afterwards run tests/reference/rm_anova.py, which adds pingouin values to the file.
#
# Run from the crate root:  Rscript tests/reference/rm_anova.R
suppressMessages({library(jsonlite); library(afex)})
set.seed(20240612)

r4 <- function(x) round(x, 4)
# n x k matrix with level means mu, level sds sd, AR(1) correlation rho and a
# subject random intercept with sd tau.
gen <- function(n, mu, sd = rep(1, length(mu)), rho = 0, tau = 1) {
  k <- length(mu)
  R <- rho^abs(outer(1:k, 1:k, "-"))
  Sig <- diag(sd) %*% R %*% diag(sd)
  Z <- matrix(rnorm(n * k), n, k) %*% chol(Sig)
  r4(sweep(Z, 2, mu, "+") + rnorm(n, 0, tau))
}
cases <- list()
add <- function(name, m) cases[[length(cases) + 1]] <<- list(name = name, n = nrow(m), k = ncol(m), m = m)

add("k2_n10", gen(10, c(0, 0.8)))
add("k2_n60", gen(60, c(1, 1.2), sd = c(1, 2)))
add("k3_n12_compound_symmetric", gen(12, c(0, 0.5, 1), tau = 2))
add("k3_n3_minimal", gen(3, c(0, 1, 2)))
add("k3_n6_spherical_hf_above_1", gen(6, c(0, 0.3, 0.6)))
add("k3_n40_subject_offset_1e5", gen(40, c(0, 0.2, 0.5), tau = 1) + 1e5 * rep(1:40, 3))
add("k4_n15_one_level_large_var", gen(15, c(0, 0.3, 0.6, 0.9), sd = c(1, 1, 1, 5)))
add("k4_n15_ar1_0.9", gen(15, c(0, 0.2, 0.4, 0.6), rho = 0.9))
add("k4_n15_likert_ties", matrix(pmin(7, pmax(1, round(gen(15, c(3.5, 4, 4.5, 4.2), tau = 0.8)))), 15))
add("k4_n30_no_effect", gen(30, c(0, 0, 0, 0), rho = 0.3))
add("k4_n15_huge_effect", gen(15, c(0, 4, 8, 12), sd = c(1, 2, 3, 4)))
add("k5_n5_full_rank_minimal", gen(5, c(0, 1, 0, 1, 2)))
add("k5_n20_ar1_0.8_heteroscedastic", gen(20, c(0, 0.2, 0.3, 0.5, 0.6), sd = c(1, 1.5, 2, 2.5, 3), rho = 0.8))
add("k5_n12_one_level_sd10", gen(12, c(0, 0.5, 1, 1.5, 2), sd = c(1, 1, 10, 1, 1)))
add("k6_n60_spherical", gen(60, c(0, 0.1, 0.2, 0.3, 0.2, 0.1)))
add("k6_n8_nonspherical", gen(8, c(0, 1, 1, 2, 2, 3), sd = c(1, 3, 1, 6, 1, 2), rho = 0.6))
add("k6_n30_ar1_0.95", gen(30, seq(0, 1, length.out = 6), rho = 0.95))
add("k6_n3_singular", gen(3, c(0, 1, 2, 3, 4, 5)))
add("k3_n20_small_scale_1e-4", signif(gen(20, c(1, 1.2, 1.1), sd = c(0.3, 0.3, 0.6)) * 1e-4 + 1e-3, 8))

num <- function(x) if (length(x) == 0 || is.na(x)) NULL else unname(x)

# The same quantities by hand in R, with centred (double-centred residual) sums, R's
# det(), pf() and pchisq(); the Mauchly chi^2 approximation copied from
# car:::summary.Anova.mlm (which uses the number of levels k in its 3 * p term).
by_hand <- function(m) {
  n <- nrow(m); k <- ncol(m); p <- k - 1
  g <- mean(m); rm <- rowMeans(m); cm <- colMeans(m)
  E <- m - outer(rm, rep(1, k)) - outer(rep(1, n), cm - g)
  ss_effect <- n * sum((cm - g)^2); ss_subject <- k * sum((rm - g)^2); ss_error <- sum(E^2)
  df1 <- p; df2 <- (n - 1) * p
  F <- (ss_effect / df1) / (ss_error / df2)
  out <- list(F = F, df1 = df1, df2 = df2, p = pf(F, df1, df2, lower.tail = FALSE),
              mse = ss_error / df2, ss_effect = ss_effect, ss_subject = ss_subject, ss_error = ss_error,
              partial_eta_sq = ss_effect / (ss_effect + ss_error),
              generalized_eta_sq = ss_effect / (ss_effect + ss_subject + ss_error))
  if (k > 2) {
    C <- contr.helmert(k); C <- t(C) / sqrt(colSums(C^2))  # (k-1) x k, orthonormal rows
    Y <- E %*% t(C)
    S <- crossprod(Y) / (n - 1)
    tr <- sum(diag(S))
    gg <- tr^2 / (p * sum(S^2))
    hf <- (n * p * gg - 2) / (p * (n - 1 - p * gg))
    out$eps_gg <- gg; out$eps_hf <- hf
    out$p_gg <- pf(F, gg * df1, gg * df2, lower.tail = FALSE)
    out$p_hf <- pf(F, min(1, hf) * df1, min(1, hf) * df2, lower.tail = FALSE)
    if (n - 1 >= p) {
      nu <- n - 1
      logW <- log(det(S)) - p * log(tr / p)
      rho <- 1 - (2 * p^2 + p + 2) / (6 * p * nu)
      w2 <- (p + 2) * (p - 1) * (p - 2) * (2 * p^3 + 6 * p^2 + 3 * k + 2) / (288 * (nu * p * rho)^2)
      z <- -nu * rho * logW
      f <- p * (p + 1) / 2 - 1
      P1 <- pchisq(z, f, lower.tail = FALSE); P2 <- pchisq(z, f + 4, lower.tail = FALSE)
      out$mauchly_w <- exp(logW); out$mauchly_p <- P1 + w2 * (P2 - P1)
    }
  }
  out
}

expected <- function(m) {
  n <- nrow(m); k <- ncol(m)
  d <- data.frame(id = factor(rep(1:n, k)), cond = factor(rep(1:k, each = n)), y = as.vector(m))
  a <- suppressWarnings(suppressMessages(aov_ez("id", "y", d, within = "cond",
          anova_table = list(correction = "none", es = c("ges", "pes")))))
  at <- a$anova_table
  s <- suppressWarnings(summary(a))
  sph <- s$sphericity.tests; adj <- s$pval.adjustments
  has_sph <- !is.null(sph) && "cond" %in% rownames(sph)
  has_adj <- !is.null(adj) && "cond" %in% rownames(adj) && !is.na(adj["cond", "GG eps"])
  av <- summary(aov(y ~ cond + Error(id / cond), data = d))
  w <- av[["Error: id:cond"]][[1]]
  mst <- if (k > 2 && n > k - 1) mauchly.test(lm(m ~ 1), X = ~1) else NULL
  list(
    F = at[["F"]][1], df1 = at[["num Df"]][1], df2 = at[["den Df"]][1], p = at[["Pr(>F)"]][1],
    mse = at[["MSE"]][1], generalized_eta_sq = at[["ges"]][1], partial_eta_sq = at[["pes"]][1],
    aov_F = w[["F value"]][1], aov_p = w[["Pr(>F)"]][1],
    ss_effect = w[["Sum Sq"]][1], ss_subject = av[["Error: id"]][[1]][["Sum Sq"]][1], ss_error = w[["Sum Sq"]][2],
    mauchly_w = if (has_sph) num(sph["cond", "Test statistic"]), mauchly_p = if (has_sph) num(sph["cond", "p-value"]),
    eps_gg = if (has_adj) num(adj["cond", "GG eps"]), p_gg = if (has_adj) num(adj["cond", "Pr(>F[GG])"]),
    eps_hf = if (has_adj) num(adj["cond", "HF eps"]), p_hf = if (has_adj) num(adj["cond", "Pr(>F[HF])"]),
    stats_mauchly = if (!is.null(mst)) list(mauchly_w = num(mst$statistic), mauchly_p = num(mst$p.value)))
}

# Largest relative difference between the afex/car/aov values and the hand values.
max_rel_diff <- function(r, h) {
  keys <- setdiff(intersect(names(h), names(r)), "stats_mauchly")
  keys <- keys[!sapply(keys, function(key) is.null(r[[key]]) || is.null(h[[key]]))]
  max(sapply(keys, function(key) abs(r[[key]] - h[[key]]) / max(abs(h[[key]]), 1e-300)))
}

for (i in seq_along(cases)) {
  m <- cases[[i]]$m
  cases[[i]]$r <- expected(m)
  cases[[i]]$r_hand <- by_hand(m)
  # stats::mauchly.test as its own reference source.
  cases[[i]]$r_stats_mauchly <- cases[[i]]$r$stats_mauchly
  cases[[i]]$r$stats_mauchly <- NULL
  d <- max_rel_diff(cases[[i]]$r, cases[[i]]$r_hand)
  cat(sprintf("%-34s max rel. diff afex/car/aov vs hand: %.2e\n", cases[[i]]$name, d))
  # afex / car fit the multivariate lm by QR on the raw data and lose digits under
  # large subject offsets; tests/reference/rm_anova.py flags such reference values
  # by comparing them with exact rational arithmetic.
  cases[[i]]$values <- as.vector(t(m))  # row-major
  cases[[i]]$m <- NULL
}
out <- list(
  description = "One-way repeated-measures ANOVA reference values; values are row-major n x k (rows = subjects); generated by tests/reference/rm_anova.R (afex/car/stats) and tests/reference/rm_anova.py (pingouin)",
  r_version = R.version.string, afex_version = as.character(packageVersion("afex")),
  car_version = as.character(packageVersion("car")),
  cases = cases)
writeLines(toJSON(out, auto_unbox = TRUE, digits = NA, pretty = TRUE, null = "null"), "tests/fixtures/rm_anova.json")
cat("wrote", length(cases), "cases to tests/fixtures/rm_anova.json\n")
