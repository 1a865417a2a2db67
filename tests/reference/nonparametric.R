# Reference values for src/stats/nonparametric/ (Wilcoxon signed-rank,
# Mann–Whitney U, Friedman, Kruskal–Wallis, pairwise Wilcoxon), written to
# tests/fixtures/nonparametric.json together with the generated data.
#
# Run from the crate root:  Rscript tests/reference/nonparametric.R
# then:                     python3 tests/reference/nonparametric.py
# (the Python script reads the data from nonparametric.json and adds SciPy's
# and pingouin's values as tests/fixtures/nonparametric_scipy.json).
#
# Every case is drawn with a fixed seed. Reference functions: wilcox.test
# (statistic, p.value, conf.int and its conf.level, estimate; exact = NULL and
# exact = FALSE, correct = TRUE/FALSE), friedman.test, kruskal.test,
# pairwise.wilcox.test, pf, pchisq. R data sets: sleep, airquality,
# InsectSprays, warpbreaks.

args <- commandArgs(trailingOnly = FALSE)
here <- dirname(normalizePath(sub("^--file=", "", args[grep("^--file=", args)])))
source(file.path(here, "json17.R"))
set.seed(20261217)

alts <- c("two.sided", "less", "greater")
alt_name <- c(two.sided = "two_sided", less = "less", greater = "greater")

# Samples: rounding produces ties (and zero differences), Cauchy and t(2)
# give heavy tails, the exponential skew.
gen <- function(n, kind, shift = 0) {
  x <- switch(kind,
    norm = rnorm(n),
    round1 = round(rnorm(n, 0, 2)),
    likert = pmin(7, pmax(1, round(rnorm(n, 4, 1.5)))),
    cauchy = rcauchy(n),
    t2 = rt(n, 2),
    exp = rexp(n) - 1,
    round2 = round(rnorm(n), 1))
  x + shift
}
kinds <- c("norm", "round1", "likert", "cauchy", "t2", "exp", "round2")

# wilcox.test results, NULL fields where R gives none.
wt <- function(...) {
  r <- suppressWarnings(tryCatch(wilcox.test(..., conf.int = TRUE), error = function(e) NULL))
  ci_ok <- !is.null(r)
  if (is.null(r)) r <- suppressWarnings(wilcox.test(..., conf.int = FALSE))
  out <- list(statistic = scalar(unname(r$statistic)), p = scalar(r$p.value),
              exact = scalar(grepl("exact", r$method)))
  if (ci_ok && all(is.finite(r$estimate)) && !any(is.nan(r$conf.int))) {
    out$estimate <- scalar(unname(r$estimate))
    out$ci_low <- scalar(r$conf.int[1])
    out$ci_high <- scalar(r$conf.int[2])
    out$conf_level <- scalar(attr(r$conf.int, "conf.level"))
  }
  out
}

# ---- signed-rank cases -----------------------------------------------------
sizes_sr <- c(3, 4, 5, 6, 7, 8, 9, 10, 12, 15, 18, 20, 25, 30, 35, 40, 45, 49, 50, 60,
              75, 100, 120, 150, 200, 3, 5, 8, 11, 14, 17, 22, 27, 33, 44, 55, 66, 88, 130, 180)
