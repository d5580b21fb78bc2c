# deal.II FEM reference programs (issue "FEM reference"). Built as a separate
# executable, fiberdem-fem, so no DEM binary pays deal.II's start-up cost.
