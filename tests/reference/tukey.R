#!/usr/bin/env Rscript
# Reference values for Tukey post-hoc comparisons (tests/stats_tukey.rs).
#
# Step 1 of 2: generates the datasets (fixed seed) and the R results, and
# writes tests/fixtures/tukey.json. Step 2, tests/reference/tukey.py, adds
# SciPy's values to the same file. Run from the repository root:
#
#   Rscript tests/reference/tukey.R && python3 tests/reference/tukey.py
#
# Between subjects: TukeyHSD(aov(y ~ g)) (Tukey-Kramer for unequal n).
# Within subjects: afex::aov_ez(...) then
#   emmeans(fit, ~ level, model = "univariate") and pairs(adjust = "tukey"),
# i.e. the repeated-measures error term; MSE and its df are also computed
# directly from the data (residual of the subject + level additive model).
#
# Needs: jsonlite, afex, emmeans.

suppressPackageStartupMessages({
  library(jsonlite)
  library(afex)
  library(emmeans)
})

set.seed(20240607)

# Values rounded to 6 decimals so that the JSON holds exactly the data R used.
r6 <- function(x) round(x, 6)

likert <- function(n, probs) sample(seq_along(probs), n, replace = TRUE, prob = probs)

# ---------------------------------------------------------------- between ----
between_specs <- list(
  list(name = "k2_equal_n5", conf = 0.95, gen = function() list(r6(rnorm(5, 10, 2)), r6(rnorm(5, 12, 2)))),
  list(name = "k3_equal_n10", conf = 0.95, gen = function() lapply(c(0, 0.5, 1.2), function(m) r6(rnorm(10, m, 1)))),
  list(name = "k3_unequal_n", conf = 0.95, gen = function() Map(function(n, m) r6(rnorm(n, m, 1)), c(4, 7, 12), c(0, 1, 0.3))),
  list(name = "k4_n20", conf = 0.95, gen = function() lapply(c(5, 5.2, 6, 7), function(m) r6(rnorm(20, m, 1.5)))),
  list(name = "k4_unequal_var_unequal_n", conf = 0.95,
       gen = function() Map(function(n, m, s) r6(rnorm(n, m, s)), c(8, 15, 10, 6), c(0, 1, 2, 0.5), c(0.5, 1, 2, 4))),
  list(name = "k5_n2_minimum", conf = 0.95, gen = function() lapply(1:5, function(m) r6(rnorm(2, m, 1)))),
  list(name = "k5_large_n200", conf = 0.99, gen = function() lapply(c(0, 0.05, 0.1, 0.2, 0.25), function(m) r6(rnorm(200, m, 1)))),
  list(name = "k6_small_unequal_n", conf = 0.95, gen = function() Map(function(n, m) r6(rnorm(n, m, 1)), 3:8, c(0, 1, 2, 0, 1, 2))),
  list(name = "k3_likert_ties", conf = 0.95,
       gen = function() lapply(list(c(1, 2, 4, 6, 4, 2, 1), c(1, 1, 2, 4, 6, 4, 2), c(1, 2, 3, 4, 5, 5, 3)), function(p) likert(15, p))),
  list(name = "k6_likert5_n10", conf = 0.90,
       gen = function() lapply(1:6, function(i) likert(10, c(1, 2, 3, 2, 1) + c(0, 0, 0, 1, i) / 2))),
  list(name = "k2_tiny_df3", conf = 0.95, gen = function() list(r6(rnorm(2, 0, 1)), r6(rnorm(3, 1, 1)))),
  list(name = "k3_null_n30", conf = 0.95, gen = function() lapply(1:3, function(i) r6(rnorm(30, 50, 10)))),
  list(name = "k4_huge_effect", conf = 0.95, gen = function() lapply(c(0, 3, 6, 9), function(m) r6(rnorm(25, m, 1)))),
  list(name = "k6_unequal_n_var", conf = 0.95,
       gen = function() Map(function(n, m, s) r6(rnorm(n, m, s)), c(50, 5, 12, 30, 8, 19), c(0, 0.4, 0.8, 0.2, 1.5, 0.6), c(1, 0.3, 2, 1, 3, 0.7))),
  list(name = "k3_large_offset", conf = 0.95, gen = function() lapply(c(0, 0.002, 0.005), function(m) r6(1e4 + m + rnorm(9, 0, 0.003)))),
  list(name = "k5_outlier_group", conf = 0.95, gen = function() {
    g <- lapply(1:5, function(i) r6(rnorm(6, 0, 1)))
    g[[5]] <- r6(g[[5]] + c(0, 0, 0, 0, 0, 12))
    g
  }),
  list(name = "k2_n100_vs_40", conf = 0.90, gen = function() list(r6(rnorm(100, 0, 1)), r6(rnorm(40, 0.4, 1.3)))),
  list(name = "k4_lognormal", conf = 0.95, gen = function() Map(function(n, m) r6(rlnorm(n, m, 0.8)), c(12, 9, 15, 11), c(0, 0.3, 0.6, 0.1)))
)

