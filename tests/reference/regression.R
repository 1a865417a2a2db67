# Reference values for src/stats/regression.rs, computed with base R.
#
# Called by tests/reference/regression.py (which generates the data); not meant to be
# run on its own:
#   Rscript tests/reference/regression.R input.json output.json
#
# For each case: fit <- lm(y ~ x); summary(fit) gives the coefficients, their standard
# errors, sigma (residual SD) and r.squared; predict(fit, data.frame(x = grid),
# interval = "confidence", level = conf_level) gives the mean-response band.
# t_crit = qt((1 + conf_level)/2, n - 2) is passed back for the exact-arithmetic
# reference that regression.py computes alongside.
suppressPackageStartupMessages(library(jsonlite))

args <- commandArgs(trailingOnly = TRUE)
input <- fromJSON(args[1], simplifyVector = FALSE)
num <- function(v) as.numeric(unlist(v))

cases <- lapply(input$cases, function(case) {
  x <- num(case$x)
  y <- num(case$y)
  fit <- lm(y ~ x)
  s <- summary(fit)
  co <- coef(s)
  grid <- num(case$grid)
  band <- predict(fit, data.frame(x = grid), interval = "confidence", level = case$conf_level)
  list(
    name = case$name,
    intercept = co[1, 1], slope = co[2, 1],
    intercept_se = co[1, 2], slope_se = co[2, 2],
    residual_sd = s$sigma, r_squared = s$r.squared,
    df = fit$df.residual, n = length(x),
    x_mean = mean(x), y_mean = mean(y), sxx = sum((x - mean(x))^2),
    t_crit = qt((1 + case$conf_level) / 2, fit$df.residual),
    band = list(x = grid, fit = unname(band[, "fit"]),
                lower = unname(band[, "lwr"]), upper = unname(band[, "upr"]))
  )
})

out <- list(R_version = R.version.string, cases = cases)
writeLines(toJSON(out, digits = NA, auto_unbox = TRUE), args[2])
