# Minimal JSON writer that keeps full double precision (17 significant
# digits); jsonlite rounds to 15. Sourced by the reference scripts in this
# folder.
#
# Lists with names become objects, unnamed lists become arrays, numeric
# vectors become arrays unless wrapped in `scalar()`. Data frames become arrays
# of row objects.

scalar <- function(x) structure(x, class = c("json_scalar", class(x)))

# Non-finite numbers (the open end of a one-sided confidence interval, NA)
# are written as null.
json_num <- function(x) {
  if (length(x) != 1) stop("json_num: expected one value")
  if (is.na(x) || !is.finite(x)) return("null")
  sprintf("%.17g", x)
}

json_atom <- function(x) {
  if (is.logical(x)) return(if (x) "true" else "false")
  if (is.character(x)) return(paste0("\"", gsub("\"", "\\\\\"", x), "\""))
  json_num(as.numeric(x))
}

to_json17 <- function(x) {
  if (inherits(x, "json_scalar")) {
    class(x) <- setdiff(class(x), "json_scalar")
    return(json_atom(x))
  }
  if (is.data.frame(x)) {
    rows <- lapply(seq_len(nrow(x)), function(i) {
      row <- lapply(names(x), function(n) scalar(x[[n]][i]))
      names(row) <- names(x)
      row
    })
    return(to_json17(rows))
  }
  if (is.list(x)) {
    parts <- vapply(x, to_json17, "")
    if (!is.null(names(x))) {
      keys <- vapply(names(x), json_atom, "")
      return(paste0("{", paste0(keys, ":", parts, collapse = ","), "}"))
    }
    return(paste0("[", paste0(parts, collapse = ","), "]"))
  }
  paste0("[", paste0(vapply(x, json_atom, ""), collapse = ","), "]")
}
