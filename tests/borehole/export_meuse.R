# Writes the meuse samples (x, y, zinc) from R's sp package to the CSV named by the first argument;
# when more are given, gstat's variogram(log(zinc) ~ 1, meuse) bins (np, dist, gamma) to the
# second, and to the third gstat's fit.variogram of them (methods 7, 1, 6; Sph and Exp models):
# the borehole tests' references for the sample variogram and its fit.
# Run: Rscript export_meuse.R meuse.csv [meuse_variogram.csv [meuse_fits.csv]]
args <- commandArgs(trailingOnly = TRUE)
if (length(args) < 1) stop("usage: Rscript export_meuse.R meuse.csv [meuse_variogram.csv [meuse_fits.csv]]")
# Without the packages, write nothing and succeed: the tests then skip (or fail under CI) with a
# message, rather than every test that shares this fixture being left unrun.
for (p in c("sp", "gstat")) {
  if (!requireNamespace(p, quietly = TRUE)) {
    message("export_meuse.R: R package '", p, "' is not installed; nothing written")
    quit(status = 0)
  }
}
suppressMessages({library(sp); library(gstat)})
for (f in args) dir.create(dirname(f), recursive = TRUE, showWarnings = FALSE)
data(meuse)
num <- function(v) sprintf("%.17g", v)
write.csv(data.frame(x = num(meuse$x), y = num(meuse$y), zinc = num(meuse$zinc)), args[1],
          row.names = FALSE, quote = FALSE)
if (length(args) >= 2) {
  coordinates(meuse) <- ~x + y
  v <- variogram(log(zinc) ~ 1, meuse)
  write.csv(data.frame(np = v$np, dist = num(v$dist), gamma = num(v$gamma)), args[2],
            row.names = FALSE, quote = FALSE)
  if (length(args) >= 3) {
    fits <- do.call(rbind, lapply(c("Sph", "Exp"), function(m) {
      init <- vgm(1, m, if (m == "Sph") 900 else 300, 1)
      do.call(rbind, lapply(c(7, 1, 6), function(method) {
        f <- fit.variogram(v, init, fit.method = method)
        data.frame(model = m, method = method, start_range = init$range[2],
                   nugget = num(f$psill[1]), psill = num(f$psill[2]), range = num(f$range[2]),
                   sserr = num(attr(f, "SSErr")))
      }))
    }))
    write.csv(fits, args[3], row.names = FALSE, quote = FALSE)
  }
}
