# Reference values for src/stats/omega.rs, computed with R's psych package.
#
# Called by tests/reference/omega.py (which generates the data and the tightly
# converged values); not meant to be run on its own:
#   Rscript tests/reference/omega.R input.json output.json
#
# Each case's items (one array per item) have `shift` subtracted and are divided by
# `unit` first (exact in double precision; correlations do not change). Then
#   psych::omega(x, nfactors = 1, plot = FALSE)  -> omega.tot, omega_h
#   psych::fa(cor(x), nfactors = 1, fm = "minres") -> loadings (signed)
# psych's minres is an L-BFGS-B optimisation with its default tolerance, so its values
# agree with the fixed point of the same criterion to about 1e-6 only.
suppressPackageStartupMessages({
  library(jsonlite)
  library(psych)
})

args <- commandArgs(trailingOnly = TRUE)
input <- fromJSON(args[1], simplifyVector = FALSE)
num <- function(v) as.numeric(unlist(v))

cases <- lapply(input$cases, function(case) {
  x <- sapply(case$items, function(v) (num(v) - case$shift) / case$unit)
  colnames(x) <- paste0("item", seq_len(ncol(x)))
  invisible(capture.output(suppressWarnings(suppressMessages({
    o <- psych::omega(x, nfactors = 1, plot = FALSE)
    f <- psych::fa(cor(x), nfactors = 1, fm = "minres")
  }))))
  list(name = case$name, omega_total = o$omega.tot, omega_h = o$omega_h,
       loadings = unname(as.numeric(f$loadings[, 1])))
})

out <- list(R_version = R.version$version.string,
            psych_version = as.character(packageVersion("psych")),
            cases = cases)
writeLines(toJSON(out, digits = NA, auto_unbox = TRUE), args[2])
