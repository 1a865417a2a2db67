# Reference values of the survival and contingency kernels (src/stats/survival.rs,
# src/stats/contingency.rs) and of `study analyze --survival/--binary` on a committed
# data set:
#   Rscript tests/reference/survival.R   (from the repository root)
# Needs: r-base-core with the recommended package survival.
# Writes:
#   tests/fixtures/survival/veteran.csv   the Veterans' Administration lung cancer trial
#                                         (survival::veteran, Kalbfleisch & Prentice 1980)
#                                         with a participant id, the arm, a 3-level band
#                                         of the Karnofsky score and prior therapy as 0/1
#   tests/fixtures/survival.json          survfit / survdiff / fisher.test / chisq.test values
suppressPackageStartupMessages(library(survival))
source("tests/reference/json17.R")

dir.create("tests/fixtures/survival", showWarnings = FALSE)

km <- function(time, event, conf.type = "log") {
  f <- survfit(Surv(time, event) ~ 1, conf.type = conf.type)
  tab <- summary(f)$table
  list(
    conf_type = scalar(conf.type),
    time = f$time, n_risk = f$n.risk, events = f$n.event, censored = f$n.censor,
    survival = f$surv,
    se = f$std.err * f$surv,  # summary()'s std.err: Greenwood's SE of S (NaN once S = 0)
    ci_low = f$lower, ci_high = f$upper,
    median = scalar(unname(tab["median"])),
    median_ci_low = scalar(unname(tab["0.95LCL"])),
    median_ci_high = scalar(unname(tab["0.95UCL"]))
  )
}

logrank <- function(time, event, group) {
  g <- factor(group, levels = unique(group))
  d <- survdiff(Surv(time, event) ~ g)
  df <- sum(d$exp > 0) - 1
  list(time = time, event = event, group = as.integer(g) - 1L, k = scalar(nlevels(g)),
       observed = unname(d$obs), expected = unname(d$exp),
       chi2 = scalar(d$chisq), df = scalar(df), p = scalar(pchisq(d$chisq, df, lower.tail = FALSE)))
}

fisher <- function(a, b, c, d) {
  x <- matrix(c(a, c, b, d), 2)  # rows (a, b) and (c, d)
  two <- fisher.test(x)
  less <- fisher.test(x, alternative = "less")
  greater <- fisher.test(x, alternative = "greater")
  list(table = list(c(a, b), c(c, d)),
       p = scalar(two$p.value), p_less = scalar(less$p.value), p_greater = scalar(greater$p.value),
       odds_ratio = scalar(unname(two$estimate)),
       ci = unname(two$conf.int[1:2]), ci_less = unname(less$conf.int[1:2]),
       ci_greater = unname(greater$conf.int[1:2]),
       ci_90 = unname(fisher.test(x, conf.level = 0.9)$conf.int[1:2]))
}

chisq <- function(counts, rows, correct) {
  x <- matrix(counts, nrow = rows, byrow = TRUE)
  r <- suppressWarnings(chisq.test(x, correct = correct))
  list(table = counts, rows = scalar(rows), cols = scalar(ncol(x)), correct = scalar(correct),
       chi2 = scalar(unname(r$statistic)), df = scalar(unname(r$parameter)), p = scalar(r$p.value),
       expected = as.vector(t(r$expected)))
}

# --- Kaplan–Meier: edge cases and the veteran arms ---------------------------------
v <- veteran
km_cases <- list(
  ties = list(time = c(1, 2, 2, 3, 4, 4, 4, 6, 7, 7), event = c(1, 1, 0, 1, 0, 1, 1, 0, 1, 0)),
  last_event = list(time = c(1, 2, 2, 3, 4), event = c(1, 1, 0, 1, 1)),
  all_censored = list(time = c(3, 1, 2, 2), event = c(0, 0, 0, 0)),
  one = list(time = c(5), event = c(1)),
  one_censored = list(time = c(5), event = c(0)),
  flat_half = list(time = c(1, 2, 4, 5), event = c(1, 1, 1, 0)),
  censored_first = list(time = c(0, 1, 1, 2, 3, 5, 8), event = c(0, 1, 1, 0, 1, 1, 0)),
  veteran_standard = list(time = v$time[v$trt == 1], event = v$status[v$trt == 1]),
  veteran_test = list(time = v$time[v$trt == 2], event = v$status[v$trt == 2])
)
km_out <- list()
for (name in names(km_cases)) {
  cs <- km_cases[[name]]
  for (ct in c("log", "log-log", "plain")) {
    r <- km(cs$time, cs$event, ct)
    r$name <- scalar(name)
    r$input_time <- cs$time
    r$input_event <- cs$event
    km_out[[length(km_out) + 1]] <- r
  }
}

