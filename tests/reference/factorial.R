# Reference values for the factorial within x between ANOVA kernels.
#
# Generates the datasets (fixed seed) and writes tests/fixtures/factorial.json. A case
# holds the design (within and between factors with their numbers of levels), the data
# as the kernel takes it (values: row-major N x w, one row per subject, within cells
# numbered with the last within factor varying fastest; groups: the 0-based
# between-subject cell of each subject, last between factor fastest) and, from R:
#   * r: afex::aov_ez(type = 3, anova_table = list(correction = "none",
#     es = c("ges", "pes"))) for F, df, MSE, p, ges, pes, and summary() of its Anova.mlm
#     (car::summary.Anova.mlm, multivariate = FALSE) for the sums of squares, Mauchly's
#     W and p, the GG and HF epsilons (HF uncapped) and the corrected p-values;
#   * r_type2 / r_type3_lm (between-only designs): car::Anova(lm with contr.sum,
#     type = 2 / 3) sums of squares, F, p, and partial omega^2 by hand from them;
#   * levene_mean / levene_median (between-only designs): car::leveneTest over the cells;
#   * emmeans (the first 12 cases of each family and the R datasets): emmeans() on the
#     afex object with model = "multivariate" (afex's default) for every factor and for
#     the first factor within the levels of the second (~ A | B), pairs() with adjust =
#     "tukey", "holm", "bonferroni" and confint() of those (emmeans gives Bonferroni limits
#     for "holm"). Level indices are 0-based.
# Design families (30 generated datasets each, balanced and unbalanced groups, levels
# 2 to 4, spherical / random / AR(1) / heteroscedastic / near-singular covariances,
# offsets of 1e6 and subject offsets up to 1e5) and R datasets (afex::obk.long,
# afex::md_12.1, warpbreaks, ToothGrowth).
# Afterwards run tests/reference/factorial.py, which adds exact rational values and
# pingouin values to the file.
#
# Run from the crate root:  Rscript tests/reference/factorial.R
suppressMessages({library(jsonlite); library(afex); library(car); library(emmeans)})
afex_options(include_aov = FALSE)
set.seed(20261217)
r4 <- function(x) round(x, 4)
num <- function(x) if (length(x) == 0 || is.na(x)) NULL else unname(x)

# Level index matrix (rows = cells, columns = factors), last factor fastest.
cell_levels <- function(levels) {
  if (length(levels) == 0) return(matrix(0L, 1, 0))
  g <- expand.grid(rev(lapply(levels, function(l) seq_len(l) - 1L)))
  as.matrix(g[, rev(seq_along(levels)), drop = FALSE])
}

# A case from its design and data: values N x w matrix, groups 0-based.
make_case <- function(name, family, within, between, values, groups) {
  list(name = name, family = family,
       within = lapply(names(within), function(f) list(name = f, levels = within[[f]])),
       between = lapply(names(between), function(f) list(name = f, levels = between[[f]])),
       groups = as.integer(groups), values = as.vector(t(values)),
       .within = within, .between = between, .m = values)
}

# Long data frame of a case, factor levels in index order.
long_data <- function(cs) {
  w <- cs$.within; b <- cs$.between; m <- cs$.m
  n <- nrow(m); wl <- cell_levels(unlist(w)); bl <- cell_levels(unlist(b))
  rows <- list()
  for (s in seq_len(n)) {
    d <- data.frame(id = s, y = m[s, ])
    for (j in seq_along(w)) d[[names(w)[j]]] <- wl[, j]
    for (j in seq_along(b)) d[[names(b)[j]]] <- bl[cs$groups[s] + 1, j]
    rows[[s]] <- d
  }
  d <- do.call(rbind, rows)
  d$id <- factor(d$id)
  for (f in c(names(w), names(b))) {
    l <- c(w, b)[[f]]
    d[[f]] <- factor(paste0(f, d[[f]] + 1), levels = paste0(f, seq_len(l)))
  }
  d
}

