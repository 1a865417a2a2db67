# Reference values of the kitchen latency sweep's summary
# (src/models/kitchen/sweep.rs: summarise), tests/it/kitchen_sweep.rs:
#   Rscript tests/reference/kitchen_latency_sweep.R   (from the repository root)
# Needs: r-base-core. Writes tests/fixtures/kitchen_latency_sweep.json: made-up
# teacher rows (two latencies × two cells, 2 to 9 teachers a cell) and, per
# latency × cell × metric, the mean with t.test()'s interval, or for the
# yes/no metrics the share with prop.test(correct = FALSE)'s Wilson interval.
args <- commandArgs(trailingOnly = FALSE)
here <- dirname(normalizePath(sub("^--file=", "", args[grep("^--file=", args)])))
source(file.path(here, "json17.R"))
set.seed(20050709)

rows <- list()
for (latency in c(0.6, 2.4)) {
  for (cell in c("plain", "undo")) {
    n <- if (latency == 0.6 && cell == "undo") 2 else sample(3:9, 1)
    fg <- rbinom(n, 1, if (cell == "undo") 0.6 else 0.3)
    if (latency == 2.4 && cell == "plain") fg <- rep(0, n)  # a share of 0 (Wilson's lower end)
    if (latency == 0.6 && cell == "undo") fg <- c(1, 1)       # a share of 1
    at <- ifelse(fg == 1, sample(40:600, n, replace = TRUE), 601)
    for (i in seq_len(n)) {
      rows[[length(rows) + 1]] <- list(
        latency = scalar(latency), condition = scalar(cell),
        misattributed_share = scalar(round(runif(1, 0, latency / 5), 6)),
        first_goal_reached = scalar(fg[i]), actions_to_first_goal = scalar(at[i]),
        goals = scalar(if (fg[i] == 1) rpois(1, 3) + 1 else 0),
        learned = scalar(if (fg[i] == 1) rbinom(1, 1, 0.5) else 0))
    }
  }
}
df <- do.call(rbind, lapply(rows, function(r) as.data.frame(lapply(r, unclass))))
metrics <- c("misattributed_share", "first_goal_reached", "actions_to_first_goal", "goals", "learned")
binary <- c("first_goal_reached", "learned")
expected <- list()
for (latency in c(0.6, 2.4)) {
  for (cell in c("plain", "undo")) {
    d <- df[df$latency == latency & df$condition == cell, ]
    for (m in metrics) {
      x <- d[[m]]
      if (m %in% binary) {
        ci <- suppressWarnings(prop.test(sum(x), length(x), correct = FALSE, conf.level = 0.9))$conf.int
        mean <- sum(x) / length(x)
      } else if (sd(x) == 0) {
        ci <- c(x[1], x[1])  # a constant cell: an interval of zero width (t.test refuses it)
        mean <- x[1]
      } else {
        ci <- t.test(x, conf.level = 0.9)$conf.int
        mean <- mean(x)
      }
      expected[[length(expected) + 1]] <- list(
        latency = scalar(latency), condition = scalar(cell), metric = scalar(m),
        teachers = scalar(length(x)), mean = scalar(mean),
        ci_low = scalar(ci[1]), ci_high = scalar(ci[2]))
    }
  }
}
out <- list(conf_level = scalar(0.9), rows = rows, expected = expected)
writeLines(to_json17(out), file.path(here, "..", "fixtures", "kitchen_latency_sweep.json"))
