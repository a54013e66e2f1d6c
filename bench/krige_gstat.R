# R gstat's side of bench/run_krige_bench.sh: ordinary kriging or inverse distance weighting of a
# samples CSV (x, y, z, value) onto a regular grid, written as raw little-endian float64 arrays
# (x fastest, then y, then z: expand.grid's order and seis krige's).
#
#   Rscript krige_gstat.R ok|idw SAMPLES.csv NX,NY,NZ X0,Y0,Z0 DX,DY,DZ NMAX OUT_PREFIX \
#           [NUGGET PSILL RANGE VERTICAL_RATIO]
#
# ok: krige(value ~ 1, model = vgm(PSILL, "Sph", RANGE, NUGGET, anis = c(0, 0, 0, 1, RATIO)),
# nmax = NMAX); writes OUT_PREFIX.pred.f64 and OUT_PREFIX.var.f64. idw: idw(value ~ 1, idp = 2,
# nmax = NMAX); writes OUT_PREFIX.pred.f64. Prints one line: the seconds of the krige()/idw() call
# alone (system.time's elapsed), of reading the samples and of building the grid.
args <- commandArgs(trailingOnly = TRUE)
if (length(args) < 7) stop("usage: krige_gstat.R ok|idw SAMPLES NX,NY,NZ X0,Y0,Z0 DX,DY,DZ NMAX OUT [NUGGET PSILL RANGE RATIO]")
t_load <- system.time(suppressMessages({library(sp); library(gstat)}))[["elapsed"]]
method <- args[1]
num <- function(s) as.numeric(strsplit(s, ",")[[1]])
n <- num(args[3]); first <- num(args[4]); step <- num(args[5])
nmax <- as.integer(args[6]); out <- args[7]

t_read <- system.time({
  pts <- read.csv(args[2])
  pts <- pts[, c("x", "y", "z", "value")]
  coordinates(pts) <- ~x + y + z
})[["elapsed"]]
t_grid <- system.time({
  axis <- function(i) first[i] + (seq_len(n[i]) - 1) * step[i]
  grd <- expand.grid(x = axis(1), y = axis(2), z = axis(3))
  coordinates(grd) <- ~x + y + z
})[["elapsed"]]

if (method == "ok") {
  p <- as.numeric(args[8:11])
  vm <- vgm(psill = p[2], model = "Sph", range = p[3], nugget = p[1], anis = c(0, 0, 0, 1, p[4]))
  t_call <- system.time(r <- krige(value ~ 1, pts, grd, model = vm, nmax = nmax,
                                   debug.level = 0))[["elapsed"]]
  writeBin(as.double(r$var1.pred), paste0(out, ".pred.f64"), endian = "little")
  writeBin(as.double(r$var1.var), paste0(out, ".var.f64"), endian = "little")
} else if (method == "idw") {
  t_call <- system.time(r <- idw(value ~ 1, pts, grd, idp = 2, nmax = nmax,
                                 debug.level = 0))[["elapsed"]]
  writeBin(as.double(r$var1.pred), paste0(out, ".pred.f64"), endian = "little")
} else {
  stop("method is ok or idw")
}
cat(sprintf("gstat %s nodes=%d call_seconds=%.3f load_seconds=%.3f read_seconds=%.3f grid_seconds=%.3f\n",
            method, nrow(grd@coords), t_call, t_load, t_read, t_grid))
