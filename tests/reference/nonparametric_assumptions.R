# Reference values for src/stats/normality.rs (Shapiro–Wilk),
# src/stats/variance.rs (Levene / Brown–Forsythe) and McNemar's test in
# src/stats/nonparametric/cochran.rs, written to
# tests/fixtures/nonparametric_assumptions.json together with the data (and
# the data for Games–Howell and Cochran's Q, whose values come from pingouin
# in nonparametric.py).
#
# Run from the crate root:  Rscript tests/reference/nonparametric_assumptions.R
# (then python3 tests/reference/nonparametric.py adds SciPy's values).
#
# Reference functions: shapiro.test (statistic, p.value), car::leveneTest
# (center = mean and center = median: F, df, p), mcnemar.test (correct = TRUE
# and FALSE). R data sets: sleep,
# airquality, InsectSprays, warpbreaks.

args <- commandArgs(trailingOnly = FALSE)
here <- dirname(normalizePath(sub("^--file=", "", args[grep("^--file=", args)])))
source(file.path(here, "json17.R"))
suppressPackageStartupMessages(library(car))
set.seed(20261218)

gen <- function(n, kind) {
  switch(kind,
    norm = rnorm(n, 10, 2),
    round1 = round(rnorm(n, 0, 2)),
    likert = pmin(7, pmax(1, round(rnorm(n, 4, 1.5)))),
    cauchy = rcauchy(n),
    t3 = rt(n, 3),
    exp = rexp(n),
    unif = runif(n),
    lnorm = rlnorm(n))
}
kinds <- c("norm", "round1", "likert", "cauchy", "t3", "exp", "unif", "lnorm")

# ---- Shapiro–Wilk ----------------------------------------------------------
sizes <- c(3, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 15, 20, 25, 30, 40, 50, 60, 75, 100, 150,
           200, 300, 500, 800, 1000, 2000, 3500, 5000, 4, 5, 11, 12, 45)
shapiro <- list()
for (i in seq_along(sizes)) {
  x <- gen(sizes[i], kinds[(i - 1) %% length(kinds) + 1])
  if (length(unique(x)) < 2) x[1] <- x[1] + 1
  r <- shapiro.test(x)
  shapiro[[i]] <- list(id = scalar(i), x = x, w = scalar(unname(r$statistic)), p = scalar(r$p.value))
}
for (d in list(list("sleep", sleep$extra), list("airquality", airquality$Ozone[!is.na(airquality$Ozone)]),
               list("InsectSprays", InsectSprays$count), list("warpbreaks", warpbreaks$breaks))) {
  r <- shapiro.test(d[[2]])
  shapiro[[length(shapiro) + 1]] <- list(id = scalar(length(shapiro) + 1), x = d[[2]], data = scalar(d[[1]]),
                                         w = scalar(unname(r$statistic)), p = scalar(r$p.value))
}

# ---- Levene / Brown–Forsythe -------------------------------------------------
lev <- function(groups) {
  y <- unlist(groups)
  g <- factor(rep(seq_along(groups), lengths(groups)))
  one <- function(center) {
    r <- leveneTest(y, g, center = center)
    list(f = scalar(r[["F value"]][1]), df1 = scalar(r$Df[1]), df2 = scalar(r$Df[2]),
         p = scalar(r[["Pr(>F)"]][1]))
  }
  list(mean = one(mean), median = one(median))
}
ldims <- list(c(3, 3), c(4, 5), c(5, 5, 5), c(6, 8, 7), c(10, 10), c(12, 15, 9, 11), c(20, 20, 20),
              c(25, 30), c(30, 30, 30, 30), c(40, 35, 45), c(50, 50), c(60, 40, 50), c(80, 70),
              c(100, 100, 100), c(3, 20, 40), c(6, 6, 6, 6, 6), c(15, 5), c(9, 12, 14), c(18, 22, 16, 20),
              c(33, 27, 30), c(45, 55), c(7, 8, 9, 10), c(11, 13), c(24, 26, 28), c(36, 30, 34, 32),
              c(65, 70), c(90, 80, 100), c(4, 4, 4), c(200, 150), c(14, 16, 12, 18, 10))
