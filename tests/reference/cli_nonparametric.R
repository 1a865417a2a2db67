# Reference values of the rank tests and assumption checks that `study analyze
# --nonparametric` reports for the end-to-end fixtures (tests/it/cli_nonparametric.rs):
#   Rscript tests/reference/cli_nonparametric.R   (from the repository root)
# Needs: r-base-core, r-cran-car. Dunn's test and Games-Howell are computed by hand
# (their formulas: Dunn 1964 with the tie-corrected variance; Games & Howell 1976).
suppressPackageStartupMessages(library(car))
out <- "tests/fixtures/cli"
num <- function(x) if (is.na(x)) "null" else formatC(x, digits = 17, format = "g")
obj <- function(...) {
  x <- list(...)
  paste0("{", paste(sprintf('"%s": %s', names(x), vapply(x, function(v) if (is.character(v)) sprintf('"%s"', v) else num(v), "")), collapse = ", "), "}")
}
rec <- c()

# --- within: the participants with every level (P07 is left out, as the analysis does) ---
d <- read.csv(file.path(out, "within.csv"))
lv <- c("patient", "impatient", "leader", "follower")
keep <- names(which(table(d$participant) == 4))
d <- d[d$participant %in% keep, ]
for (m in c("score", "second")) {
  w <- reshape(d[, c("participant", "personality", m)], idvar = "participant", timevar = "personality", direction = "wide")
  mat <- as.matrix(w[, paste0(m, ".", lv)])
  f <- friedman.test(mat)
  n <- nrow(mat); k <- ncol(mat)
  rec <- c(rec, obj(test = "friedman", metric = m, chi2 = unname(f$statistic), df = unname(f$parameter), p = f$p.value,
                    kendall_w = unname(f$statistic) / (n * (k - 1))))
  ps <- c(); rows <- list()
  for (a in 1:(k - 1)) for (b in (a + 1):k) {
    t <- wilcox.test(mat[, a], mat[, b], paired = TRUE, conf.int = TRUE)
    ps <- c(ps, t$p.value)
    rows[[length(rows) + 1]] <- list(a = lv[a], b = lv[b], v = unname(t$statistic), p = t$p.value,
                                     est = unname(t$estimate), lo = t$conf.int[1], hi = t$conf.int[2])
  }
  adj <- p.adjust(ps, "holm")
  for (i in seq_along(rows)) {
    r <- rows[[i]]
    rec <- c(rec, obj(test = "pairwise_wilcoxon", metric = m, a = r$a, b = r$b, w_plus = r$v, p = r$p, p_adj = adj[i],
                      hl_estimate = r$est, hl_ci_low = r$lo, hl_ci_high = r$hi))
  }
  # Shapiro-Wilk of the residuals of the additive participant + level model, per level
  e <- mat - outer(rowMeans(mat), rep(1, k)) - outer(rep(1, n), colMeans(mat)) + mean(mat)
  for (j in 1:k) {
    s <- shapiro.test(e[, j])
    rec <- c(rec, obj(test = "shapiro", metric = m, level = lv[j], W = unname(s$statistic), p = s$p.value))
  }
}

# --- between, two levels ---
d <- read.csv(file.path(out, "between2.csv"))
g <- factor(d$condition, levels = unique(d$condition))
x <- d$meets[g == levels(g)[1]]; y <- d$meets[g == levels(g)[2]]
t <- suppressWarnings(wilcox.test(x, y, conf.int = TRUE))
rec <- c(rec, obj(test = "mann_whitney", metric = "meets", u = unname(t$statistic), p = t$p.value,
                  hl_estimate = unname(t$estimate), hl_ci_low = t$conf.int[1], hl_ci_high = t$conf.int[2],
                  rbc = 2 * unname(t$statistic) / (length(x) * length(y)) - 1))
for (center in c("mean", "median")) {
  l <- leveneTest(d$meets, g, center = get(center))
  rec <- c(rec, obj(test = "levene", metric = "meets", center = center, F = l[1, "F value"], df1 = l[1, "Df"], df2 = l[2, "Df"], p = l[1, "Pr(>F)"]))
}

# --- between, three levels ---
d <- read.csv(file.path(out, "between3.csv"))
g <- factor(d$group, levels = unique(d$group))
kw <- kruskal.test(d$y, g)
N <- nrow(d)
rec <- c(rec, obj(test = "kruskal", metric = "y", H = unname(kw$statistic), df = unname(kw$parameter), p = kw$p.value,
                  eps_sq = unname(kw$statistic) * (N + 1) / (N^2 - 1)))
r <- rank(d$y); ties <- table(d$y); tt <- sum(ties^3 - ties)
mr <- tapply(r, g, mean); ng <- tapply(r, g, length)
base <- N * (N + 1) / 12 - tt / (12 * (N - 1))
zs <- c(); ps <- c(); pr <- list()
for (a in 1:2) for (b in (a + 1):3) {
  z <- (mr[a] - mr[b]) / sqrt(base * (1 / ng[a] + 1 / ng[b]))
  zs <- c(zs, z); ps <- c(ps, 2 * pnorm(-abs(z))); pr[[length(pr) + 1]] <- c(a, b)
}
adj <- p.adjust(ps, "holm")
for (i in seq_along(pr)) {
  rec <- c(rec, obj(test = "dunn", metric = "y", a = levels(g)[pr[[i]][1]], b = levels(g)[pr[[i]][2]], z = unname(zs[i]), p = ps[i], p_adj = adj[i]))
}
for (center in c("mean", "median")) {
  l <- leveneTest(d$y, g, center = get(center))
  rec <- c(rec, obj(test = "levene", metric = "y", center = center, F = l[1, "F value"], df1 = l[1, "Df"], df2 = l[2, "Df"], p = l[1, "Pr(>F)"]))
}
m <- tapply(d$y, g, mean); v <- tapply(d$y, g, var); nn <- tapply(d$y, g, length)
for (a in 1:2) for (b in (a + 1):3) {
  se <- sqrt(v[a] / nn[a] + v[b] / nn[b])
  t <- (m[a] - m[b]) / se
  df <- (v[a] / nn[a] + v[b] / nn[b])^2 / ((v[a] / nn[a])^2 / (nn[a] - 1) + (v[b] / nn[b])^2 / (nn[b] - 1))
  p <- ptukey(sqrt(2) * abs(t), 3, df, lower.tail = FALSE)
  q <- qtukey(0.95, 3, df) / sqrt(2)
  rec <- c(rec, obj(test = "games_howell", metric = "y", a = levels(g)[a], b = levels(g)[b], diff = unname(m[a] - m[b]),
                    se = unname(se), df = unname(df), t = unname(t), p_adj = unname(p), ci_low = unname(m[a] - m[b] - q * se),
                    ci_high = unname(m[a] - m[b] + q * se)))
}
for (j in 1:3) {
  s <- shapiro.test(d$y[g == levels(g)[j]])
  rec <- c(rec, obj(test = "shapiro", metric = "y", level = levels(g)[j], W = unname(s$statistic), p = s$p.value))
}
writeLines(c("[", paste0("  ", rec, collapse = ",\n"), "]"), file.path(out, "nonparametric_expected.json"))
