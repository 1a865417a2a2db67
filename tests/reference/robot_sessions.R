# The shipped 2 x 3 mixed data set data/robot_sessions.csv and the reference values
# of its analysis (tests/fixtures/robot_sessions.json).
#
# Data: a generated human-robot collaboration study. 24 participants (11 and 13 in
# the two groups) work with a robot whose explanations are either "none" or
# "verbal" (between), in three sessions s1, s2, s3 (within). Per participant and
# session: trust (mean of a 7-point scale, a participant effect, a rise over the
# sessions that is steeper with verbal explanations, AR(1)-correlated noise) and
# completion_time (seconds, falling with practice, with non-spherical noise).
#
# Reference: afex::aov_ez(type = 3) with anova_table = list(correction = "none",
# es = c("ges", "pes")) for F, df, MSE, p, ges, pes; summary() of its Anova for
# Mauchly's W and p and the GG and HF epsilons (HF uncapped) and corrected p;
# emmeans(model = "multivariate") for ~ F of every factor and ~ F | (the other),
# with pairs(adjust = "tukey", "holm", "bonferroni"); the same with
# model = "univariate" on the aov object (include_aov = TRUE).
#
# Run from the crate root:  Rscript tests/reference/robot_sessions.R
suppressMessages({library(afex); library(emmeans); library(car)})
source("tests/reference/json17.R")
afex_options(include_aov = TRUE)
set.seed(20261217)

groups <- c(rep("none", 11), rep("verbal", 13))
n <- length(groups)
sessions <- c("s1", "s2", "s3")
rows <- list()
for (i in seq_len(n)) {
  verbal <- groups[i] == "verbal"
  person <- rnorm(1, 0, 0.7)
  e <- numeric(3); e[1] <- rnorm(1, 0, 0.5)
  for (k in 2:3) e[k] <- 0.6 * e[k - 1] + rnorm(1, 0, 0.4)
  trust <- 3.8 + person + c(0, 0.3, 0.5) + verbal * c(0, 0.5, 0.9) + e
  trust <- pmin(7, pmax(1, round(trust * 6) / 6))
  speed <- rnorm(1, 0, 8)
  time <- 95 + speed + c(0, -9, -14) + verbal * c(2, -2, -4) + rnorm(3, 0, c(3, 6, 10))
  for (k in 1:3) {
    rows[[length(rows) + 1]] <- data.frame(
      participant = sprintf("P%02d", i), explanation = groups[i], session = sessions[k],
      trust = round(trust[k], 4), completion_time = round(time[k], 1))
  }
}
d <- do.call(rbind, rows)
write.csv(d, "data/robot_sessions.csv", row.names = FALSE, quote = FALSE)

d <- read.csv("data/robot_sessions.csv")
d$explanation <- factor(d$explanation, levels = c("none", "verbal"))
d$session <- factor(d$session, levels = sessions)

