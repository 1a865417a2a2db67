# Times R on the dataset the Rust benchmarks use; prints JSON for peers.py.
#
# Usage (peers.sh runs this): Rscript peers.R DATA.csv
#
# - afex: aov_ez(id, dv, data, within) + summary() (Mauchly, GG, HF);
# - base R: summary(aov(value ~ level + Error(subject/level)));
# - the rank tests and Shapiro-Wilk: friedman.test, wilcox.test (paired and
#   two-sample, conf.int = TRUE; exact for 50 distinct values), shapiro.test;
# - afex aov_ez on the 2 x 2 within (n = 20) and 2 between x 3 within (n = 30) designs.
#
# Each figure is the median over 7 rounds of the mean time per call in a
# round of `reps` calls (reps chosen so that a round takes ~0.2 s or more).

suppressPackageStartupMessages(library(afex))
args <- commandArgs(trailingOnly = TRUE)
if (length(args) != 1) stop("usage: Rscript peers.R DATA.csv")
data_dir <- dirname(args[1])
d <- read.csv(args[1], stringsAsFactors = TRUE)
d$level <- factor(d$level, levels = unique(as.character(d$level)))

afex_call <- function() suppressWarnings(summary(aov_ez("subject", "value", d, within = "level")))
aov_call <- function() summary(aov(value ~ level + Error(subject / level), data = d))

per_call <- function(f) {
  reps <- 1
  repeat {
    t <- system.time(for (i in seq_len(reps)) f())[["elapsed"]]
    if (t >= 0.2 || reps >= 1e6) break
    reps <- reps * 2
  }
  rounds <- vapply(1:7, function(r) system.time(for (i in seq_len(reps)) f())[["elapsed"]] / reps, 0)
  median(rounds)
}

fit <- suppressMessages(aov_ez("subject", "value", d, within = "level"))
s <- suppressWarnings(summary(fit))
gg <- s$pval.adjustments
F <- s$univariate.tests["level", "F value"]
p_gg <- gg["level", "Pr(>F[GG])"]

t_afex <- suppressMessages(per_call(afex_call))
t_aov <- per_call(aov_call)

# The rank tests and Shapiro-Wilk on the data of benches/stats.rs (make_data.py).
wide <- reshape(d[, c("subject", "level", "value")], idvar = "subject", timevar = "level", direction = "wide")
m <- as.matrix(wide[, -1])
pairs <- read.csv(file.path(data_dir, "np_pairs_n30.csv"))
ex <- read.csv(file.path(data_dir, "np_exact_n50.csv"))$x
sw <- read.csv(file.path(data_dir, "np_shapiro_n60.csv"))$x
t_friedman <- per_call(function() friedman.test(m))
t_wilcox <- suppressWarnings(per_call(function() wilcox.test(pairs$a, pairs$b, paired = TRUE, conf.int = TRUE)))
t_mw <- suppressWarnings(per_call(function() wilcox.test(pairs$a, pairs$b, conf.int = TRUE)))
t_wilcox_test <- suppressWarnings(per_call(function() wilcox.test(pairs$a, pairs$b, paired = TRUE)))
t_mw_test <- suppressWarnings(per_call(function() wilcox.test(pairs$a, pairs$b)))
t_exact <- per_call(function() wilcox.test(ex, exact = TRUE, conf.int = TRUE))
t_shapiro <- per_call(function() shapiro.test(sw))

# The factorial designs (afex aov_ez with its sphericity corrections).
w22 <- read.csv(file.path(data_dir, "factorial_within_2x2_n20.csv"), stringsAsFactors = TRUE)
m23 <- read.csv(file.path(data_dir, "factorial_mixed_2x3_n30.csv"), stringsAsFactors = TRUE)
t_w22 <- suppressMessages(per_call(function() suppressWarnings(summary(aov_ez("subject", "value", w22, within = c("a", "b"))))))
t_m23 <- suppressMessages(per_call(function() suppressWarnings(summary(aov_ez("subject", "value", m23, within = "time", between = "group")))))

cat(sprintf(
  paste0('{"version": "%s", "afex": "%s", "F": %.17g, "p_gg": %.17g, "afex_seconds": %.6g, "aov_seconds": %.6g, ',
         '"friedman_seconds": %.6g, "wilcox_paired_seconds": %.6g, "mann_whitney_seconds": %.6g, ',
         '"wilcox_exact_seconds": %.6g, "shapiro_seconds": %.6g, "afex_within_2x2_seconds": %.6g, ',
         '"afex_mixed_2x3_seconds": %.6g, "wilcox_paired_test_seconds": %.6g, "mann_whitney_test_seconds": %.6g}\n'),
  paste(R.version$major, R.version$minor, sep = "."), as.character(packageVersion("afex")),
  F, p_gg, t_afex, t_aov, t_friedman, t_wilcox, t_mw, t_exact, t_shapiro, t_w22, t_m23, t_wilcox_test, t_mw_test
))