levene <- list()
for (i in seq_along(ldims)) {
  kind <- kinds[(i - 1) %% length(kinds) + 1]
  groups <- lapply(seq_along(ldims[[i]]), function(j) gen(ldims[[i]][j], kind) * (1 + 0.3 * j))
  levene[[i]] <- c(list(id = scalar(i), groups = groups), lev(groups))
}
for (d in list(list("InsectSprays", split(InsectSprays$count, InsectSprays$spray)),
               list("warpbreaks", split(warpbreaks$breaks, warpbreaks$tension)),
               list("airquality", split(airquality$Ozone[!is.na(airquality$Ozone)],
                                         airquality$Month[!is.na(airquality$Ozone)])))) {
  groups <- unname(d[[2]])
  levene[[length(levene) + 1]] <- c(list(id = scalar(length(levene) + 1), groups = groups,
                                         data = scalar(d[[1]])), lev(groups))
}

# ---- Games–Howell data: unequal variances and sizes --------------------------
games_howell <- list()
gdims <- list(c(3, 3, 3), c(4, 6), c(5, 8, 6), c(10, 10, 10, 10), c(12, 20, 8), c(30, 30),
              c(25, 15, 35, 20), c(50, 40, 45), c(100, 60), c(6, 6, 6, 6, 6), c(8, 12, 16),
              c(20, 5, 20), c(40, 40, 40, 40), c(15, 25), c(7, 9, 11, 13), c(60, 80, 70),
              c(3, 30, 10), c(18, 22), c(33, 27, 30), c(45, 55, 50, 40), c(9, 9), c(14, 28, 7),
              c(75, 50), c(11, 13, 17, 19, 23), c(26, 24), c(5, 50), c(16, 16, 16), c(90, 100, 80),
              c(4, 4, 4, 4), c(35, 30, 25))
for (i in seq_along(gdims)) {
  kind <- kinds[(i - 1) %% length(kinds) + 1]
  groups <- lapply(seq_along(gdims[[i]]), function(j) gen(gdims[[i]][j], kind) * j + 0.4 * j)
  games_howell[[i]] <- list(id = scalar(i), groups = groups, conf_level = scalar(c(0.95, 0.9, 0.99)[(i - 1) %% 3 + 1]))
}
ws <- split(warpbreaks$breaks, warpbreaks$tension)
games_howell[[length(games_howell) + 1]] <- list(id = scalar(length(games_howell) + 1), groups = unname(ws),
                                                 conf_level = scalar(0.95), data = scalar("warpbreaks"))

# ---- binary outcomes: Cochran's Q data, McNemar on the first two columns ------
binary <- list()
bdims <- list(c(5, 2), c(8, 3), c(10, 2), c(12, 4), c(15, 3), c(20, 2), c(20, 5), c(25, 3), c(30, 4),
              c(40, 2), c(50, 3), c(60, 6), c(80, 2), c(100, 4), c(150, 3), c(200, 2), c(7, 3), c(9, 4),
              c(11, 2), c(14, 5), c(18, 3), c(22, 2), c(35, 4), c(45, 3), c(55, 2), c(65, 5), c(75, 3),
              c(90, 2), c(120, 4), c(6, 3))
for (i in seq_along(bdims)) {
  n <- bdims[[i]][1]
  k <- bdims[[i]][2]
  p <- plogis(rnorm(n, 0, 1.2)) %o% rep(1, k) * matrix(rep(seq(0.6, 1.2, length.out = k), each = n), n, k)
  m <- matrix(rbinom(n * k, 1, pmin(p, 0.98)), n, k)
  if (sum(m[, 1] != m[, 2]) == 0) m[1, 1] <- 1 - m[1, 1]
  tab <- table(factor(m[, 1], levels = 0:1), factor(m[, 2], levels = 0:1))
  one <- function(correct) {
    r <- mcnemar.test(tab, correct = correct)
    list(statistic = scalar(unname(r$statistic)), p = scalar(r$p.value))
  }
  binary[[i]] <- list(id = scalar(i), n = scalar(n), k = scalar(k), values = as.vector(t(m)),
                      b = scalar(tab[2, 1]), c = scalar(tab[1, 2]),
                      mcnemar = one(TRUE), mcnemar_uncorrected = one(FALSE))
}

writeLines(to_json17(list(shapiro = shapiro, levene = levene, games_howell = games_howell, binary = binary)),
           file.path(here, "..", "fixtures", "nonparametric_assumptions.json"))
cat("wrote tests/fixtures/nonparametric_assumptions.json\n")