afex_values <- function(cs) {
  d <- long_data(cs)
  wn <- names(cs$.within); bn <- names(cs$.between)
  a <- suppressMessages(suppressWarnings(aov_ez("id", "y", d,
    within = if (length(wn)) wn else NULL, between = if (length(bn)) bn else NULL, type = 3,
    anova_table = list(correction = "none", es = c("ges", "pes")))))
  tab <- a$anova_table
  eff <- list()
  for (e in rownames(tab)) {
    eff[[e]] <- list(df1 = tab[e, "num Df"], df2 = tab[e, "den Df"], mse = tab[e, "MSE"],
                     F = tab[e, "F"], p = tab[e, "Pr(>F)"], generalized_eta_sq = tab[e, "ges"],
                     partial_eta_sq = tab[e, "pes"])
  }
  sph <- list()
  if (length(wn)) {
    s <- summary(a$Anova, multivariate = FALSE)
    u <- s$univariate.tests
    for (e in names(eff)) {
      eff[[e]]$ss <- u[e, "Sum Sq"]; eff[[e]]$ss_error <- u[e, "Error SS"]
    }
    adj <- s$pval.adjustments
    st <- s$sphericity.tests
    # Without a within effect of more than one df car's adjustment table holds no values.
    if (nrow(st) > 0) for (e in rownames(adj)[!is.na(adj[, "GG eps"])]) {
      eff[[e]]$eps_gg <- num(adj[e, "GG eps"]); eff[[e]]$p_gg <- num(adj[e, "Pr(>F[GG])"])
      eff[[e]]$eps_hf <- num(adj[e, "HF eps"]); eff[[e]]$p_hf <- num(adj[e, "Pr(>F[HF])"])
    }
    if (nrow(st) > 0) for (e in rownames(st)) {
      sph[[e]] <- list(mauchly_w = num(st[e, "Test statistic"]), mauchly_p = num(st[e, "p-value"]))
    }
  } else {
    an <- a$Anova
    for (e in names(eff)) {
      eff[[e]]$ss <- an[e, "Sum Sq"]; eff[[e]]$ss_error <- an["Residuals", "Sum Sq"]
    }
  }
  list(effects = eff, sphericity = sph)
}

between_extras <- function(cs) {
  d <- long_data(cs)
  bn <- names(cs$.between)
  f <- as.formula(paste("y ~", paste(bn, collapse = " * ")))
  ctr <- setNames(rep(list(contr.sum), length(bn)), bn)
  fit <- lm(f, data = d, contrasts = ctr)
  t2 <- Anova(fit, type = 2)
  res <- t2["Residuals", ]
  # Partial omega^2 by hand from car's sums of squares: (SS - df MSE) / (SS + (N - df) MSE).
  omega <- function(ss, df, mse) (ss - df * mse) / (ss + (nrow(d) - df) * mse)
  eff2 <- list()
  for (e in setdiff(rownames(t2), "Residuals")) {
    mse <- res[["Sum Sq"]] / res[["Df"]]
    eff2[[e]] <- list(ss = t2[e, "Sum Sq"], df1 = t2[e, "Df"], df2 = res[["Df"]], mse = mse,
                      F = t2[e, "F value"], p = t2[e, "Pr(>F)"], partial_omega_sq = omega(t2[e, "Sum Sq"], t2[e, "Df"], mse))
  }
  t3 <- Anova(fit, type = 3)
  eff3 <- list()
  for (e in setdiff(rownames(t3), c("Residuals", "(Intercept)"))) {
    mse <- res[["Sum Sq"]] / res[["Df"]]
    eff3[[e]] <- list(ss = t3[e, "Sum Sq"], F = t3[e, "F value"], p = t3[e, "Pr(>F)"],
                      partial_omega_sq = omega(t3[e, "Sum Sq"], t3[e, "Df"], mse))
  }
  lev <- function(center) {
    l <- leveneTest(f, data = d, center = center)
    list(F = l[1, "F value"], df1 = l[1, "Df"], df2 = l[2, "Df"], p = l[1, "Pr(>F)"])
  }
  list(r_type2 = eff2, r_type3_lm = eff3, levene_mean = lev(mean), levene_median = lev(median))
}

# ---- generated datasets ------------------------------------------------------------
# Covariance of the w within cells.
gen_cov <- function(w, type) {
  switch(type,
    spherical = diag(w),
    random = { A <- matrix(rnorm(w * w), w); crossprod(A) / w + diag(w) * 0.1 },
    ar1 = { rho <- runif(1, 0.5, 0.95); rho^abs(outer(1:w, 1:w, "-")) },
    hetero = diag(runif(w, 0.2, 4)^2, nrow = w),
    near_singular = { v <- rnorm(w); outer(v, v) + diag(w) * 1e-3 })
}