metric <- function(y) {
  a <- suppressMessages(aov_ez("participant", y, d, within = "session", between = "explanation", type = 3,
    anova_table = list(correction = "none", es = c("ges", "pes"))))
  tab <- a$anova_table
  s <- summary(a$Anova, multivariate = FALSE)
  adj <- s$pval.adjustments
  st <- s$sphericity.tests
  effects <- list()
  for (e in rownames(tab)) {
    r <- list(effect = scalar(e), df1 = scalar(tab[e, "num Df"]), df2 = scalar(tab[e, "den Df"]),
              mse = scalar(tab[e, "MSE"]), F = scalar(tab[e, "F"]), p = scalar(tab[e, "Pr(>F)"]),
              generalized_eta_sq = scalar(tab[e, "ges"]), partial_eta_sq = scalar(tab[e, "pes"]))
    if (e %in% rownames(adj)) {
      r$eps_gg <- scalar(adj[e, "GG eps"]); r$p_gg <- scalar(adj[e, "Pr(>F[GG])"])
      r$eps_hf <- scalar(adj[e, "HF eps"]); r$p_hf <- scalar(adj[e, "Pr(>F[HF])"])
      r$mauchly_w <- scalar(st[e, "Test statistic"]); r$mauchly_p <- scalar(st[e, "p-value"])
    }
    effects[[length(effects) + 1]] <- r
  }
  contrasts <- list()
  for (model in c("multivariate", "univariate")) {
    for (spec in list(c("explanation"), c("session"), c("session", "explanation"), c("explanation", "session"))) {
      f <- if (length(spec) == 1) as.formula(paste("~", spec)) else as.formula(paste("~", spec[1], "|", spec[2]))
      emm <- suppressMessages(emmeans(a, f, model = model))
      for (adjust in c("tukey", "holm", "bonferroni")) {
        p <- as.data.frame(summary(pairs(emm, adjust = adjust)))
        for (i in seq_len(nrow(p))) {
          ab <- strsplit(as.character(p$contrast[i]), " - ")[[1]]
          by <- if (length(spec) == 2) setNames(list(scalar(as.character(p[[spec[2]]][i]))), spec[2]) else structure(list(), names = character(0))
          contrasts[[length(contrasts) + 1]] <- list(
            model = scalar(model), effect = scalar(spec[1]), by = by, adjust = scalar(adjust),
            a = scalar(ab[1]), b = scalar(ab[2]), estimate = scalar(p$estimate[i]), se = scalar(p$SE[i]),
            df = scalar(p$df[i]), t = scalar(p$t.ratio[i]), p_adj = scalar(p$p.value[i]))
        }
      }
      if (model == "multivariate") {
        m <- as.data.frame(summary(emm))
        for (i in seq_len(nrow(m))) {
          by <- if (length(spec) == 2) setNames(list(scalar(as.character(m[[spec[2]]][i]))), spec[2]) else structure(list(), names = character(0))
          contrasts[[length(contrasts) + 1]] <- list(
            model = scalar("means"), effect = scalar(spec[1]), by = by, level = scalar(as.character(m[[spec[1]]][i])),
            emmean = scalar(m$emmean[i]), se = scalar(m$SE[i]), df = scalar(m$df[i]),
            lower = scalar(m$lower.CL[i]), upper = scalar(m$upper.CL[i]))
        }
      }
    }
  }
  list(metric = scalar(y), effects = effects, contrasts = contrasts)
}

# The one-factor form: session alone (explanation ignored), multivariate model = paired
# t-tests, with Holm and Bonferroni (emmeans; the same p-values as pairwise.t.test(paired = TRUE)).
one_factor <- function(y) {
  a <- suppressMessages(aov_ez("participant", y, d, within = "session", type = 3))
  emm <- suppressMessages(emmeans(a, ~ session, model = "multivariate"))
  out <- list()
  for (adjust in c("holm", "bonferroni", "tukey")) {
    p <- as.data.frame(summary(pairs(emm, adjust = adjust)))
    for (i in seq_len(nrow(p))) {
      ab <- strsplit(as.character(p$contrast[i]), " - ")[[1]]
      out[[length(out) + 1]] <- list(
        model = scalar("multivariate"), effect = scalar("session"), by = structure(list(), names = character(0)),
        adjust = scalar(adjust), a = scalar(ab[1]), b = scalar(ab[2]), estimate = scalar(p$estimate[i]),
        se = scalar(p$SE[i]), df = scalar(p$df[i]), t = scalar(p$t.ratio[i]), p_adj = scalar(p$p.value[i]))
    }
  }
  list(metric = scalar(y), contrasts = out)
}

out <- list(source = scalar("tests/reference/robot_sessions.R"),
            r_version = scalar(R.version.string),
            afex = scalar(as.character(packageVersion("afex"))),
            emmeans = scalar(as.character(packageVersion("emmeans"))),
            metrics = list(metric("trust"), metric("completion_time")),
            one_factor = list(one_factor("trust")))
# json17 writes an empty named list (a main effect's `by`) as "{:}".
writeLines(gsub("{:}", "{}", to_json17(out), fixed = TRUE), "tests/fixtures/robot_sessions.json")