between <- lapply(between_specs, function(spec) {
  groups <- spec$gen()
  k <- length(groups)
  d <- data.frame(y = unlist(groups), g = factor(rep(seq_len(k), lengths(groups))))
  fit <- aov(y ~ g, data = d)
  th <- TukeyHSD(fit, "g", conf.level = spec$conf)$g
  # rows "j-i" for i < j, in the order (1,2), (1,3), ..., (2,3), ...
  pairs <- list()
  for (i in 1:(k - 1)) for (j in (i + 1):k) {
    row <- th[paste0(j, "-", i), ]
    pairs[[length(pairs) + 1]] <- list(
      a = i - 1, b = j - 1,
      diff_b_minus_a = unname(row["diff"]), lwr = unname(row["lwr"]), upr = unname(row["upr"]),
      p_adj = unname(row["p adj"])
    )
  }
  list(
    name = spec$name, conf_level = spec$conf, groups = lapply(groups, as.numeric),
    r = list(mse = deviance(fit) / df.residual(fit), df = df.residual(fit), pairs = pairs)
  )
})

# ----------------------------------------------------------------- within ----
# n subjects x k levels: subject effect + level effect + noise
within_specs <- list(
  list(name = "k2_n3_df2", conf = 0.95, n = 3, k = 2, eff = c(0, 1), sd_s = 1, sd_e = 0.7),
  list(name = "k3_n4", conf = 0.95, n = 4, k = 3, eff = c(0, 0.5, 1.5), sd_s = 1, sd_e = 0.8),
  list(name = "k3_n12", conf = 0.95, n = 12, k = 3, eff = c(0, 0.3, 0.6), sd_s = 2, sd_e = 1),
  list(name = "k4_n8", conf = 0.95, n = 8, k = 4, eff = c(0, 0.4, 0.8, 1.2), sd_s = 1, sd_e = 1),
  list(name = "k4_n20", conf = 0.99, n = 20, k = 4, eff = c(0, 0.2, 0.5, 0.3), sd_s = 1.5, sd_e = 1),
  list(name = "k5_n6", conf = 0.95, n = 6, k = 5, eff = c(0, 1, 2, 1, 0), sd_s = 0.5, sd_e = 1),
  list(name = "k6_n10", conf = 0.95, n = 10, k = 6, eff = c(0, 0.2, 0.4, 0.6, 0.8, 1), sd_s = 1, sd_e = 1),
  list(name = "k6_n40", conf = 0.90, n = 40, k = 6, eff = c(0, 0.1, 0.3, 0.2, 0.5, 0.4), sd_s = 1, sd_e = 1),
  list(name = "k3_likert_ties_n15", conf = 0.95, n = 15, k = 3, likert = TRUE, eff = c(0, 0.5, 1)),
  list(name = "k4_likert_n24", conf = 0.95, n = 24, k = 4, likert = TRUE, eff = c(0, 0.3, 0.3, 0.9)),
  list(name = "k2_n50", conf = 0.95, n = 50, k = 2, eff = c(0, 0.25), sd_s = 1, sd_e = 1),
  list(name = "k5_n9_big_subject_var", conf = 0.95, n = 9, k = 5, eff = c(0, 0.5, 1, 1.5, 2), sd_s = 10, sd_e = 1),
  list(name = "k3_null_n30", conf = 0.95, n = 30, k = 3, eff = c(0, 0, 0), sd_s = 1, sd_e = 1),
  list(name = "k4_huge_effect_n16", conf = 0.95, n = 16, k = 4, eff = c(0, 4, 8, 12), sd_s = 1, sd_e = 1),
  list(name = "k6_n5", conf = 0.95, n = 5, k = 6, eff = c(0, 1, 0, 1, 0, 2), sd_s = 1, sd_e = 1)
)

