# Reference values for src/stats/{descriptive,ttest,pairwise}.rs, written to
# tests/fixtures/ttest.json together with the generated data.
#
# Run from the crate root:  Rscript tests/reference/ttest.R
# then:                     python3 tests/reference/ttest_effsize.py
# (the Python script reads the data from ttest.json and adds pingouin's
# effect sizes as tests/fixtures/ttest_effsize.json).
#
# Every case is drawn with a fixed seed. Reference functions: t.test (t, df,
# p, conf.int, estimate, stderr), mean, sd, median, quantile(type = 7),
# range, pairwise.t.test(paired = TRUE) and p.adjust.

args <- commandArgs(trailingOnly = FALSE)
here <- dirname(normalizePath(sub("^--file=", "", args[grep("^--file=", args)])))
source(file.path(here, "json17.R"))
set.seed(20240611)

alts <- c("two.sided", "less", "greater")
alt_name <- c(two.sided = "two_sided", less = "less", greater = "greater")
levels_cl <- c(0.95, 0.9, 0.99)

# Data generators: name -> function(n) returning a sample; rounding to a few
# decimals mimics recorded data and produces ties.
gen <- function(n, mean, sd, digits = NA, kind = "norm") {
  x <- switch(kind,
    norm = rnorm(n, mean, sd),
    likert = pmin(7, pmax(1, round(rnorm(n, mean, sd)))),
    skew = mean + sd * (rexp(n) - 1),
    unif = runif(n, mean - sd * sqrt(3), mean + sd * sqrt(3)))
  if (!is.na(digits)) x <- round(x, digits)
  x
}

tt <- function(r) {
  list(t = scalar(unname(r$statistic)), df = scalar(unname(r$parameter)),
       p = scalar(r$p.value), ci_low = scalar(r$conf.int[1]), ci_high = scalar(r$conf.int[2]),
       se = scalar(r$stderr))
}

describe <- function(x, cl) {
  # t.test(x, conf.level = cl)$conf.int, written out because t.test refuses
  # constant data
  ci <- mean(x) + c(-1, 1) * qt(1 - (1 - cl) / 2, length(x) - 1) * sd(x) / sqrt(length(x))
  q <- quantile(x, c(0.25, 0.5, 0.75), type = 7, names = FALSE)
  list(n = scalar(length(x)), mean = scalar(mean(x)), sd = scalar(sd(x)),
       se = scalar(sd(x) / sqrt(length(x))), median = scalar(q[2]), q1 = scalar(q[1]),
       q3 = scalar(q[3]), min = scalar(min(x)), max = scalar(max(x)),
       ci_low = scalar(ci[1]), ci_high = scalar(ci[2]), conf_level = scalar(cl))
}