signed_rank <- list()
for (i in seq_along(sizes_sr)) {
  n <- sizes_sr[i]
  kind <- kinds[(i - 1) %% length(kinds) + 1]
  paired <- i %% 2 == 0
  alt <- alts[(i - 1) %% 3 + 1]
  cl <- c(0.95, 0.9, 0.99)[(i - 1) %/% 3 %% 3 + 1]
  mu <- if (i %% 5 == 0) 0.5 else 0
  if (paired) {
    a <- gen(n, kind, 0.3)
    b <- gen(n, kind)
    if (i %% 4 == 0) b[1:max(1, n %/% 6)] <- a[1:max(1, n %/% 6)] - mu  # zero differences
    case <- list(id = scalar(i), paired = scalar(TRUE), a = a, b = b)
    call <- function(...) wt(a, b, paired = TRUE, mu = mu, alternative = alt, conf.level = cl, ...)
  } else {
    x <- gen(n, kind, 0.4)
    if (i %% 3 == 0) x[1] <- mu  # a zero
    case <- list(id = scalar(i), paired = scalar(FALSE), x = x)
    call <- function(...) wt(x, mu = mu, alternative = alt, conf.level = cl, ...)
  }
  case$mu <- scalar(mu)
  case$alternative <- scalar(alt_name[[alt]])
  case$conf_level <- scalar(cl)
  case$auto <- call()
  case$asymptotic <- call(exact = FALSE)
  case$asymptotic_uncorrected <- call(exact = FALSE, correct = FALSE)
  signed_rank[[i]] <- case
}
# sleep: extra sleep of the same 10 patients under two drugs
s1 <- sleep$extra[sleep$group == 1]
s2 <- sleep$extra[sleep$group == 2]
for (alt in alts) {
  k <- length(signed_rank) + 1
  call <- function(...) wt(s2, s1, paired = TRUE, alternative = alt, ...)
  signed_rank[[k]] <- list(id = scalar(k), paired = scalar(TRUE), a = s2, b = s1, mu = scalar(0),
                           alternative = scalar(alt_name[[alt]]), conf_level = scalar(0.95),
                           data = scalar("sleep"), auto = call(),
                           asymptotic = call(exact = FALSE),
                           asymptotic_uncorrected = call(exact = FALSE, correct = FALSE))
}

# ---- Mann–Whitney cases ----------------------------------------------------
sizes_mw <- list(c(3, 3), c(3, 5), c(4, 4), c(5, 3), c(5, 8), c(6, 6), c(8, 5), c(7, 12),
                 c(10, 10), c(12, 9), c(15, 15), c(20, 10), c(25, 25), c(30, 20), c(40, 45),
                 c(49, 49), c(50, 30), c(60, 60), c(80, 50), c(100, 100), c(150, 120),
                 c(200, 200), c(3, 40), c(45, 4), c(9, 11), c(13, 17), c(22, 18), c(35, 28),
                 c(70, 90), c(110, 60), c(4, 6), c(16, 14))
mann_whitney <- list()
for (i in seq_along(sizes_mw)) {
  nx <- sizes_mw[[i]][1]
  ny <- sizes_mw[[i]][2]
  kind <- kinds[(i - 1) %% length(kinds) + 1]
  alt <- alts[(i - 1) %% 3 + 1]
  cl <- c(0.95, 0.9, 0.99)[(i - 1) %/% 3 %% 3 + 1]
  mu <- if (i %% 4 == 0) 0.25 else 0
  x <- gen(nx, kind, 0.5)
  y <- gen(ny, kind)
  call <- function(...) wt(x, y, mu = mu, alternative = alt, conf.level = cl, ...)
  mann_whitney[[i]] <- list(id = scalar(i), x = x, y = y, mu = scalar(mu),
                            alternative = scalar(alt_name[[alt]]), conf_level = scalar(cl),
                            auto = call(), asymptotic = call(exact = FALSE),
                            asymptotic_uncorrected = call(exact = FALSE, correct = FALSE))
}
# airquality: ozone in May against August; InsectSprays: counts of sprays C and D
oz5 <- airquality$Ozone[airquality$Month == 5 & !is.na(airquality$Ozone)]
oz8 <- airquality$Ozone[airquality$Month == 8 & !is.na(airquality$Ozone)]
spc <- InsectSprays$count[InsectSprays$spray == "C"]
spd <- InsectSprays$count[InsectSprays$spray == "D"]
for (pair in list(list("airquality", oz5, oz8), list("InsectSprays", spc, spd))) {
  for (alt in alts) {
    k <- length(mann_whitney) + 1
    x <- pair[[2]]
    y <- pair[[3]]
    call <- function(...) wt(x, y, alternative = alt, ...)
    mann_whitney[[k]] <- list(id = scalar(k), x = x, y = y, mu = scalar(0),
                              alternative = scalar(alt_name[[alt]]), conf_level = scalar(0.95),
                              data = scalar(pair[[1]]), auto = call(),
                              asymptotic = call(exact = FALSE),
                              asymptotic_uncorrected = call(exact = FALSE, correct = FALSE))
  }
}

