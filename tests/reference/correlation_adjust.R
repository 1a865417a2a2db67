# The correlation matrix with adjusted p-values, for tests/it/realdata_inputs.rs.
# Run from the repository root:
#   Rscript tests/reference/correlation_adjust.R
# Writes tests/fixtures/realdata/mtcars.csv (R datasets::mtcars, five columns, one
# row per car) and tests/fixtures/correlation_adjust.json: per pair of columns
# (in the order of the matrix's upper triangle, row by row) r and p of cor.test,
# and p.adjust(p, "holm") and p.adjust(p, "bonferroni") over the ten pairs.
suppressPackageStartupMessages(library(jsonlite))
cols <- c("mpg", "wt", "hp", "qsec", "drat")
d <- data.frame(car = rownames(mtcars), mtcars[, cols])
write.csv(d, "tests/fixtures/realdata/mtcars.csv", row.names = FALSE)
pairs <- list()
for (i in 1:(length(cols) - 1)) for (j in (i + 1):length(cols)) {
  ct <- cor.test(d[[cols[i]]], d[[cols[j]]])
  pairs[[length(pairs) + 1]] <- list(x = cols[i], y = cols[j], r = unname(ct$estimate), p = ct$p.value)
}
p <- sapply(pairs, function(q) q$p)
holm <- p.adjust(p, "holm"); bonf <- p.adjust(p, "bonferroni")
for (k in seq_along(pairs)) { pairs[[k]]$holm <- holm[k]; pairs[[k]]$bonferroni <- bonf[k] }
writeLines(toJSON(list(columns = cols, pairs = pairs), digits = NA, auto_unbox = TRUE, pretty = TRUE),
           "tests/fixtures/correlation_adjust.json")
