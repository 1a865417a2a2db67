# The reference values of the doctest examples of stats::descriptive::describe,
# stats::reliability::cronbach_alpha, stats::contingency::fisher_exact and
# stats::survival::log_rank (Rscript tests/reference/doctest_examples.R).
options(digits = 15)
# describe: R's t.test interval of the mean, sd, type-7 quartiles
x <- c(4.17, 5.58, 5.18, 6.11, 4.50, 4.61, 5.17, 4.53, 5.33, 5.14)
print(c(mean(x), sd(x), t.test(x)$conf.int, quantile(x, c(.25, .5, .75), type = 7)))
# Cronbach's alpha: k/(k-1) (1 - sum var_i / var_total)
items <- cbind(c(3,4,3,5,2,4,3), c(2,4,4,5,1,4,3), c(3,5,3,4,2,5,2))
k <- ncol(items); print(k/(k-1) * (1 - sum(apply(items, 2, var)) / var(rowSums(items))))
# Fisher's exact test of [[8, 2], [1, 5]]
f <- fisher.test(matrix(c(8, 1, 2, 5), 2)); print(c(f$p.value, f$estimate))
# log-rank: survival::survdiff
library(survival)
t <- c(6, 7, 10, 15, 19, 25, 3, 4, 5, 8, 9, 12); e <- c(1, 0, 1, 1, 0, 1, 1, 1, 1, 1, 0, 1); g <- rep(0:1, each = 6)
s <- survdiff(Surv(t, e) ~ g); print(c(s$chisq, 1 - pchisq(s$chisq, 1)))