within <- lapply(within_specs, function(spec) {
  n <- spec$n
  k <- spec$k
  if (isTRUE(spec$likert)) {
    subj <- rnorm(n, 0, 0.8)
    y <- outer(subj, spec$eff, "+") + matrix(rnorm(n * k, 0, 0.9), n, k)
    y <- pmin(pmax(round(y + 3), 1), 5) # 1..5 with many ties
  } else {
    y <- outer(rnorm(n, 0, spec$sd_s), spec$eff, "+") + matrix(rnorm(n * k, 0, spec$sd_e), n, k)
    y <- r6(y + 5)
  }
  d <- data.frame(id = factor(rep(seq_len(n), times = k)), level = factor(rep(seq_len(k), each = n)),
                  y = as.vector(y))
  # MSE of the repeated-measures error term, directly from the data
  res <- y - outer(rowMeans(y), rep(1, k)) - outer(rep(1, n), colMeans(y)) + mean(y)
  df_err <- (n - 1) * (k - 1)
  mse <- sum(res^2) / df_err
  fit <- suppressMessages(aov_ez("id", "y", d, within = "level", include_aov = TRUE,
                                 anova_table = list(correction = "none")))
  em <- emmeans(fit, ~level, model = "univariate")
  pr <- as.data.frame(summary(pairs(em, adjust = "tukey"), infer = c(TRUE, TRUE), level = spec$conf))
  pairs <- list()
  idx <- 1
  for (i in 1:(k - 1)) for (j in (i + 1):k) {
    pairs[[idx]] <- list(
      a = i - 1, b = j - 1, contrast = as.character(pr$contrast[idx]),
      estimate = pr$estimate[idx], se = pr$SE[idx], df = pr$df[idx],
      lower = pr$lower.CL[idx], upper = pr$upper.CL[idx], t_ratio = pr$t.ratio[idx], p_value = pr$p.value[idx]
    )
    idx <- idx + 1
  }
  list(
    name = spec$name, conf_level = spec$conf, n = n, k = k,
    data = lapply(seq_len(n), function(i) as.numeric(y[i, ])), # rows = subjects
    means = as.numeric(colMeans(y)), mse = mse, df = df_err,
    afex_mse = fit$anova_table$MSE[1], afex_df = fit$anova_table$`den Df`[1],
    emmeans = pairs
  )
})

out <- list(
  generator = "tests/reference/tukey.R then tests/reference/tukey.py",
  r_version = R.version.string,
  afex_version = as.character(packageVersion("afex")),
  emmeans_version = as.character(packageVersion("emmeans")),
  between = between,
  within = within
)
write_json(out, "tests/fixtures/tukey.json", digits = NA, auto_unbox = TRUE, pretty = TRUE)
cat("wrote tests/fixtures/tukey.json:", length(between), "between and", length(within), "within datasets\n")
