# Reference values for src/stats/icc.rs, computed with R's psych package.
#
# Called by tests/reference/icc.py (which generates the data, the exact values and
# the pingouin cross-check); not meant to be run on its own:
#   Rscript tests/reference/icc.R input.json output.json
#
# Each case is a targets x raters matrix (row-major in `ratings`, with `n` rows and `k`
# columns), possibly with an offset and a power-of-two unit removed first (`shift`,
# `unit`: exact in double precision, and the ICCs, F and p do not change), because
# aov's least squares lose digits on values such as 1e9 + O(1).
# psych::ICC(x, lmer = FALSE, alpha = 1 - conf_level) gives, per form (rows ICC1, ICC2,
# ICC3, ICC1k, ICC2k, ICC3k): ICC, F, df1, df2, p, lower bound, upper bound; and
# psych's MSB, MSJ, MSE (stats["MS", ]).
suppressPackageStartupMessages({
  library(jsonlite)
  library(psych)
})

args <- commandArgs(trailingOnly = TRUE)
input <- fromJSON(args[1], simplifyVector = FALSE)
num <- function(v) as.numeric(unlist(v))

cases <- lapply(input$cases, function(case) {
  x <- (num(case$ratings) - num(case$shift)) / num(case$unit)
  m <- matrix(x, nrow = case$n, ncol = case$k, byrow = TRUE)
  res <- psych::ICC(m, lmer = FALSE, alpha = 1 - case$conf_level)
  r <- res$results
  list(
    name = case$name,
    icc = r$ICC, F = r$F, df1 = r$df1, df2 = r$df2, p = r$p,
    lower = r[["lower bound"]], upper = r[["upper bound"]],
    ms = unname(res$stats["MS", ])
  )
})

out <- list(R_version = R.version$version.string,
            psych_version = as.character(packageVersion("psych")),
            cases = cases)
writeLines(toJSON(out, digits = NA, auto_unbox = TRUE), args[2])