gen_case <- function(family, i, within, between) {
  w <- max(1, prod(unlist(within))); g <- max(1, prod(unlist(between)))
  balanced <- i %% 3 == 0
  counts <- if (balanced) rep(sample(3:8, 1), g) else sample(2:10, g, replace = TRUE)
  if (length(between) == 0) counts <- sample(c(w + 2, w + 5, 12, 20), 1)
  if (length(within) == 0 && balanced) counts <- rep(sample(2:6, 1), g)
  n <- sum(counts)
  groups <- rep(seq_len(g) - 1L, counts)
  type <- c("spherical", "random", "ar1", "hetero", "near_singular")[i %% 5 + 1]
  S <- gen_cov(w, type)
  size <- c(0, 0.3, 1, 3)[i %% 4 + 1]
  cell_mu <- matrix(rnorm(g * w, 0, size), g, w)
  Z <- matrix(rnorm(n * w), n, w) %*% chol(S + diag(w) * 1e-12)
  m <- cell_mu[groups + 1, , drop = FALSE] + Z + rnorm(n, 0, runif(1, 0, 2))
  tag <- paste0(type, if (balanced) "_balanced" else "_unbalanced")
  if (i %% 10 == 4) { m <- 1e6 + m; tag <- paste0(tag, "_offset_1e6") }
  if (i %% 10 == 7 && w > 1) { m <- m + 1e5 * seq_len(n); tag <- paste0(tag, "_subject_offsets_1e5") }
  m <- r4(m)
  if (i %% 10 == 4) m <- 1e6 + r4(m - 1e6)
  lv <- paste(c(unlist(between), unlist(within)), collapse = "x")
  make_case(sprintf("%s_%02d_%s_%s", family, i, lv, tag), family, within, between, m, groups)
}

families <- list(
  rm_2x2 = function(i) list(within = list(A = 2, B = 2), between = list()),
  rm_2x3 = function(i) list(within = list(A = 2, B = 3), between = list()),
  rm_3x3 = function(i) list(within = list(A = 3, B = 3), between = list()),
  rm_three_within = function(i) list(within = list(A = 2, B = 2, C = sample(2:3, 1)), between = list()),
  mixed_1b_1w = function(i) list(within = list(T = sample(2:4, 1)), between = list(G = sample(2:3, 1))),
  mixed_2b_1w = function(i) list(within = list(T = sample(2:3, 1)), between = list(G = 2, H = sample(2:3, 1))),
  mixed_1b_2w = function(i) list(within = list(A = 2, B = sample(2:3, 1)), between = list(G = sample(2:3, 1))),
  between_2 = function(i) list(within = list(), between = list(A = sample(2:3, 1), B = sample(2:4, 1))),
  between_3 = function(i) list(within = list(), between = list(A = 2, B = 2, C = sample(2:3, 1)))
)

cases <- list()
for (fam in names(families)) {
  for (i in 0:29) {
    spec <- families[[fam]](i)
    cases[[length(cases) + 1]] <- gen_case(fam, i, spec$within, spec$between)
  }
}

# ---- R datasets ----------------------------------------------------------------------
# A case from a long data frame: subject id, within and between factor columns, dv.
from_long <- function(name, d, id, dv, within, between) {
  wl <- lapply(within, function(f) nlevels(d[[f]])); names(wl) <- within
  bl <- lapply(between, function(f) nlevels(d[[f]])); names(bl) <- between
  ids <- unique(as.character(d[[id]]))
  w <- max(1, prod(unlist(wl)))
  m <- matrix(NA_real_, length(ids), w); groups <- integer(length(ids))
  wst <- if (length(within)) rev(cumprod(rev(c(unlist(wl)[-1], 1)))) else numeric(0)
  bst <- if (length(between)) rev(cumprod(rev(c(unlist(bl)[-1], 1)))) else numeric(0)
  for (r in seq_len(nrow(d))) {
    s <- match(as.character(d[[id]][r]), ids)
    c <- 1 + sum(vapply(seq_along(within), function(j) (as.integer(d[[within[j]]][r]) - 1) * wst[j], 0))
    m[s, c] <- d[[dv]][r]
    groups[s] <- sum(vapply(seq_along(between), function(j) (as.integer(d[[between[j]]][r]) - 1) * bst[j], 0))
  }
  stopifnot(!anyNA(m))
  make_case(name, "r_dataset", wl, bl, m, groups)
}
data(obk.long, package = "afex"); data(md_12.1, package = "afex")
cases[[length(cases) + 1]] <- from_long("obk_long", obk.long, "id", "value", c("phase", "hour"), c("treatment", "gender"))
cases[[length(cases) + 1]] <- from_long("obk_long_phase_by_treatment", aggregate(value ~ id + treatment + phase, obk.long, mean),
                                        "id", "value", c("phase"), c("treatment"))
