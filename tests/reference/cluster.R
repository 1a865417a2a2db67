# Reference leaf orders for src/stats/cluster.rs: R's hclust(method = "average").
#   Rscript tests/reference/cluster.R > tests/fixtures/cluster.json
# Each case: a correlation matrix of random data (seeded), the distance 1 - r
# the correlation heat map clusters on, and hclust(as.dist(1 - r), "average")$order
# (1-based, as R gives it).
suppressPackageStartupMessages(library(jsonlite))
set.seed(20261217)
case <- function(n_rows, n_vars, groups) {
  # variables in `groups` blocks sharing a latent factor, so there is structure to find
  latent <- matrix(rnorm(n_rows * groups), n_rows, groups)
  m <- sapply(seq_len(n_vars), function(j) latent[, (j %% groups) + 1] * runif(1, 0.3, 1.5) + rnorm(n_rows))
  r <- cor(m)
  d <- 1 - r
  list(n = n_vars, d = unname(as.vector(t(d))), order = hclust(as.dist(d), "average")$order)
}
cases <- list(case(60, 5, 2), case(60, 12, 3), case(80, 40, 4), case(60, 60, 6))
cat(toJSON(list(cases = cases), digits = NA, auto_unbox = TRUE))
