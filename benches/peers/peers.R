# Times R on the dataset the Rust benchmarks use; prints JSON for peers.py.
#
# Usage (peers.sh runs this): Rscript peers.R DATA.csv
#
# - afex: aov_ez(id, dv, data, within) + summary() (Mauchly, GG, HF);
# - base R: summary(aov(value ~ level + Error(subject/level))).
#
# Each figure is the median over 7 rounds of the mean time per call in a
# round of `reps` calls (reps chosen so that a round takes ~0.2 s or more).

suppressPackageStartupMessages(library(afex))
args <- commandArgs(trailingOnly = TRUE)
if (length(args) != 1) stop("usage: Rscript peers.R DATA.csv")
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
cat(sprintf(
  '{"version": "%s", "afex": "%s", "F": %.17g, "p_gg": %.17g, "afex_seconds": %.6g, "aov_seconds": %.6g}\n',
  paste(R.version$major, R.version$minor, sep = "."), as.character(packageVersion("afex")),
  F, p_gg, t_afex, t_aov
))
