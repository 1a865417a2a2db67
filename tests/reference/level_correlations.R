# Reference values for tests/it/realdata_levels.rs: Pearson's r of rt and acc within
# each congruency level of afex's stroop means (tests/fixtures/realdata/stroop_means.csv,
# one row per participant and level), as cor.test gives them, with the p-values
# adjusted over the two levels (p.adjust, Holm and Bonferroni). Run from the
# repository root:
#   Rscript tests/reference/level_correlations.R > tests/fixtures/level_correlations.json
library(jsonlite)
d <- read.csv("tests/fixtures/realdata/stroop_means.csv")
out <- list()
for (level in unique(d$congruency)) {
  s <- d[d$congruency == level, ]
  s <- s[complete.cases(s$rt, s$acc), ]
  ct <- cor.test(s$rt, s$acc)
  out[[level]] <- list(
    r = unname(ct$estimate), t = unname(ct$statistic), df = unname(ct$parameter),
    p = ct$p.value, ci_low = ct$conf.int[1], ci_high = ct$conf.int[2], n = nrow(s)
  )
}
p <- sapply(out, function(x) x$p)
holm <- p.adjust(p, "holm")
bonferroni <- p.adjust(p, "bonferroni")
for (level in names(out)) {
  out[[level]]$p_holm <- holm[[level]]
  out[[level]]$p_bonferroni <- bonferroni[[level]]
}
# the 90 % interval of the first level, to check --conf-level
s <- d[d$congruency == names(out)[1], ]
ct90 <- cor.test(s$rt, s$acc, conf.level = 0.90)
out[["conf90"]] <- list(level = names(out)[1], ci_low = ct90$conf.int[1], ci_high = ct90$conf.int[2])
cat(toJSON(out, auto_unbox = TRUE, digits = NA, pretty = TRUE), "\n")
