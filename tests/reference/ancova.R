# Reference values of the ANCOVA form of `study analyze` (tests/it/cli_ancova.rs):
#   Rscript tests/reference/ancova.R   (from the repository root)
# Needs: r-cran-afex, r-cran-emmeans, r-cran-car. Writes the data set
# tests/fixtures/cli/ancova.csv (40 participants, unbalanced 3 × 2 between
# design, covariates pre and age) and tests/fixtures/ancova.json: for each run
# (covariates, type of sums of squares) the ANOVA table of afex::aov_ez(…,
# covariate =, factorize = FALSE) (type 3; afex warns that the covariates are
# not centred: with additive covariates only the intercept depends on that)
# or car::Anova(lm(y ~ covariates + group * sex), type = 2), and emmeans'
# marginal means at the covariates' means with their pairwise contrasts
# (main effects and simple effects, Tukey, Holm and Bonferroni).
suppressPackageStartupMessages({library(afex); library(emmeans); library(car)})
source("tests/reference/json17.R")
set.seed(20261217)
n <- 40
group <- c("a", "b", "c", sample(c("a", "b", "c"), n - 3, TRUE, prob = c(0.3, 0.45, 0.25)))
sex <- c("f", "m", "f", sample(c("f", "m"), n - 3, TRUE))
d <- data.frame(id = sprintf("S%02d", 1:n), group = group, sex = sex)
d$pre <- round(rnorm(n, 50, 10), 1)
d$age <- round(runif(n, 20, 60))
d$y <- round(10 + 0.3 * d$pre - 0.05 * d$age + ifelse(d$group == "b", 3, 0) +
             ifelse(d$group == "c" & d$sex == "m", -2, 0) + rnorm(n, 0, 3), 2)
write.csv(d, "tests/fixtures/cli/ancova.csv", row.names = FALSE, quote = FALSE)
d$group <- factor(d$group, levels = c("a", "b", "c")); d$sex <- factor(d$sex, levels = c("f", "m"))

run <- function(covariates, ss_type) {
  if (ss_type == 3) {
    a <- suppressWarnings(suppressMessages(aov_ez("id", "y", d, between = c("group", "sex"), covariate = covariates,
                                                    factorize = FALSE, type = 3,
                                                    anova_table = list(es = c("ges", "pes")))))
    tab <- a$anova_table
    m <- a$lm
    ss <- Anova(m, type = 3)
  } else {
    f <- as.formula(paste("y ~", paste(covariates, collapse = " + "), "+ group * sex"))
    m <- lm(f, d, contrasts = list(group = contr.sum, sex = contr.sum))
    ss <- Anova(m, type = 2)
    a <- m
  }
  res <- ss["Residuals", "Sum Sq"]; dfe <- ss["Residuals", "Df"]
  effects <- list()
  for (e in c("group", "sex", covariates, "group:sex")) {
    r <- list(effect = scalar(e), ss = scalar(ss[e, "Sum Sq"]), df1 = scalar(ss[e, "Df"]), df2 = scalar(dfe),
              F = scalar(ss[e, "F value"]), p = scalar(ss[e, "Pr(>F)"]), mse = scalar(res / dfe), ss_error = scalar(res),
              partial_eta_sq = scalar(ss[e, "Sum Sq"] / (ss[e, "Sum Sq"] + res)))
    if (ss_type == 3) {
      r$generalized_eta_sq <- scalar(tab[e, "ges"]); r$afex_F <- scalar(tab[e, "F"]); r$afex_p <- scalar(tab[e, "Pr(>F)"])
    }
    effects[[length(effects) + 1]] <- r
  }
  means <- list(); contrasts <- list()
  for (spec in list("group", "sex", c("group", "sex"), c("sex", "group"))) {
    f <- if (length(spec) == 1) as.formula(paste("~", spec)) else as.formula(paste("~", spec[1], "|", spec[2]))
    emm <- suppressMessages(emmeans(a, f))
    by_of <- function(df, i) if (length(spec) == 2) setNames(list(scalar(as.character(df[[spec[2]]][i]))), spec[2]) else structure(list(), names = character(0))
    mm <- as.data.frame(summary(emm))
    for (i in seq_len(nrow(mm))) {
      means[[length(means) + 1]] <- list(effect = scalar(spec[1]), by = by_of(mm, i), level = scalar(as.character(mm[[spec[1]]][i])),
        emmean = scalar(mm$emmean[i]), se = scalar(mm$SE[i]), df = scalar(mm$df[i]),
        ci_low = scalar(mm$lower.CL[i]), ci_high = scalar(mm$upper.CL[i]))
    }
    for (adjust in c("tukey", "holm", "bonferroni")) {
      p <- as.data.frame(summary(pairs(emm, adjust = adjust)))
      ci <- as.data.frame(confint(pairs(emm, adjust = adjust)))
      for (i in seq_len(nrow(p))) {
        ab <- strsplit(as.character(p$contrast[i]), " - ")[[1]]
        contrasts[[length(contrasts) + 1]] <- list(effect = scalar(spec[1]), by = by_of(p, i), adjust = scalar(adjust),
          a = scalar(ab[1]), b = scalar(ab[2]), estimate = scalar(p$estimate[i]), se = scalar(p$SE[i]),
          df = scalar(p$df[i]), t = scalar(p$t.ratio[i]), p_adj = scalar(p$p.value[i]),
          ci_low = scalar(ci$lower.CL[i]), ci_high = scalar(ci$upper.CL[i]))
      }
    }
  }
  at <- setNames(lapply(covariates, function(c) scalar(mean(d[[c]]))), covariates)
  list(covariates = covariates, ss_type = scalar(ss_type), at = at, effects = effects, means = means, contrasts = contrasts)
}

out <- list(source = scalar("tests/reference/ancova.R"), r_version = scalar(R.version.string),
            afex = scalar(as.character(packageVersion("afex"))), emmeans = scalar(as.character(packageVersion("emmeans"))),
            runs = list(run(c("pre"), 3), run(c("pre", "age"), 3), run(c("pre"), 2), run(c("pre", "age"), 2)))
writeLines(gsub("{:}", "{}", to_json17(out), fixed = TRUE), "tests/fixtures/ancova.json")
cat("wrote tests/fixtures/ancova.json and tests/fixtures/cli/ancova.csv\n")
