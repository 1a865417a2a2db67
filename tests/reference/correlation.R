# Reference values for src/stats/correlation.rs, computed with base R.
#
# Called by tests/reference/correlation.py (which generates the data and adds the
# SciPy values); not meant to be run on its own:
#   Rscript tests/reference/correlation.R input.json output.json
#
# Pearson: cor.test(x, y, method = "pearson", conf.level = c) -> r, t, df, p, Fisher-z CI
#          (no CI when n = 3: cor.test returns none).
# Spearman: cor(x, y, method = "spearman") -> rho (the p of cor.test is exact/AS 89 for
#          small samples, so the p reference is SciPy's spearmanr instead).
# Matrices: cor(M, method = ...) for r; cor.test per pair for Pearson p.
suppressPackageStartupMessages(library(jsonlite))

args <- commandArgs(trailingOnly = TRUE)
input <- fromJSON(args[1], simplifyVector = FALSE)

num <- function(v) as.numeric(unlist(v))

pairs <- lapply(input$pairs, function(case) {
  x <- num(case$x)
  y <- num(case$y)
  ct <- cor.test(x, y, method = "pearson", conf.level = case$conf_level)
  ci <- if (is.null(ct$conf.int)) list(NULL, NULL) else as.list(unname(ct$conf.int))
  list(
    name = case$name,
    pearson = list(
      r = unname(ct$estimate), t = unname(ct$statistic), df = unname(ct$parameter),
      p = ct$p.value, ci_low = ci[[1]], ci_high = ci[[2]], n = length(x)
    ),
    spearman_rho = cor(x, y, method = "spearman")
  )
})

matrices <- lapply(input$matrices, function(case) {
  m <- sapply(case$vars, num)
  method <- case$method
  r <- unname(cor(m, method = method))
  k <- ncol(m)
  p <- matrix(0, k, k)
  if (method == "pearson") {
    for (i in seq_len(k)) for (j in seq_len(k)) {
      if (i != j) p[i, j] <- cor.test(m[, i], m[, j], method = "pearson")$p.value
    }
  }
  list(name = case$name, r = r, p_pearson = p)
})

out <- list(R_version = R.version.string, pairs = pairs, matrices = matrices)
writeLines(toJSON(out, digits = NA, auto_unbox = TRUE, null = "null", matrix = "rowmajor"), args[2])