# --- log-rank ------------------------------------------------------------------------
band <- cut(v$karno, c(0, 40, 60, 100), labels = c("low", "mid", "high"))
lr_out <- list(
  logrank(c(1, 2, 3, 4, 5, 6), c(1, 0, 1, 1, 0, 1), c("a", "b", "a", "b", "a", "b")),
  # ties of events and censoring at one time, a group without events
  logrank(c(2, 2, 2, 3, 4, 4, 5, 6), c(1, 0, 1, 1, 0, 1, 0, 0), c("a", "a", "b", "b", "c", "a", "c", "c")),
  # a group of one
  logrank(c(1, 3, 4, 5, 7, 9, 2), c(1, 1, 0, 1, 1, 0, 1), c("a", "a", "a", "b", "b", "b", "c")),
  logrank(v$time, v$status, ifelse(v$trt == 1, "standard", "test")),
  logrank(v$time, v$status, as.character(band)),
  logrank(v$time, v$status, as.character(v$celltype))
)

# --- Fisher and chi-squared ----------------------------------------------------------
fisher_out <- list(
  fisher(3, 1, 1, 3), fisher(3, 0, 0, 4), fisher(0, 0, 3, 4), fisher(0, 5, 4, 1),
  fisher(10, 2, 3, 15), fisher(7, 8, 9, 6), fisher(1, 9, 11, 3), fisher(25, 15, 12, 28),
  fisher(2, 2, 2, 2), fisher(0, 10, 10, 0), fisher(5, 0, 3, 2), fisher(60, 40, 35, 65)
)
chisq_out <- list(
  chisq(c(12, 5, 7, 9), 2, TRUE), chisq(c(12, 5, 7, 9), 2, FALSE),
  chisq(c(3, 1, 1, 3), 2, TRUE), chisq(c(2, 2, 2, 2), 2, TRUE),  # |n - E| = 0: no correction
  chisq(c(10, 20, 30, 25, 15, 10), 2, TRUE), chisq(c(0, 5, 4, 1), 2, TRUE),
  chisq(c(8, 2, 5, 5, 1, 9), 3, TRUE)
)

# --- the CLI data set and what `study analyze` must report -----------------------------
vet <- data.frame(participant = sprintf("V%03d", seq_len(nrow(v))),
                  arm = ifelse(v$trt == 1, "standard", "test"), band = as.character(band),
                  time = v$time, status = v$status, prior = as.integer(v$prior == 10),
                  long = as.integer(v$time > 100))
write.csv(vet, "tests/fixtures/survival/veteran.csv", row.names = FALSE, quote = FALSE)
cli <- list()
for (factor in c("arm", "band")) {
  lv <- unique(vet[[factor]])
  per <- list()
  for (l in lv) {
    s <- vet[vet[[factor]] == l, ]
    r <- km(s$time, s$status)
    r$group <- scalar(l)
    per[[length(per) + 1]] <- r
  }
  lr <- logrank(vet$time, vet$status, vet[[factor]])
  bin <- list()
  for (col in c("prior", "long")) {
    counts <- unlist(lapply(lv, function(l) c(sum(vet[[col]][vet[[factor]] == l] == 1),
                                               sum(vet[[col]][vet[[factor]] == l] == 0))))
    entry <- list(metric = scalar(col), chi = chisq(counts, length(lv), TRUE))
    if (length(lv) == 2) entry$fisher <- fisher(counts[1], counts[2], counts[3], counts[4])
    bin[[length(bin) + 1]] <- entry
  }
  cli[[factor]] <- list(levels = lv, kaplan_meier = per,
                        logrank = list(observed = lr$observed, expected = lr$expected, chi2 = lr$chi2,
                                       df = lr$df, p = lr$p),
                        binary = bin)
}

out <- list(kaplan_meier = km_out, logrank = lr_out, fisher = fisher_out, chisq = chisq_out, cli = cli)
writeLines(to_json17(out), "tests/fixtures/survival.json")
cat("wrote tests/fixtures/survival.json and tests/fixtures/survival/veteran.csv\n")