# ---- two-sample cases ------------------------------------------------------
two_specs <- list(
  list(na = 10, nb = 10, ma = 5, mb = 5.8, sa = 1, sb = 1, digits = 2, kind = "norm"),
  list(na = 12, nb = 12, ma = 0, mb = 1, sa = 1, sb = 5, digits = 3, kind = "norm"),
  list(na = 5, nb = 20, ma = 3, mb = 2, sa = 0.5, sb = 2, digits = 2, kind = "norm"),
  list(na = 20, nb = 5, ma = 3, mb = 2, sa = 0.5, sb = 2, digits = 2, kind = "norm"),
  list(na = 14, nb = 14, ma = 4, mb = 4.6, sa = 1.2, sb = 1.5, digits = NA, kind = "likert"),
  list(na = 2, nb = 2, ma = 1, mb = 3, sa = 1, sb = 1, digits = 1, kind = "norm"),
  list(na = 2, nb = 3, ma = 1, mb = 3, sa = 1, sb = 1, digits = 1, kind = "norm"),
  list(na = 3, nb = 3, ma = 10, mb = 12, sa = 2, sb = 1, digits = 2, kind = "norm"),
  list(na = 200, nb = 150, ma = 100, mb = 101, sa = 15, sb = 10, digits = 1, kind = "norm"),
  list(na = 30, nb = 30, ma = -50, mb = -48, sa = 4, sb = 6, digits = 2, kind = "norm"),
  list(na = 8, nb = 9, ma = -0.2, mb = 0.3, sa = 0.4, sb = 0.4, digits = 3, kind = "unif"),
  list(na = 25, nb = 18, ma = 2, mb = 2.5, sa = 1, sb = 1, digits = NA, kind = "skew"),
  list(na = 15, nb = 15, ma = 1e6, mb = 1e6 + 0.5, sa = 1, sb = 1, digits = 3, kind = "norm"),
  list(na = 11, nb = 13, ma = 1e-6, mb = 2e-6, sa = 1e-6, sb = 5e-7, digits = NA, kind = "norm"),
  list(na = 40, nb = 40, ma = 0, mb = 3, sa = 1, sb = 1, digits = 4, kind = "norm"),   # tiny p
  list(na = 60, nb = 60, ma = 0, mb = 5, sa = 1, sb = 1, digits = NA, kind = "norm"), # p ~ 1e-50
  list(na = 6, nb = 7, ma = 4, mb = 4, sa = 1, sb = 1, digits = NA, kind = "likert"),
  list(na = 50, nb = 9, ma = 20, mb = 23, sa = 3, sb = 8, digits = 1, kind = "norm"),
  list(na = 4, nb = 16, ma = 0, mb = 0.5, sa = 3, sb = 0.3, digits = 2, kind = "norm"),
  list(na = 100, nb = 100, ma = 0.5, mb = 0.45, sa = 0.1, sb = 0.12, digits = 3, kind = "unif")
)
two <- list()
id <- 0
for (s in two_specs) {
  for (rep in 1:2) {
    id <- id + 1
    a <- gen(s$na, s$ma, s$sa, s$digits, s$kind)
    b <- gen(s$nb, s$mb, s$sb, s$digits, s$kind)
    if (var(a) == 0) a[1] <- a[1] + 1  # keep both variances positive
    if (var(b) == 0) b[1] <- b[1] + 1
    alt <- alts[(id %% 3) + 1]
    cl <- levels_cl[((id %/% 3) %% 3) + 1]
    two[[id]] <- list(
      id = scalar(id), a = a, b = b, alternative = scalar(alt_name[[alt]]), conf_level = scalar(cl),
      welch = tt(t.test(a, b, alternative = alt, conf.level = cl, var.equal = FALSE)),
      student = tt(t.test(a, b, alternative = alt, conf.level = cl, var.equal = TRUE)),
      desc_a = describe(a, cl), desc_b = describe(b, cl))
  }
}
# One group with zero variance: Welch's test is still defined.
id <- id + 1
a <- c(3, 3, 3, 3, 3); b <- c(2.5, 3.1, 4.2, 3.8, 2.9, 3.6)
two[[id]] <- list(
  id = scalar(id), a = a, b = b, alternative = scalar("two_sided"), conf_level = scalar(0.95),
  welch = tt(t.test(a, b, var.equal = FALSE)), student = tt(t.test(a, b, var.equal = TRUE)),
  desc_a = describe(a, 0.95), desc_b = describe(b, 0.95))

# Equal means: t = 0, two-sided p = 1.
id <- id + 1
a <- c(1, 2, 3, 4); b <- c(4, 3, 2, 1, 2.5, 2.5)
two[[id]] <- list(
  id = scalar(id), a = a, b = b, alternative = scalar("two_sided"), conf_level = scalar(0.95),
  welch = tt(t.test(a, b, var.equal = FALSE)), student = tt(t.test(a, b, var.equal = TRUE)),
  desc_a = describe(a, 0.95), desc_b = describe(b, 0.95))

# ---- paired cases ----------------------------------------------------------
paired_specs <- list(
  list(n = 2, shift = 1, sd = 1, noise = 0.5, digits = 2),
  list(n = 3, shift = 0.5, sd = 1, noise = 0.5, digits = 2),
  list(n = 15, shift = 0.3, sd = 1, noise = 0.6, digits = 2),
  list(n = 15, shift = -0.8, sd = 2, noise = 1, digits = NA),
  list(n = 40, shift = 0.1, sd = 1, noise = 0.3, digits = 3),
  list(n = 12, shift = 0, sd = 1.5, noise = 1, digits = 0),     # ties in the differences
  list(n = 25, shift = -30, sd = 5, noise = 3, digits = 1),
  list(n = 60, shift = 2, sd = 1, noise = 0.5, digits = 4),     # tiny p
  list(n = 9, shift = 1e-3, sd = 1e-3, noise = 1e-3, digits = NA),
  list(n = 20, shift = 0.2, sd = 1, noise = 1, digits = 2)
)
paired <- list()
id <- 0
for (s in paired_specs) {
  for (rep in 1:2) {
    id <- id + 1
    base <- rnorm(s$n, 10, s$sd)
    a <- base + rnorm(s$n, s$shift, s$noise)
    b <- base + rnorm(s$n, 0, s$noise)
    if (!is.na(s$digits)) { a <- round(a, s$digits); b <- round(b, s$digits) }
    if (var(a - b) == 0) a[1] <- a[1] + 1
    alt <- alts[(id %% 3) + 1]
    cl <- levels_cl[((id %/% 3) %% 3) + 1]
    r <- t.test(a, b, paired = TRUE, alternative = alt, conf.level = cl)
    paired[[id]] <- c(list(id = scalar(id), a = a, b = b, alternative = scalar(alt_name[[alt]]),
                           conf_level = scalar(cl), mean_diff = scalar(unname(r$estimate)),
                           sd = scalar(sd(a - b))), tt(r))
  }
}

