# Questionnaire fixtures for tests/it/realdata_inputs.rs (run from tests/fixtures/realdata/):
#   bfi_ac.csv: psych::bfi, the first 300 participants with all ten agreeableness (A1-A5)
#     and conscientiousness (C1-C5) items (A1, C4, C5 are reverse-keyed in psych's keys).
# Prints psych::alpha with keys for both scales, and without keys for A (A1 not reversed),
# as JSON on stdout (tests/fixtures/realdata_scales.json).
library(psych)
d <- bfi[complete.cases(bfi[, c(paste0("A", 1:5), paste0("C", 1:5))]), c(paste0("A", 1:5), paste0("C", 1:5))]
d <- head(d, 300)
d <- cbind(participant = rownames(d), d)
write.csv(d, "bfi_ac.csv", row.names = FALSE)
a <- psych::alpha(d[, paste0("A", 1:5)], keys = c("A1"), warnings = FALSE)
c <- psych::alpha(d[, paste0("C", 1:5)], keys = c("C4", "C5"), warnings = FALSE)
u <- suppressWarnings(psych::alpha(d[, paste0("A", 1:5)], check.keys = FALSE, warnings = FALSE))
cat(sprintf('{"A": {"alpha": %.15g, "drop": [%s]}, "C": {"alpha": %.15g}, "A_unkeyed": {"alpha": %.15g, "r_drop_A1": %.15g}, "n": %d}\n',
  a$total$raw_alpha, paste(sprintf("%.15g", a$alpha.drop$raw_alpha), collapse = ", "),
  c$total$raw_alpha, u$total$raw_alpha, u$item.stats$r.drop[1], nrow(d)))
