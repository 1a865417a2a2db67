# Regenerates the end-to-end fixtures for `study analyze` (tests/cli_analyze.rs):
# three long-format CSV files and the values R reports for them.
#   Rscript tests/reference/cli_examples.R   (from the repository root)
# Needs: r-base-core, r-cran-afex, r-cran-emmeans, r-cran-psych.
suppressPackageStartupMessages({ library(afex); library(emmeans); library(psych) })
set.seed(20261212)
out <- "tests/fixtures/cli"
dir.create(out, showWarnings = FALSE, recursive = TRUE)
num <- function(x) formatC(x, digits = 17, format = "g")
kv <- function(name, x) sprintf('"%s": %s', name, num(x))

# --- within: 13 participants x 4 levels, one participant misses a level ---
n <- 13; lv <- c("patient", "impatient", "leader", "follower")
subj <- rep(sprintf("P%02d", 1:n), each = 4)
pers <- rep(lv, n)
base <- rep(rnorm(n, 50, 8), each = 4)
eff <- rep(c(0, 3, -2, 6), n)
noise <- rnorm(4 * n, 0, rep(c(2, 4, 6, 9), n))  # unequal variances: non-spherical
score <- round(base + eff + noise, 3)
second <- round(0.5 * score + rnorm(4 * n, 0, 3), 3)
d <- data.frame(participant = subj, personality = pers, score = score, second = second)
d <- d[!(d$participant == "P07" & d$personality == "leader"), ]  # incomplete participant
write.csv(d, file.path(out, "within.csv"), row.names = FALSE, quote = FALSE)
dc <- d[d$participant != "P07", ]
dc$personality <- factor(dc$personality, levels = lv)
res <- c()
for (m in c("score", "second")) {
  a <- aov_ez("participant", m, dc, within = "personality", include_aov = TRUE)
  s <- summary(a)
  uni <- s$univariate.tests; sph <- s$sphericity.tests; pc <- s$pval.adjustments
  e <- emmeans(a, ~ personality, model = "univariate")
  pr <- summary(pairs(e, adjust = "tukey"))
  res <- c(res, sprintf('"%s": {%s, %s, %s, %s, %s, %s, %s, "tukey_p": [%s], "tukey_diff": [%s]}', m,
    kv("F", uni["personality", "F value"]), kv("p", uni["personality", "Pr(>F)"]),
    kv("mauchly_w", sph["personality", "Test statistic"]), kv("mauchly_p", sph["personality", "p-value"]),
    kv("eps_gg", pc["personality", "GG eps"]), kv("p_gg", pc["personality", "Pr(>F[GG])"]),
    kv("mse", uni["personality", "Error SS"] / uni["personality", "den Df"]),
    paste(num(pr$p.value), collapse = ", "), paste(num(pr$estimate), collapse = ", ")))
}
dd <- aggregate(cbind(score, second) ~ participant + personality, dc, mean)
ct <- cor.test(dc$score, dc$second)
res <- c(res, sprintf('"correlate": {%s, %s}', kv("r", ct$estimate), kv("p", ct$p.value)))
writeLines(c("{", paste(res, collapse = ",\n"), "}"), file.path(out, "within_expected.json"))

# --- between, two groups with questionnaire items ---
g <- rep(c("C1", "C2"), c(14, 14))
latent <- rnorm(28)
items <- sapply(1:5, function(i) pmin(5, pmax(1, round(3 + 0.8 * latent + rnorm(28, 0, 0.8)))))
colnames(items) <- paste0("ec", 1:5)
meets <- round(c(rnorm(14, 3.3, 0.9), rnorm(14, 3.9, 0.5)), 2)
b2 <- data.frame(participant = sprintf("S%02d", 1:28), condition = g, meets = meets, items)
write.csv(b2, file.path(out, "between2.csv"), row.names = FALSE, quote = FALSE)
w <- t.test(meets[g == "C1"], meets[g == "C2"])
st <- t.test(meets[g == "C1"], meets[g == "C2"], var.equal = TRUE)
al <- psych::alpha(items, warnings = FALSE)
writeLines(c("{",
  sprintf('"welch": {%s, %s, %s, %s, %s},', kv("t", w$statistic), kv("df", w$parameter), kv("p", w$p.value), kv("ci_low", w$conf.int[1]), kv("ci_high", w$conf.int[2])),
  sprintf('"student": {%s, %s, %s},', kv("t", st$statistic), kv("df", st$parameter), kv("p", st$p.value)),
  sprintf('"alpha": {%s, %s}', kv("alpha", al$total$raw_alpha), kv("alpha_std", al$total$std.alpha)),
  "}"), file.path(out, "between2_expected.json"))

# --- between, three groups of unequal size ---
g3 <- rep(c("low", "mid", "high"), c(8, 11, 9))
y3 <- round(c(rnorm(8, 10, 1), rnorm(11, 11, 2), rnorm(9, 13, 3)), 3)
b3 <- data.frame(id = sprintf("Q%02d", 1:28), group = g3, y = y3)
write.csv(b3, file.path(out, "between3.csv"), row.names = FALSE, quote = FALSE)
f3 <- factor(g3, levels = c("low", "mid", "high"))
av <- summary(aov(y3 ~ f3))[[1]]
wa <- oneway.test(y3 ~ f3)
tk <- TukeyHSD(aov(y3 ~ f3))$f3
writeLines(c("{",
  sprintf('"anova": {%s, %s},', kv("F", av[1, "F value"]), kv("p", av[1, "Pr(>F)"])),
  sprintf('"welch_anova": {%s, %s, %s},', kv("F", wa$statistic), kv("df2", wa$parameter[2]), kv("p", wa$p.value)),
  sprintf('"tukey_diff": [%s], "tukey_p": [%s]', paste(num(tk[, "diff"]), collapse = ", "), paste(num(tk[, "p adj"]), collapse = ", ")),
  "}"), file.path(out, "between3_expected.json"))
