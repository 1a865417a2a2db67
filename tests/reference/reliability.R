# Reference values for src/stats/reliability.rs, computed with R's psych package.
#
# Called by tests/reference/reliability.py (which generates the data and adds the
# pingouin values); not meant to be run on its own:
#   Rscript tests/reference/reliability.R input.json output.json
#
# Items listed in `reverse` are reverse-keyed here first as min + max - x on the
# case's scale. Then psych::alpha(items, check.keys = FALSE) gives
#   total$raw_alpha      -> alpha
#   total$std.alpha      -> alpha_std
#   alpha.drop$raw_alpha -> alpha_if_deleted (only for k >= 3: for two items psych
#                           reports a covariance ratio there, not an alpha)
#   item.stats$r.drop    -> item_total_corrected
# psych's own Feldt interval (alpha$feldt) is not used: the CI reference is pingouin.
suppressPackageStartupMessages({
  library(jsonlite)
  library(psych)
})

args <- commandArgs(trailingOnly = TRUE)
input <- fromJSON(args[1], simplifyVector = FALSE)
num <- function(v) as.numeric(unlist(v))

cases <- lapply(input$cases, function(case) {
  m <- sapply(case$items, num)
  scale <- num(case$scale)
  for (j in num(case$reverse)) m[, j + 1] <- scale[1] + scale[2] - m[, j + 1]
  colnames(m) <- paste0("item", seq_len(ncol(m)))
  # capture.output: psych prints advice about negatively correlated items.
  invisible(capture.output(
    a <- suppressWarnings(suppressMessages(psych::alpha(as.data.frame(m), check.keys = FALSE)))
  ))
  k <- ncol(m)
  list(
    name = case$name,
    alpha = a$total$raw_alpha,
    alpha_std = a$total$std.alpha,
    alpha_if_deleted = if (k >= 3) I(a$alpha.drop$raw_alpha) else I(numeric(0)),
    item_total_corrected = I(a$item.stats$r.drop),
    k = k, n = nrow(m)
  )
})

out <- list(R_version = R.version.string, psych_version = as.character(packageVersion("psych")), cases = cases)
writeLines(toJSON(out, digits = NA, auto_unbox = TRUE), args[2])
