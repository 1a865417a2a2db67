# Data sets for tests/it/realdata_inputs.rs, written into tests/fixtures/realdata/
# (run from that folder: Rscript ../../reference/realdata_inputs.R), and R's values
# printed for tests/reference/realdata_inputs.py to check against.
#   sleep.csv / sleep.tsv / sleep_semicolon.csv: R datasets::sleep (Cushny & Peebles
#     1905, Student 1908), as write.csv, write.table(sep = "\t") (quoted fields) and
#     write.table(sep = ";");
#   stroop_means.csv: afex::stroop, study 1, each participant's mean rt and accuracy
#     per congruency level (2 rows per participant).
sleep2 <- sleep
sleep2$ID <- paste0("s", sleep2$ID)
write.csv(sleep2, "sleep.csv", row.names = FALSE)
write.table(sleep2, "sleep.tsv", sep = "\t", row.names = FALSE)
write.table(sleep2, "sleep_semicolon.csv", sep = ";", row.names = FALSE)
tt <- t.test(sleep$extra[sleep$group == 1], sleep$extra[sleep$group == 2], paired = TRUE)
cat(sprintf("sleep paired t = %.10f df = %d p = %.12g ci = %.10f %.10f\n",
            tt$statistic, tt$parameter, tt$p.value, tt$conf.int[1], tt$conf.int[2]))
library(afex)
data(stroop)
s1 <- stroop[stroop$study == "1" & !is.na(stroop$rt) & !is.na(stroop$acc), ]
m <- aggregate(cbind(rt, acc) ~ pno + congruency, data = s1, FUN = mean)
m <- m[order(m$pno, m$congruency), ]
write.csv(m, "stroop_means.csv", row.names = FALSE)
cat(sprintf("stroop rows %d participants %d\n", nrow(m), length(unique(m$pno))))