# ---- one-sample cases ------------------------------------------------------
one_specs <- list(
  list(n = 2, m = 1, sd = 1, mu = 0), list(n = 3, m = 5, sd = 2, mu = 4),
  list(n = 10, m = 0, sd = 1, mu = 0), list(n = 20, m = 3.5, sd = 1.2, mu = 4),
  list(n = 35, m = -2, sd = 0.5, mu = -2.1), list(n = 80, m = 100, sd = 15, mu = 95),
  list(n = 16, m = 1e5, sd = 0.01, mu = 1e5), list(n = 50, m = 1, sd = 0.2, mu = 0)
)
one <- list()
id <- 0
for (s in one_specs) {
  for (rep in 1:2) {
    id <- id + 1
    x <- round(rnorm(s$n, s$m, s$sd), 3)
    alt <- alts[(id %% 3) + 1]
    cl <- levels_cl[((id %/% 3) %% 3) + 1]
    r <- t.test(x, mu = s$mu, alternative = alt, conf.level = cl)
    one[[id]] <- c(list(id = scalar(id), x = x, mu = scalar(s$mu), alternative = scalar(alt_name[[alt]]),
                        conf_level = scalar(cl), mean = scalar(mean(x)), sd = scalar(sd(x))), tt(r))
  }
}

# ---- pairwise paired t-tests -----------------------------------------------
pw_specs <- list(
  list(k = 3, n = 15, shifts = c(0, 0.3, 0.8)), list(k = 4, n = 15, shifts = c(0, 0.2, 0.1, 0.9)),
  list(k = 2, n = 10, shifts = c(0, 0.5)), list(k = 5, n = 24, shifts = c(0, 0.1, 0.2, 0.3, 1.5)),
  list(k = 3, n = 4, shifts = c(0, 1, 2)), list(k = 4, n = 40, shifts = c(0, 0, 0, 0.05))
)
methods <- c("holm", "bonferroni", "none")
pairwise <- list()
id <- 0
for (s in pw_specs) {
  id <- id + 1
  subj <- rnorm(s$n, 0, 1)
  lv <- lapply(s$shifts, function(sh) round(subj + sh + rnorm(s$n, 0, 0.7), 2))
  method <- methods[(id %% 3) + 1]
  y <- unlist(lv); g <- factor(rep(seq_len(s$k), each = s$n))
  pt_mat <- pairwise.t.test(y, g, paired = TRUE, p.adjust.method = method)$p.value
  pairs <- list()
  for (i in 1:(s$k - 1)) for (j in (i + 1):s$k) {
    r <- t.test(lv[[i]], lv[[j]], paired = TRUE)
    pairs[[length(pairs) + 1]] <- list(
      a = scalar(i - 1), b = scalar(j - 1), t = scalar(unname(r$statistic)),
      df = scalar(unname(r$parameter)), p = scalar(r$p.value), p_adj = scalar(pt_mat[j - 1, i]),
      mean_diff = scalar(unname(r$estimate)), ci_low = scalar(r$conf.int[1]),
      ci_high = scalar(r$conf.int[2]))
  }
  pairwise[[id]] <- list(id = scalar(id), method = scalar(method), levels = lv, pairs = pairs)
}

# ---- p.adjust on its own ---------------------------------------------------
padj_inputs <- list(
  c(0.01, 0.04, 0.03, 0.005), c(0.2, 0.2, 0.2), runif(12)^3, c(1e-10, 0.5, 0.049, 0.051, 0.9),
  c(0.001, 0.001, 0.002, 0.3, 0.3, 0.7, 0.0005)
)
padj <- lapply(padj_inputs, function(p) list(
  p = p, holm = p.adjust(p, "holm"), bonferroni = p.adjust(p, "bonferroni")))

out <- list(generated_by = scalar("tests/reference/ttest.R"), r_version = scalar(R.version.string),
            two_sample = two, paired = paired, one_sample = one, pairwise = pairwise, p_adjust = padj)
writeLines(to_json17(out), file.path(here, "..", "fixtures", "ttest.json"))
cat("cases: two-sample", length(two), "paired", length(paired), "one-sample", length(one),
    "pairwise", length(pairwise), "p.adjust", length(padj), "\n")
