# Reference values of McNemar's test (src/stats/nonparametric/cochran.rs:
# mcnemar, mcnemar_exact_p) and of the binary within tests that `study analyze
# --nonparametric` reports (tests/it/cli_mcnemar.rs):
#   Rscript tests/reference/mcnemar.R   (from the repository root)
# Needs: r-base-core. Writes tests/fixtures/mcnemar.json (kernel cases: the
# discordant counts b, c with mcnemar.test(correct = TRUE/FALSE) and
# binom.test(b, b + c)), tests/fixtures/cli/binary2.csv, binary3.csv and
# tests/fixtures/cli/binary_expected.json (the records of the CLI data:
# McNemar with the exact p below 25 discordant pairs, Cochran's Q by its formula).
args <- commandArgs(trailingOnly = FALSE)
here <- dirname(normalizePath(sub("^--file=", "", args[grep("^--file=", args)])))
source(file.path(here, "json17.R"))
set.seed(20261219)

one <- function(b, c) {
  tab <- matrix(c(7, c, b, 11), 2)  # rows first (0, 1), columns second (0, 1): tab[2, 1] = b
  mc <- mcnemar.test(tab, correct = TRUE)
  mu <- mcnemar.test(tab, correct = FALSE)
  list(b = scalar(b), c = scalar(c),
       chi2 = scalar(unname(mc$statistic)), p_chi2 = scalar(mc$p.value),
       chi2_uncorrected = scalar(unname(mu$statistic)), p_uncorrected = scalar(mu$p.value),
       p_exact = scalar(binom.test(b, b + c)$p.value))
}
pairs <- list(c(1, 0), c(0, 5), c(3, 3), c(1, 8), c(2, 9), c(12, 5), c(24, 0), c(13, 11), c(40, 25),
              c(100, 130), c(499, 501), c(480, 520), c(481, 520), c(700, 650), c(1500, 1580), c(3, 4000))
for (i in 1:24) pairs[[length(pairs) + 1]] <- c(rpois(1, sample(c(3, 10, 40, 300), 1)), rpois(1, sample(c(3, 10, 40, 300), 1)))
pairs <- Filter(function(p) sum(p) > 0, pairs)
cases <- lapply(pairs, function(p) one(p[1], p[2]))

# --- the CLI data: two within levels (McNemar) and three (Cochran's Q) ---
n <- 60
d2 <- data.frame(participant = rep(sprintf("P%02d", 1:n), each = 2), trial = rep(c("before", "after"), n))
s1 <- rbinom(n, 1, 0.35); s2 <- ifelse(runif(n) < 0.55, 1 - s1, s1)  # many discordant pairs
f1 <- rbinom(n, 1, 0.5); f2 <- ifelse(runif(n) < 0.15, 1 - f1, f1)    # few discordant pairs
d2$success <- as.vector(rbind(s1, s2)); d2$kept <- as.vector(rbind(f1, f2))
write.csv(d2, file.path(here, "..", "fixtures", "cli", "binary2.csv"), row.names = FALSE, quote = FALSE)
d3 <- data.frame(participant = rep(sprintf("P%02d", 1:30), each = 3), trial = rep(c("t1", "t2", "t3"), 30))
m3 <- cbind(rbinom(30, 1, 0.3), rbinom(30, 1, 0.5), rbinom(30, 1, 0.7))
d3$success <- as.vector(t(m3))
write.csv(d3, file.path(here, "..", "fixtures", "cli", "binary3.csv"), row.names = FALSE, quote = FALSE)

rec <- list()
for (m in c("success", "kept")) {
  a <- d2[d2$trial == "before", m]; b <- d2[d2$trial == "after", m]
  n10 <- sum(a == 1 & b == 0); n01 <- sum(a == 0 & b == 1)
  r <- one(n10, n01)
  exact <- n10 + n01 < 25
  rec[[length(rec) + 1]] <- list(test = scalar("mcnemar"), metric = scalar(m), a = scalar("before"), b = scalar("after"),
    n10 = scalar(n10), n01 = scalar(n01), chi2 = r$chi2, df = scalar(1), p = scalar(if (exact) r$p_exact else r$p_chi2),
    method = scalar(if (exact) "exact" else "approx"), p_exact = r$p_exact, p_chi2 = r$p_chi2,
    chi2_uncorrected = r$chi2_uncorrected, p_uncorrected = r$p_uncorrected, odds_ratio = scalar(n10 / n01))
}
k <- 3; cj <- colSums(m3); ri <- rowSums(m3); N <- sum(m3)
q <- (k - 1) * (k * sum(cj^2) - N^2) / (k * N - sum(ri^2))
rec[[length(rec) + 1]] <- list(test = scalar("cochran_q"), metric = scalar("success"), Q = scalar(q), df = scalar(k - 1),
                               p = scalar(pchisq(q, k - 1, lower.tail = FALSE)))

writeLines(to_json17(list(cases = cases)), file.path(here, "..", "fixtures", "mcnemar.json"))
writeLines(to_json17(rec), file.path(here, "..", "fixtures", "cli", "binary_expected.json"))
cat("wrote tests/fixtures/mcnemar.json and tests/fixtures/cli/binary*.{csv,json}\n")