cases[[length(cases) + 1]] <- from_long("md_12_1", md_12.1, "id", "rt", c("angle", "noise"), character(0))
wb <- warpbreaks; wb$id <- seq_len(nrow(wb))
cases[[length(cases) + 1]] <- from_long("warpbreaks", wb, "id", "breaks", character(0), c("wool", "tension"))
tg <- ToothGrowth; tg$id <- seq_len(nrow(tg)); tg$dose <- factor(tg$dose)
cases[[length(cases) + 1]] <- from_long("toothgrowth", tg, "id", "len", character(0), c("supp", "dose"))
# Unbalanced ToothGrowth: drop some rows.
tgu <- tg[-c(1, 2, 3, 11, 31, 32, 45, 58), ]
cases[[length(cases) + 1]] <- from_long("toothgrowth_unbalanced", tgu, "id", "len", character(0), c("supp", "dose"))

# 0-based level index of a label such as "A3" of factor A.
level_index <- function(f, label) as.integer(sub(paste0("^", f), "", label)) - 1L

emmeans_values <- function(cs) {
  d <- long_data(cs)
  wn <- names(cs$.within); bn <- names(cs$.between)
  a <- suppressMessages(suppressWarnings(aov_ez("id", "y", d,
    within = if (length(wn)) wn else NULL, between = if (length(bn)) bn else NULL, type = 3)))
  emm <- function(f) suppressMessages(if (length(wn)) emmeans(a, f, model = "multivariate") else emmeans(a, f))
  one <- function(spec, by) {
    f <- if (length(by)) as.formula(paste("~", spec, "|", by)) else as.formula(paste("~", spec))
    e <- emm(f)
    s <- as.data.frame(summary(e))
    means <- lapply(seq_len(nrow(s)), function(i) list(
      levels = list(level_index(spec, as.character(s[i, spec]))),
      by_levels = if (length(by)) list(level_index(by, as.character(s[i, by]))) else list(),
      emmean = s$emmean[i], se = s$SE[i], df = s$df[i], lower = s$lower.CL[i], upper = s$upper.CL[i]))
    pairs_of <- function(adj) {
      pr <- suppressMessages(pairs(e, adjust = adj))
      ps <- as.data.frame(summary(pr)); ci <- suppressMessages(as.data.frame(confint(pr)))
      lapply(seq_len(nrow(ps)), function(i) {
        ab <- strsplit(as.character(ps$contrast[i]), " - ", fixed = TRUE)[[1]]
        list(a = list(level_index(spec, ab[1])), b = list(level_index(spec, ab[2])),
             by_levels = if (length(by)) list(level_index(by, as.character(ps[i, by]))) else list(),
             estimate = ps$estimate[i], se = ps$SE[i], df = ps$df[i], t = ps$t.ratio[i], p = ps$p.value[i],
             lower = ci$lower.CL[i], upper = ci$upper.CL[i])
      })
    }
    list(spec = list(spec), by = as.list(by), means = means,
         pairs = list(tukey = pairs_of("tukey"), holm = pairs_of("holm"), bonferroni = pairs_of("bonferroni")))
  }
  all <- c(bn, wn)
  res <- lapply(all, function(f) one(f, character(0)))
  if (length(all) >= 2) res[[length(res) + 1]] <- one(all[1], all[2])
  res
}

out <- lapply(cases, function(cs) {
  r <- afex_values(cs)
  res <- cs[c("name", "family", "within", "between", "groups", "values")]
  res$r <- r
  if (length(cs$.within) == 0) res <- c(res, between_extras(cs))
  if (cs$family == "r_dataset" || as.integer(sub("^[a-z0-9_]*?_([0-9]{2})_.*$", "\\1", cs$name)) < 12)
    res$emmeans <- emmeans_values(cs)
  res
})
fx <- list(description = paste("Factorial (within x between) ANOVA reference values; values row-major N x w",
                               "(last within factor fastest), groups 0-based between cells (last between factor fastest);",
                               "generated by tests/reference/factorial.R (afex/car) and tests/reference/factorial.py",
                               "(exact rational arithmetic, pingouin)"),
           r_version = R.version.string, afex_version = as.character(packageVersion("afex")),
           car_version = as.character(packageVersion("car")), cases = out)
writeLines(toJSON(fx, auto_unbox = TRUE, digits = NA, pretty = TRUE, null = "null", na = "null"),
           "tests/fixtures/factorial.json")
cat(length(out), "cases\n")