# ---- Friedman cases (n blocks × k treatments, row-major) -------------------
iman_davenport <- function(chisq, n, k) {
  f <- (n - 1) * chisq / (n * (k - 1) - chisq)
  list(f = scalar(f), df1 = scalar(k - 1), df2 = scalar((k - 1) * (n - 1)),
       p = scalar(pf(f, k - 1, (k - 1) * (n - 1), lower.tail = FALSE)))
}
friedman_case <- function(id, m, data = NULL) {
  r <- friedman.test(m)
  n <- nrow(m)
  k <- ncol(m)
  chisq <- unname(r$statistic)
  # Kendall's W with the tie correction: chisq / (n (k - 1))
  out <- list(id = scalar(id), n = scalar(n), k = scalar(k), values = as.vector(t(m)),
              chisq = scalar(chisq), df = scalar(unname(r$parameter)), p = scalar(r$p.value),
              kendall_w = scalar(chisq / (n * (k - 1))),
              iman_davenport = iman_davenport(chisq, n, k))
  pw <- suppressWarnings(pairwise.wilcox.test(as.vector(m), factor(rep(seq_len(k), each = n)),
                                               paired = TRUE, p.adjust.method = "holm"))
  out$pairwise_holm <- as.vector(pw$p.value[lower.tri(pw$p.value, diag = TRUE)])
  pw <- suppressWarnings(pairwise.wilcox.test(as.vector(m), factor(rep(seq_len(k), each = n)),
                                               paired = TRUE, p.adjust.method = "none"))
  out$pairwise_none <- as.vector(pw$p.value[lower.tri(pw$p.value, diag = TRUE)])
  if (!is.null(data)) out$data <- scalar(data)
  out
}
friedman <- list()
dims <- list(c(3, 3), c(4, 3), c(5, 4), c(6, 3), c(8, 4), c(10, 3), c(12, 5), c(15, 4),
             c(20, 3), c(25, 6), c(30, 4), c(40, 3), c(50, 5), c(60, 4), c(80, 3), c(100, 4),
             c(7, 7), c(9, 2), c(11, 6), c(14, 8), c(16, 3), c(18, 4), c(22, 5), c(28, 3),
             c(35, 4), c(45, 6), c(55, 3), c(70, 4), c(120, 3), c(200, 4))
for (i in seq_along(dims)) {
  n <- dims[[i]][1]
  k <- dims[[i]][2]
  kind <- kinds[(i - 1) %% length(kinds) + 1]
  m <- matrix(gen(n * k, kind), n, k) + matrix(rep(seq_len(k) * 0.3, each = n), n, k)
  if (kind %in% c("norm", "cauchy", "t2", "exp")) m <- m + rnorm(n) %o% rep(1, k)
  friedman[[i]] <- friedman_case(i, m)
}
RoundingTimes <- matrix(c(5.40, 5.50, 5.55, 5.85, 5.70, 5.75, 5.20, 5.60, 5.50, 5.55, 5.50, 5.40,
                          5.90, 5.85, 5.70, 5.45, 5.55, 5.60, 5.40, 5.40, 5.35, 5.45, 5.50, 5.35,
                          5.25, 5.15, 5.00, 5.85, 5.80, 5.70, 5.25, 5.20, 5.10, 5.65, 5.55, 5.45,
                          5.60, 5.35, 5.45, 5.05, 5.00, 4.95, 5.50, 5.50, 5.40, 5.45, 5.55, 5.50,
                          5.55, 5.55, 5.35, 5.45, 5.50, 5.55, 5.50, 5.45, 5.25, 5.65, 5.60, 5.40,
                          5.70, 5.65, 5.55, 6.30, 6.30, 6.25), nrow = 22, byrow = TRUE)
friedman[[length(friedman) + 1]] <- friedman_case(length(friedman) + 1, RoundingTimes, "RoundingTimes")
wb <- aggregate(warpbreaks$breaks, by = list(w = warpbreaks$wool, t = warpbreaks$tension), FUN = mean)
wbm <- t(matrix(wb$x, nrow = 2))  # blocks = tension (3), treatments = wool (2)
friedman[[length(friedman) + 1]] <- friedman_case(length(friedman) + 1, wbm, "warpbreaks")

# ---- Kruskal–Wallis cases --------------------------------------------------
kruskal_case <- function(id, groups, data = NULL) {
  y <- unlist(groups)
  g <- factor(rep(seq_along(groups), lengths(groups)))
  r <- kruskal.test(y, g)
  n <- length(y)
  h <- unname(r$statistic)
  out <- list(id = scalar(id), groups = lapply(groups, function(v) v), h = scalar(h),
              df = scalar(unname(r$parameter)), p = scalar(r$p.value),
              epsilon_sq = scalar(h / ((n^2 - 1) / (n + 1))))
  for (adj in c("holm", "none")) {
    pw <- suppressWarnings(pairwise.wilcox.test(y, g, p.adjust.method = adj))
    out[[paste0("pairwise_", adj)]] <- as.vector(pw$p.value[lower.tri(pw$p.value, diag = TRUE)])
  }
  if (!is.null(data)) out$data <- scalar(data)
  out
}
kruskal <- list()
kdims <- list(c(3, 3, 3), c(4, 5, 6), c(5, 5), c(8, 6, 7, 5), c(10, 10, 10), c(12, 15, 9),
              c(20, 20), c(25, 30, 20, 15), c(30, 30, 30), c(40, 35), c(50, 50, 50),
              c(60, 40, 50, 30), c(80, 70), c(100, 100, 100), c(3, 20, 40), c(6, 6, 6, 6, 6),
              c(15, 5), c(9, 12, 14), c(18, 22, 16, 20), c(33, 27, 30), c(45, 55), c(7, 8, 9, 10),
              c(11, 13), c(24, 26, 28), c(36, 30, 34, 32), c(65, 70), c(90, 80, 100), c(4, 4, 4),
              c(200, 150), c(14, 16, 12, 18, 10))
for (i in seq_along(kdims)) {
  kind <- kinds[(i - 1) %% length(kinds) + 1]
  # Rounded to 10 significant digits: kruskal.test counts ties with table(x),
  # which merges values equal to 15 significant digits (0.1 + 0.25 and 0.35),
  # while its ranks and SciPy's tie term need exact equality.
  groups <- lapply(seq_along(kdims[[i]]), function(j) signif(gen(kdims[[i]][j], kind, 0.25 * j), 10))
  kruskal[[i]] <- kruskal_case(i, groups)
}
ins <- split(InsectSprays$count, InsectSprays$spray)
kruskal[[length(kruskal) + 1]] <- kruskal_case(length(kruskal) + 1, unname(ins), "InsectSprays")
aq <- split(airquality$Ozone[!is.na(airquality$Ozone)], airquality$Month[!is.na(airquality$Ozone)])
kruskal[[length(kruskal) + 1]] <- kruskal_case(length(kruskal) + 1, unname(aq), "airquality")

out <- list(signed_rank = signed_rank, mann_whitney = mann_whitney, friedman = friedman,
            kruskal = kruskal)
writeLines(to_json17(out), file.path(here, "..", "fixtures", "nonparametric.json"))
cat("wrote tests/fixtures/nonparametric.json\n")
